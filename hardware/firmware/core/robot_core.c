/* The maze robot's firmware core: its constants, state, outputs and boot. The move state
 * machine is motion.c, the squaring on the grid align.c, the requests requests.c.
 *
 * One program for the Handy Board and the twin. Load protocol.c, this file, motion.c,
 * align.c, requests.c and state_io.c, in that order (handyboard.lis). The core does no I/O:
 * a platform layer (handyboard.c on the robot, twin/core_firmware.py on the twin) feeds it
 * the bytes it receives, the sensor readings it asks for and the passing of control ticks,
 * and carries out what it outputs: two servo pulses and the reply bytes.
 *
 *   core_boot(id)           power-up or reboot: forget everything, boot id `id`
 *   core_keep_trim(t, c)    after core_boot: take back the servo trim `t` the platform kept
 *                           across the power cycle, if `c` is its core_trim_check(t) word
 *   core_rx(b)              one byte from the radio
 *   core_next_frame()       parse the received bytes; -1 when no frame is complete, else the
 *                           sensors (NEED_* bits) core_handle() reads for it
 *   core_gap()              the line went quiet: repair a burst one byte short; as above
 *   core_handle()           answer the frame found by core_next_frame() or core_gap()
 *   core_start_move(d,id,s) begin a move without a frame (the twin's Gymnasium env)
 *   core_start_align(id,s)  begin an ALIGN without a frame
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

#define CORE_VERSION 8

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
#define TRIM_CHECK 23130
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
#define MSG_TRIM 6
#define MSG_ALIGN 7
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
#define PH_SWEEP 9       /* ALIGN (align.c) */
#define PH_ALIGN_TURN 10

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
int job_seq;            /* the running MOVE's (or ALIGN's) own copy of its request */
int job_type;
int job_len;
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
long period_total_ms;   /* the control periods that began with a job running, as the
                           platform timed them: their summed length [ms], */
long period_count;      /* their count */
int period_longest_ms;  /* and the longest (0 from a platform that does not time them) */
int period_busy;        /* the period under way began with a job running */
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
    period_total_ms = 0L;
    period_count = 0L;
    period_longest_ms = 0;
    period_busy = 0;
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

/* ---- the trim across a power cycle ----
 * The servos' difference outlives a reboot, so the platform keeps the trim where a power
 * cycle leaves it (the Handy Board's persistent globals, handyboard.c) with a check word
 * beside it: such memory holds anything after a download. */

/* The word to keep beside the trim `value`. */
int core_trim_check(int value)
{
    return TRIM_CHECK - value;
}

/* After core_boot: the kept `value` becomes the trim if it is within the limit and `check`
 * is its word; else the trim stays 0. Returns the trim. */
int core_keep_trim(int value, int check)
{
    if (value >= -TRIM_LIMIT && value <= TRIM_LIMIT) {
        if (check == core_trim_check(value)) {
            trim = value;
        }
    }
    return trim;
}
