/* The firmware core's requests: frames in (core_rx, core_next_frame, core_gap), each
 * answered by core_handle (HELLO, SENSE, MOVE, ALIGN, STOP, STATUS, TRIM; BUSY during a move, ERROR; a
 * retried request from the reply cache), and core_start_move for a move without a frame.
 * Load after tick.c. The same Interactive C subset as robot_core.c.
 */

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
    job_type = MSG_MOVE;
    job_len = 2;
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
    if (frame_type == MSG_ALIGN) {
        if (frame_len != 1) {
            return reply_byte(frame_seq, MSG_ERROR, ERR_BAD_PAYLOAD);
        }
        core_start_align(frame_payload[0], frame_seq);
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
        payload_out[4] = trim & 0xFF;   /* a signed byte: per mille, > 0 the left servo slowed */
        n = period_longest_ms;
        if (n > 255) {
            n = 255;
        }
        payload_out[5] = n;             /* the longest control period of a job [ms], */
        n = 0;                          /* and their mean [1/10 ms] (0: not timed) */
        if (period_count > 0L) {
            n = (int)(period_total_ms * 10L / period_count);
        }
        if (period_total_ms > 3276L * period_count) {
            n = 32767;
        }
        payload_out[6] = (n >> 8) & 0xFF;
        payload_out[7] = n & 0xFF;
        return reply(frame_seq, MSG_STATUS, payload_out, 8);
    }
    if (frame_type == MSG_TRIM) {
        /* set the servo trim (a signed byte, per mille; 0 forgets what the squarings taught,
           after the servos were trimmed by hand); the platform keeps it as it keeps a learned one */
        if (frame_len != 1) {
            return reply_byte(frame_seq, MSG_ERROR, ERR_BAD_PAYLOAD);
        }
        n = frame_payload[0];
        if (n > 127) {
            n = n - 256;
        }
        if (n > TRIM_LIMIT || n < -TRIM_LIMIT) {
            return reply_byte(frame_seq, MSG_ERROR, ERR_BAD_PAYLOAD);
        }
        trim = n;
        payload_out[0] = trim & 0xFF;
        return reply(frame_seq, MSG_TRIM, payload_out, 1);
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
