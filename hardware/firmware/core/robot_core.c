/* The maze robot's firmware core: command handling and the move state machine.
 *
 * One program for the Handy Board and the twin. Load protocol.c first. The core does no I/O:
 * a platform layer (handyboard.c on the robot, twin/core_firmware.py on the twin) feeds it
 * the bytes it receives, the sensor readings it asks for and the passing of control ticks,
 * and carries out what it outputs: two servo pulses and the reply bytes.
 *
 *   core_boot(id)           power-up or reboot: forget everything, boot id `id`
 *   core_rx(b)              one byte from the radio
 *   core_next_frame()       parse the received bytes; -1 when no frame is complete, else the
 *                           sensors (NEED_* bits) core_handle() reads for it
 *   core_gap()              the line went quiet: repair a burst one byte short; as above
 *   core_handle()           answer the frame found by core_next_frame() or core_gap()
 *   core_start_move(d,id,s) begin a move without a frame (the twin's Gymnasium env)
 *   core_tick()             one control decision of the running move; returns 1 when a
 *                           control period must pass before the next call, 0 when the next
 *                           call takes no time (a check or the reply right after a step)
 *
 * Inputs before core_handle() and core_tick(): in_ir[4], in_line[3], in_touch — at least
 * the sensors that core_needs names (the twin reads only those; the robot reads all).
 * Outputs: out_pulse_left, out_pulse_right (servo pulse counts), out_motion (a motion
 * primitive began), out_tx[0..out_tx_len) (bytes to send; the platform empties it).
 * All state is in the globals of protocol.c and this file; core_save()/core_load() copy it
 * to and from one int array, so a host can snapshot and restore the robot exactly.
 *
 * Interactive C's subset, which this file keeps to: int (16 bits) and long (32 bits) only,
 * no unsigned, no structs, pointers, enums, switch, `?:` or static; global arrays; constants by
 * #define; declarations at the top of each function; comments in this style; no #include
 * (IC loads files in the order of handyboard.lis). Any product that can pass 32,767 is done
 * in long; tests/hardware runs the core on a 16-bit-int AVR in simavr against the host build.
 */

#define CORE_VERSION 2

/* ---- calibration (the same constants as assets/robot/robot.yaml; a test checks) ---- */
#define TICK_MS 10
#define IR_THRESHOLD 60
#define LINE_THRESHOLD 125
#define TURN_QUARTER_CENTITICKS 7257
#define TURN_HALF_CENTITICKS 14423
#define APPROACH_FAST_TICKS 11
#define LINE_TO_CENTRE_TICKS 76
#define TO_LINE_LIMIT_TICKS 200
#define SQUARE_LIMIT_TICKS 60
#define SETTLE_TICKS 7
#define TRIM_GAIN 2
#define TRIM_LIMIT 60
#define DEBOUNCE_TICKS 2
#define MOVE_LIMIT_TICKS 500
#define DRIVE 100
#define TURN 70
#define SQUARE 30
#define CREEP 30
#define LEFT_SERVO_STOP 2400
#define RIGHT_SERVO_STOP 2400
#define SERVO_SPAN 800

/* ---- protocol constants (docs/protocol.md) ---- */
#define PROTOCOL_VERSION 1
#define MSG_HELLO 1
#define MSG_SENSE 2
#define MSG_MOVE 3
#define MSG_STOP 4
#define MSG_STATUS 5
#define MSG_BUSY 14
#define MSG_ERROR 15
#define ERR_UNKNOWN_TYPE 1
#define ERR_BAD_PAYLOAD 2
#define ERR_VERSION 3
#define ERR_NEED_HELLO 4
#define OUT_MOVED 0
#define OUT_BLOCKED 1
#define OUT_BUMPED 2
#define OUT_TIMEOUT 3
#define REPLY_FLAGS 5
#define TX_SIZE 96

/* ---- which sensors a call reads ---- */
#define NEED_IR 1
#define NEED_LINE 2
#define NEED_TOUCH 4
#define NEED_ALL 7

/* ---- move phases ---- */
#define PH_IDLE 0
#define PH_START 1
#define PH_TURN 2
#define PH_SETTLE 3
#define PH_CHECK 4       /* only as the phase after a settle */
#define PH_DRIVE 5
#define PH_CENTRE 6
#define PH_BACK 7
#define PH_REPORT 8

/* ---- inputs and outputs ---- */
int in_ir[4];
int in_line[3];
int in_touch;
int out_pulse_left;
int out_pulse_right;
int out_motion;
int out_tx[TX_SIZE];
int out_tx_len;
int core_needs;

/* ---- state (core_save lists every variable below, and the parser's) ---- */
int boot_id;
int platform;           /* 'T' twin, 'H' Handy Board: the last letter of the HELLO name */
int greeted;
int heading;            /* believed heading, 0 N 1 E 2 S 3 W; N at power-up */
int last_command_id;
long move_count;
int cache_valid;
int cache_seq;
int cache_type;
int cache_len;
int cache_payload[MAX_PAYLOAD];
int cache_reply[MAX_FRAME];
int cache_reply_len;
int job_seq;            /* the running MOVE's own copy of its request */
int job_payload[2];
int phase;
int phase_ticks;        /* control periods spent in the phase */
int phase_length;       /* control periods the phase lasts (turn, settle, back-off, centre) */
int after_settle;       /* the phase that follows a settle */
int move_ticks;         /* control periods since the move began (the watchdog) */
int target;
int outcome;
int turn_carry[2];      /* quarter turn, half turn: the fraction of a tick left over [1/100] */
int left_cmd;
int right_cmd;
long progress;          /* forward travel in percent-ticks, for backing off */
int drive_ticks;
int square_tick;        /* drive tick at which squaring began, -1 before */
int streak[3];
int latched[3];
int squarings;
int square_side;        /* which sensor found the tape first: 1 left, -1 right, 0 both */
int turned;             /* the running move began with a turn */
int trim;               /* per mille of speed, driving straight: > 0 slows the left servo, < 0 the right */
int frame_handled;

int payload_out[MAX_PAYLOAD];

/* ---- outputs ---- */
/* Servo commands [percent of full speed]. Both wheels forward alike is driving straight:
   the trim learned from the squarings (trim_from_squaring) slows the faster servo. */
void set_wheels(int left, int right)
{
    long l;
    long r;
    left_cmd = left;
    right_cmd = right;
    l = (long)left * (long)SERVO_SPAN;
    r = (long)right * (long)SERVO_SPAN;
    if (left == right && left > 0 && trim > 0) {
        l = l * (long)(1000 - trim) / 1000L;
    }
    if (left == right && left > 0 && trim < 0) {
        r = r * (long)(1000 + trim) / 1000L;
    }
    out_pulse_left = LEFT_SERVO_STOP + (int)(l / 100L);
    out_pulse_right = RIGHT_SERVO_STOP - (int)(r / 100L);
}

void tx_push(int buf[], int n)
{
    int i;
    for (i = 0; i < n && out_tx_len < TX_SIZE; i++) {
        out_tx[out_tx_len] = buf[i];
        out_tx_len++;
    }
}

int frame_out[MAX_FRAME];

/* Encode a reply into frame_out and queue it; returns its length. */
int reply(int seq, int type, int payload[], int n)
{
    int len;
    len = encode_frame(frame_out, REPLY_FLAGS, seq, type, payload, n);
    tx_push(frame_out, len);
    return len;
}

int reply_byte(int seq, int type, int value)
{
    payload_out[0] = value;
    return reply(seq, type, payload_out, 1);
}

void cache_reply_of(int seq, int type, int payload[], int n, int len)
{
    int i;
    cache_valid = 1;
    cache_seq = seq;
    cache_type = type;
    cache_len = n;
    for (i = 0; i < n; i++) {
        cache_payload[i] = payload[i];
    }
    for (i = 0; i < len; i++) {
        cache_reply[i] = frame_out[i];
    }
    cache_reply_len = len;
}

/* ---- sensors ---- */
int detection_bits()
{
    int bits;
    int i;
    bits = 0;
    for (i = 0; i < 4; i++) {
        if (in_ir[i] >= IR_THRESHOLD) {
            bits = bits | (1 << i);
        }
    }
    for (i = 0; i < 3; i++) {
        if (in_line[i] >= LINE_THRESHOLD) {
            bits = bits | (1 << (4 + i));
        }
    }
    if (in_touch) {
        bits = bits | 0x80;
    }
    return bits;
}

/* The SENSE payload (9 bytes) from the inputs, into payload_out. */
void sense_payload()
{
    int i;
    for (i = 0; i < 4; i++) {
        payload_out[i] = in_ir[i] & 0xFF;
    }
    for (i = 0; i < 3; i++) {
        payload_out[4 + i] = in_line[i] & 0xFF;
    }
    payload_out[7] = detection_bits();
    payload_out[8] = heading;
}

/* ---- boot ---- */
void core_boot(int id, int platform_letter)
{
    parser_init();
    boot_id = id & 0xFFFF;
    platform = platform_letter;
    greeted = 0;
    heading = 0;
    last_command_id = 0;
    move_count = 0L;
    cache_valid = 0;
    cache_reply_len = 0;
    phase = PH_IDLE;
    turn_carry[0] = 0;
    turn_carry[1] = 0;
    squarings = 0;
    square_side = 0;
    turned = 0;
    trim = 0;
    out_tx_len = 0;
    out_motion = 0;
    core_needs = 0;
    frame_handled = 1;
    set_wheels(0, 0);
}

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
    len = reply(job_seq, MSG_MOVE, payload_out, 3);
    cache_reply_of(job_seq, MSG_MOVE, job_payload, 2, len);
    move_count++;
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

/* What the call after a control period reads, given the phase it will run in. */
void plan_needs()
{
    core_needs = 0;
    if (move_ticks > MOVE_LIMIT_TICKS) {
        core_needs = NEED_ALL;   /* the watchdog fires next: the reply carries every sensor */
    } else if (phase == PH_SETTLE && phase_ticks + 1 >= phase_length) {
        core_needs = NEED_ALL;
        if (after_settle == PH_CHECK) {
            core_needs = NEED_IR;
        }
    } else if (phase == PH_DRIVE) {
        core_needs = NEED_TOUCH | NEED_LINE;
        if (drive_ticks + 1 > TO_LINE_LIMIT_TICKS) {
            core_needs = NEED_ALL;
        }
    } else if (phase == PH_CENTRE) {
        core_needs = NEED_TOUCH;
    }
}

int core_tick()
{
    int have;
    have = core_needs;
    out_motion = 0;
    if (phase == PH_IDLE) {
        core_needs = 0;
        return 0;
    }
    if (phase != PH_REPORT && move_ticks > MOVE_LIMIT_TICKS) {
        report(OUT_TIMEOUT);
    }
    if (phase == PH_START) {
        turned = start_turn();
        if (!turned) {
            check_front();
        }
    } else if (phase == PH_TURN) {
        phase_ticks++;
        if (phase_ticks >= phase_length) {
            heading = target;
            settle_then(PH_CHECK);
        }
    } else if (phase == PH_SETTLE) {
        phase_ticks++;
        if (phase_ticks >= phase_length) {
            if (after_settle == PH_CHECK) {
                check_front();
            } else {
                begin_phase(PH_REPORT, 0);
            }
        }
    } else if (phase == PH_BACK) {
        phase_ticks++;
        if (phase_ticks >= phase_length) {
            settle_then(PH_REPORT);
        }
    } else if (phase == PH_DRIVE || phase == PH_CENTRE) {
        drive_step();
    }
    if (phase == PH_REPORT) {
        /* the reply carries every sensor: now if this call read them all, else at once */
        if (have == NEED_ALL) {
            finish_move();
            core_needs = 0;
        } else {
            core_needs = NEED_ALL;
        }
        return 0;
    }
    move_ticks++;
    plan_needs();
    return 1;
}

/* ---- requests ---- */
int is_repeat()
{
    int i;
    if (!cache_valid || cache_seq != frame_seq || cache_type != frame_type) {
        return 0;
    }
    if (cache_len != frame_len) {
        return 0;
    }
    for (i = 0; i < frame_len; i++) {
        if (cache_payload[i] != frame_payload[i]) {
            return 0;
        }
    }
    return 1;
}

/* Sensors that answering the current frame reads. */
int frame_needs()
{
    if ((frame_flags & FLAG_ACK) || ((frame_flags >> 2) & 3) != 0) {
        return 0;
    }
    if (frame_type == MSG_SENSE && phase == PH_IDLE) {
        return NEED_ALL;
    }
    return 0;
}

int core_next_frame()
{
    if (!parser_next()) {
        return -1;
    }
    frame_handled = 0;
    return frame_needs();
}

int core_gap()
{
    if (!parser_flush()) {
        return -1;
    }
    frame_handled = 0;
    return frame_needs();
}

void core_rx(int b)
{
    parser_put(b);
}

/* Begin a move toward `direction` (0 N .. 3 W); its reply answers `seq` (-1: none). */
void core_start_move(int direction, int command_id, int seq)
{
    target = direction;
    last_command_id = command_id & 0xFF;
    job_seq = seq;
    job_payload[0] = direction;
    job_payload[1] = command_id & 0xFF;
    move_ticks = 0;
    begin_phase(PH_START, 0);
    core_needs = 0;
    if (target == heading) {
        core_needs = NEED_IR;   /* no turn: the first call checks the front IR */
    }
}

/* The calibration a platform needs to know: 0 version, 1-2 servo stop pulses, 3 servo span,
 * 4 control period [ms]. */
int core_constant(int which)
{
    if (which == 0) {
        return CORE_VERSION;
    }
    if (which == 1) {
        return LEFT_SERVO_STOP;
    }
    if (which == 2) {
        return RIGHT_SERVO_STOP;
    }
    if (which == 3) {
        return SERVO_SPAN;
    }
    return TICK_MS;
}

/* Answer a request that is neither a repeat nor arrives during a move; 0 if no reply yet. */
int execute()
{
    int n;
    if (frame_type == MSG_HELLO) {
        if (frame_len < 1 || frame_payload[0] != PROTOCOL_VERSION) {
            return reply_byte(frame_seq, MSG_ERROR, ERR_VERSION);
        }
        greeted = 1;
        payload_out[0] = PROTOCOL_VERSION;
        payload_out[1] = (boot_id >> 8) & 0xFF;
        payload_out[2] = boot_id & 0xFF;
        payload_out[3] = 'm';
        payload_out[4] = 'a';
        payload_out[5] = 'z';
        payload_out[6] = 'e';
        payload_out[7] = 'f';
        payload_out[8] = 'w';
        payload_out[9] = '-';
        payload_out[10] = 'c';
        payload_out[11] = '0' + CORE_VERSION;
        payload_out[12] = '-';
        payload_out[13] = platform;
        return reply(frame_seq, MSG_HELLO, payload_out, 14);
    }
    if (frame_type == MSG_SENSE) {
        sense_payload();
        return reply(frame_seq, MSG_SENSE, payload_out, 9);
    }
    if (frame_type == MSG_MOVE) {
        if (frame_len != 2 || frame_payload[0] > 3) {
            return reply_byte(frame_seq, MSG_ERROR, ERR_BAD_PAYLOAD);
        }
        core_start_move(frame_payload[0], frame_payload[1], frame_seq);
        return 0;
    }
    if (frame_type == MSG_STOP) {
        set_wheels(0, 0);
        return reply(frame_seq, MSG_STOP, payload_out, 0);
    }
    if (frame_type == MSG_STATUS) {
        n = (int)(move_count & 0xFFFFL);
        payload_out[0] = phase != PH_IDLE;
        payload_out[1] = last_command_id & 0xFF;
        payload_out[2] = (n >> 8) & 0xFF;
        payload_out[3] = n & 0xFF;
        return reply(frame_seq, MSG_STATUS, payload_out, 4);
    }
    return reply_byte(frame_seq, MSG_ERROR, ERR_UNKNOWN_TYPE);
}

void core_handle()
{
    int len;
    if (frame_handled) {
        return;
    }
    frame_handled = 1;
    if ((frame_flags & FLAG_ACK) || ((frame_flags >> 2) & 3) != 0) {
        return;   /* our own echo, or noise that happened to be a valid frame */
    }
    if (phase != PH_IDLE && frame_type == MSG_STOP && greeted) {
        phase = PH_IDLE;   /* abandon the move: motors off now, no MOVE reply */
        set_wheels(0, 0);
        core_needs = 0;
    }
    if (phase != PH_IDLE) {
        reply_byte(frame_seq, MSG_BUSY, job_seq);
        return;
    }
    if (is_repeat()) {
        tx_push(cache_reply, cache_reply_len);
        return;
    }
    if (frame_type != MSG_HELLO && !greeted) {
        reply_byte(frame_seq, MSG_ERROR, ERR_NEED_HELLO);
        return;
    }
    len = execute();
    if (len > 0) {
        cache_reply_of(frame_seq, frame_type, frame_payload, frame_len, len);
    }
}
