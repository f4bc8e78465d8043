/* The firmware core's move state machine: a MOVE's phases, one control decision a tick.
 *
 * A timed turn, a settle, the front-IR check, the drive to the tape (full speed, then a
 * creep), squaring up on it (and the servo trim learned from that), the last stretch to the
 * cell centre, a settle, the reply; a touch backs off, the watchdog and the to-line limit
 * stop it. Load after robot_core.c (its constants, state and outputs) and before
 * align.c; tick.c steps these phases. The same Interactive C subset as robot_core.c.
 */

/* ---- the move state machine ---- */
void begin_phase(int next, int length)
{
    phase = next;
    phase_ticks = 0;
    phase_length = length;
}

void settle_then(int next)
{
    set_wheels(0, 0);
    after_settle = next;
    begin_phase(PH_SETTLE, SETTLE_TICKS);
}

void finish_move()
{
    int len;
    payload_out[0] = last_command_id & 0xFF;
    payload_out[1] = outcome | (heading << 4);
    payload_out[2] = detection_bits();
    len = reply(job_seq, job_type, payload_out, 3);
    cache_reply_of(job_seq, job_type, job_payload, job_len, len);
    if (job_type == MSG_MOVE) {
        move_count++;
    }
    phase = PH_IDLE;
}

void report(int how)
{
    outcome = how;
    set_wheels(0, 0);
    begin_phase(PH_REPORT, 0);
}

/* Start a timed turn to `target`; returns 0 when no turn is needed. */
int start_turn()
{
    int quarters;
    int which;
    int exact;
    int ticks;
    quarters = (target - heading + 4) % 4;
    if (quarters == 0) {
        return 0;
    }
    which = 0;
    exact = TURN_QUARTER_CENTITICKS;
    if (quarters == 2) {
        which = 1;
        exact = TURN_HALF_CENTITICKS;
    }
    /* error diffusion: the fraction of a tick left over is carried to the next turn */
    exact = exact + turn_carry[which];
    ticks = (exact + 50) / 100;
    turn_carry[which] = exact - ticks * 100;
    out_motion = 1;
    if (quarters == 3) {
        set_wheels(-TURN, TURN);
    } else {
        set_wheels(TURN, -TURN);
    }
    begin_phase(PH_TURN, ticks);
    return 1;
}

void start_drive()
{
    int i;
    out_motion = 1;
    set_wheels(DRIVE, DRIVE);
    progress = 0L;
    drive_ticks = 0;
    square_tick = -1;
    for (i = 0; i < 3; i++) {
        streak[i] = 0;
        latched[i] = 0;
    }
    begin_phase(PH_DRIVE, 0);
}

/* The front IR decides: blocked, or drive. */
void check_front()
{
    if (in_ir[0] >= IR_THRESHOLD) {
        report(OUT_BLOCKED);
    } else {
        start_drive();
    }
}

void back_off()
{
    set_wheels(-DRIVE, -DRIVE);
    begin_phase(PH_BACK, (int)((progress + (long)(DRIVE / 2)) / (long)DRIVE));
    if (phase_length == 0) {
        settle_then(PH_REPORT);
    }
}

/* The last stretch, from the tape to the cell's centre: a fixed number of periods. */
void centre_step()
{
    phase_ticks++;
    if (phase_ticks >= phase_length) {
        outcome = OUT_MOVED;
        settle_then(PH_REPORT);
    }
}

/* Each line sensor latches once it has read the tape DEBOUNCE_TICKS periods running. */
void latch_lines()
{
    int i;
    for (i = 0; i < 3; i++) {
        if (in_line[i] >= LINE_THRESHOLD) {
            streak[i]++;
        } else {
            streak[i] = 0;
        }
        if (streak[i] >= DEBOUNCE_TICKS) {
            latched[i] = 1;
        }
    }
}

/* A straight move reaches the tape askew by what the servos' difference turned it since the
   last squaring (the last stretch and this approach): the tape found first by the left
   sensor means the robot veered right, so the left servo is trimmed slower, in proportion to
   the periods the squaring took. Turns, whose own error would swamp it, teach nothing. */
void trim_from_squaring()
{
    if (turned) {
        return;
    }
    trim = trim + TRIM_GAIN * square_side * (drive_ticks - square_tick);
    if (trim > TRIM_LIMIT) {
        trim = TRIM_LIMIT;
    }
    if (trim < -TRIM_LIMIT) {
        trim = -TRIM_LIMIT;
    }
}

/* Squaring up on the tape: each wheel stops where its own sensor found the tape and the
   other creeps on, until both have (or the limit runs out); then the last stretch. */
void square_step()
{
    int left;
    int right;
    if (latched[0] && latched[2]) {
        trim_from_squaring();
    }
    if ((latched[0] && latched[2]) || drive_ticks - square_tick > SQUARE_LIMIT_TICKS) {
        set_wheels(DRIVE, DRIVE);
        begin_phase(PH_CENTRE, LINE_TO_CENTRE_TICKS);
        return;
    }
    left = SQUARE;
    right = SQUARE;
    if (latched[0]) {
        left = 0;
    }
    if (latched[2]) {
        right = 0;
    }
    set_wheels(left, right);
}

/* One drive decision (after a control period): the bumper, then the phase it is in: the
   approach to the tape (fast, then creeping), squaring up on it, the last stretch. */
void drive_step()
{
    progress = progress + (long)((left_cmd + right_cmd) / 2);
    if (in_touch) {
        outcome = OUT_BUMPED;
        back_off();
        return;
    }
    if (phase == PH_CENTRE) {
        centre_step();
        return;
    }
    drive_ticks++;
    if (drive_ticks > TO_LINE_LIMIT_TICKS) {
        report(OUT_TIMEOUT);
        return;
    }
    latch_lines();
    if (square_tick < 0 && (latched[0] || latched[2])) {
        square_tick = drive_ticks;
        square_side = latched[0] - latched[2];
        if (square_side != 0) {
            squarings++;
        }
    }
    if (square_tick >= 0) {
        square_step();
        return;
    }
    if (drive_ticks == APPROACH_FAST_TICKS) {
        set_wheels(CREEP, CREEP);
    }
}
