/* Maze robot firmware for the Handy Board (Motorola 68HC11), Interactive C.
 *
 * Load protocol.c first, then this file. The robot answers the host's frames (see
 * docs/protocol.md) and runs the motion primitives the twin's firmware runs
 * (twin/firmware.py): turn in place by time, check the front IR, drive to the tape, creep,
 * square up on it, drive on to the cell centre; stop on touch and back off; a watchdog that
 * stops the motors when a command runs past its limit. Ports: wiring.md.
 */

/* ---- wiring (see wiring.md) ---- */
#define IR_FRONT 16
#define IR_RIGHT 17
#define IR_BACK 18
#define IR_LEFT 19
#define LINE_LEFT 2
#define LINE_MIDDLE 3
#define LINE_RIGHT 4
#define TOUCH_PORT 7
#define LEFT_SERVO_STOP 2400
#define RIGHT_SERVO_STOP 2400
#define SERVO_SPAN 800

/* ---- calibration (the same constants as assets/robot/robot.yaml) ---- */
#define TICK_MS 10
#define IR_THRESHOLD 60
#define LINE_THRESHOLD 125
#define TURN_QUARTER_TICKS 73
#define TURN_HALF_TICKS 144
#define APPROACH_FAST_TICKS 11
#define LINE_TO_CENTRE_TICKS 76
#define TO_LINE_LIMIT_TICKS 200
#define SQUARE_LIMIT_TICKS 60
#define SETTLE_TICKS 7
#define DEBOUNCE_TICKS 2
#define MOVE_LIMIT_TICKS 500
#define DRIVE 100
#define TURN 70
#define CREEP 30
#define GAP_MS 100

/* ---- 68HC11 serial (SCI) registers; the RF module is on the SCI at 300 baud ---- */
#define BAUD_REG 0x102B
#define SCSR 0x102E
#define SCDR 0x102F
#define BAUD_300 0x35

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

int heading;            /* believed heading, 0 N 1 E 2 S 3 W; N at power-up */
int boot_id;
int greeted;
int busy;
int busy_seq;
int stop_requested;
int move_count;
int last_command_id;
int ticks_left;         /* watchdog: ticks the running command may still take */
long last_rx_ms;
int rx_pending;

int cache_valid;
int cache_seq;
int cache_type;
int cache_len;
int cache_payload[MAX_PAYLOAD];
int cache_reply[MAX_FRAME];
int cache_reply_len;

int tx[MAX_FRAME];
int reply_payload[MAX_PAYLOAD];
int ir_counts[4];
int line_counts[3];
int streak[3];
int latched[3];

/* ---- serial line ---- */
void sci_init()
{
    poke(BAUD_REG, BAUD_300);
}

void sci_put(int c)
{
    while ((peek(SCSR) & 0x80) == 0) {
    }
    poke(SCDR, c & 0xFF);
}

void send(int buf[], int n)
{
    int i;
    for (i = 0; i < n; i++) {
        sci_put(buf[i]);
    }
}

void reply(int seq, int type, int payload[], int n)
{
    int len;
    len = encode_frame(tx, FLAG_ACK | 4, seq, type, payload, n);
    send(tx, len);
}

void reply_byte(int seq, int type, int value)
{
    reply_payload[0] = value;
    reply(seq, type, reply_payload, 1);
}

/* ---- actuators and sensors ---- */
void set_wheels(int left, int right)
{
    servo0 = LEFT_SERVO_STOP + left * SERVO_SPAN / 100;
    servo1 = RIGHT_SERVO_STOP - right * SERVO_SPAN / 100;
}

void read_sensors()
{
    ir_counts[0] = analog(IR_FRONT);
    ir_counts[1] = analog(IR_RIGHT);
    ir_counts[2] = analog(IR_BACK);
    ir_counts[3] = analog(IR_LEFT);
    line_counts[0] = analog(LINE_LEFT);
    line_counts[1] = analog(LINE_MIDDLE);
    line_counts[2] = analog(LINE_RIGHT);
}

int touch()
{
    return digital(TOUCH_PORT);
}

int detection_bits()
{
    int bits;
    int i;
    bits = 0;
    for (i = 0; i < 4; i++) {
        if (ir_counts[i] >= IR_THRESHOLD) {
            bits = bits | (1 << i);
        }
    }
    for (i = 0; i < 3; i++) {
        if (line_counts[i] >= LINE_THRESHOLD) {
            bits = bits | (1 << (4 + i));
        }
    }
    if (touch()) {
        bits = bits | 0x80;
    }
    return bits;
}

/* ---- frames while a move runs: only BUSY and STOP ---- */
void service_while_busy()
{
    while (peek(SCSR) & 0x20) {
        parser_put(peek(SCDR));
    }
    while (parser_next()) {
        if (frame_type == MSG_STOP) {
            stop_requested = 1;
        }
        reply_byte(frame_seq, MSG_BUSY, busy_seq);
    }
}

/* One control period; 0 once the watchdog or a STOP ends the command. */
int tick()
{
    msleep(TICK_MS);
    service_while_busy();
    ticks_left--;
    if (ticks_left <= 0 || stop_requested) {
        set_wheels(0, 0);
        return 0;
    }
    return 1;
}

int settle()
{
    int i;
    set_wheels(0, 0);
    for (i = 0; i < SETTLE_TICKS; i++) {
        if (!tick()) {
            return 0;
        }
    }
    return 1;
}

int turn_to(int direction)
{
    int quarters;
    int ticks;
    int i;
    quarters = (direction - heading + 4) % 4;
    if (quarters == 0) {
        return 1;
    }
    ticks = TURN_QUARTER_TICKS;
    if (quarters == 2) {
        ticks = TURN_HALF_TICKS;
    }
    if (quarters == 3) {
        set_wheels(-TURN, TURN);
    } else {
        set_wheels(TURN, -TURN);
    }
    for (i = 0; i < ticks; i++) {
        if (!tick()) {
            return 0;
        }
    }
    heading = direction;
    return settle();
}

int back_off(int progress)
{
    int i;
    set_wheels(-DRIVE, -DRIVE);
    for (i = 0; i < progress / DRIVE; i++) {
        if (!tick()) {
            return 0;
        }
    }
    return settle();
}

/* Drive to the tape, square up on it, drive on to the next cell centre. */
int drive_one_cell()
{
    int left_cmd;
    int right_cmd;
    int progress;
    int i;
    int ticks;
    int squaring;
    left_cmd = DRIVE;
    right_cmd = DRIVE;
    set_wheels(left_cmd, right_cmd);
    progress = 0;
    ticks = 0;
    squaring = -1;
    for (i = 0; i < 3; i++) {
        streak[i] = 0;
        latched[i] = 0;
    }
    while (1) {
        if (!tick()) {
            return OUT_TIMEOUT;
        }
        ticks++;
        progress = progress + (left_cmd + right_cmd) / 2;
        if (touch()) {
            back_off(progress);
            return OUT_BUMPED;
        }
        if (ticks > TO_LINE_LIMIT_TICKS) {
            set_wheels(0, 0);
            return OUT_TIMEOUT;
        }
        read_sensors();
        for (i = 0; i < 3; i++) {
            if (line_counts[i] >= LINE_THRESHOLD) {
                streak[i]++;
            } else {
                streak[i] = 0;
            }
            if (streak[i] >= DEBOUNCE_TICKS) {
                latched[i] = 1;
            }
        }
        if (squaring < 0 && (latched[0] || latched[2])) {
            squaring = ticks;
        }
        if (squaring >= 0) {
            if ((latched[0] && latched[2]) || ticks - squaring > SQUARE_LIMIT_TICKS) {
                break;
            }
            left_cmd = latched[0] ? 0 : CREEP;
            right_cmd = latched[2] ? 0 : CREEP;
            set_wheels(left_cmd, right_cmd);
        } else if (ticks == APPROACH_FAST_TICKS) {
            left_cmd = CREEP;
            right_cmd = CREEP;
            set_wheels(left_cmd, right_cmd);
        }
    }
    set_wheels(DRIVE, DRIVE);
    for (i = 0; i < LINE_TO_CENTRE_TICKS; i++) {
        if (!tick()) {
            return OUT_TIMEOUT;
        }
        if (touch()) {
            back_off(DRIVE * i);
            return OUT_BUMPED;
        }
    }
    settle();
    return OUT_MOVED;
}

int do_move(int direction)
{
    ticks_left = MOVE_LIMIT_TICKS;
    stop_requested = 0;
    if (!turn_to(direction)) {
        return OUT_TIMEOUT;
    }
    read_sensors();
    if (ir_counts[0] >= IR_THRESHOLD) {
        return OUT_BLOCKED;
    }
    return drive_one_cell();
}

/* ---- requests ---- */
void cache_store(int len)
{
    int i;
    cache_valid = 1;
    cache_seq = frame_seq;
    cache_type = frame_type;
    cache_len = frame_len;
    for (i = 0; i < frame_len; i++) {
        cache_payload[i] = frame_payload[i];
    }
    for (i = 0; i < len; i++) {
        cache_reply[i] = tx[i];
    }
    cache_reply_len = len;
}

int is_repeat()
{
    int i;
    if (!cache_valid || cache_seq != frame_seq || cache_type != frame_type || cache_len != frame_len) {
        return 0;
    }
    for (i = 0; i < frame_len; i++) {
        if (cache_payload[i] != frame_payload[i]) {
            return 0;
        }
    }
    return 1;
}

void handle_frame()
{
    int seq;
    int outcome;
    int len;
    seq = frame_seq;
    if ((frame_flags & FLAG_ACK) || ((frame_flags >> 2) & 3) != 0) {
        return;
    }
    if (is_repeat()) {
        send(cache_reply, cache_reply_len);
        return;
    }
    if (frame_type != MSG_HELLO && !greeted) {
        reply_byte(seq, MSG_ERROR, ERR_NEED_HELLO);
        return;
    }
    if (frame_type == MSG_HELLO) {
        if (frame_len < 1 || frame_payload[0] != 1) {
            reply_byte(seq, MSG_ERROR, ERR_VERSION);
            return;
        }
        greeted = 1;
        cache_valid = 0;
        reply_payload[0] = 1;
        reply_payload[1] = (boot_id >> 8) & 0xFF;
        reply_payload[2] = boot_id & 0xFF;
        reply_payload[3] = 'h';
        reply_payload[4] = 'a';
        reply_payload[5] = 'n';
        reply_payload[6] = 'd';
        reply_payload[7] = 'y';
        reply_payload[8] = 'b';
        reply_payload[9] = 'o';
        reply_payload[10] = 'a';
        reply_payload[11] = 'r';
        reply_payload[12] = 'd';
        len = encode_frame(tx, FLAG_ACK | 4, seq, MSG_HELLO, reply_payload, 13);
    } else if (frame_type == MSG_SENSE) {
        read_sensors();
        reply_payload[0] = ir_counts[0];
        reply_payload[1] = ir_counts[1];
        reply_payload[2] = ir_counts[2];
        reply_payload[3] = ir_counts[3];
        reply_payload[4] = line_counts[0];
        reply_payload[5] = line_counts[1];
        reply_payload[6] = line_counts[2];
        reply_payload[7] = detection_bits();
        reply_payload[8] = heading;
        len = encode_frame(tx, FLAG_ACK | 4, seq, MSG_SENSE, reply_payload, 9);
    } else if (frame_type == MSG_MOVE) {
        if (frame_len != 2 || frame_payload[0] > 3) {
            reply_byte(seq, MSG_ERROR, ERR_BAD_PAYLOAD);
            return;
        }
        last_command_id = frame_payload[1];
        busy = 1;
        busy_seq = seq;
        outcome = do_move(frame_payload[0]);
        busy = 0;
        move_count++;
        read_sensors();
        reply_payload[0] = last_command_id;
        reply_payload[1] = outcome | (heading << 4);
        reply_payload[2] = detection_bits();
        len = encode_frame(tx, FLAG_ACK | 4, seq, MSG_MOVE, reply_payload, 3);
    } else if (frame_type == MSG_STOP) {
        set_wheels(0, 0);
        len = encode_frame(tx, FLAG_ACK | 4, seq, MSG_STOP, reply_payload, 0);
    } else if (frame_type == MSG_STATUS) {
        reply_payload[0] = busy;
        reply_payload[1] = last_command_id;
        reply_payload[2] = (move_count >> 8) & 0xFF;
        reply_payload[3] = move_count & 0xFF;
        len = encode_frame(tx, FLAG_ACK | 4, seq, MSG_STATUS, reply_payload, 4);
    } else {
        reply_byte(seq, MSG_ERROR, ERR_UNKNOWN_TYPE);
        return;
    }
    send(tx, len);
    cache_store(len);
}

void main()
{
    disable_pcode_serial();
    init_expbd_servos(1);
    set_wheels(0, 0);
    sci_init();
    parser_init();
    boot_id = peek(0x100E) << 8 | peek(0x100F);
    heading = 0;
    greeted = 0;
    cache_valid = 0;
    busy = 0;
    move_count = 0;
    rx_pending = 0;
    while (1) {
        while (peek(SCSR) & 0x20) {
            parser_put(peek(SCDR));
            last_rx_ms = mseconds();
            rx_pending = 1;
        }
        while (parser_next()) {
            handle_frame();
            rx_pending = 0;
        }
        if (rx_pending && mseconds() - last_rx_ms > (long)GAP_MS) {
            rx_pending = 0;
            if (parser_flush()) {
                handle_frame();
            }
        }
    }
}
