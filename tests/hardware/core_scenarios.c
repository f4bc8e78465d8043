/* Scenario runner for the firmware core: scripted sensor streams in, a trace out.
 *
 * The same file builds for the host (gcc) and for a 16-bit-int AVR (avr-gcc, run in simavr):
 * tests/hardware/test_core_scenarios.py compares the two traces line for line and checks
 * what each scenario must show. A trace line is printed whenever an output changes:
 *     <scenario> <t> <phase> <pulse left> <pulse right> <needs> [tx <hex bytes>]
 * where t counts the control periods since the scenario's move began.
 */

#include "protocol.c"
#include "robot_core.c"
#include "motion.c"
#include "align.c"
#include "tick.c"
#include "requests.c"
#include "state_io.c"

#include "harness_out.h"

static void out_hex(int b)
{
    const char *hex = "0123456789abcdef";
    out_char(hex[(b >> 4) & 15]);
    out_char(hex[b & 15]);
}

/* ---- the scripted world ---- */
static int scenario;
static long t;            /* control periods since the move began */
static int ir_front;      /* front IR count */
static long line_from;    /* the tape under the sensors for t in [line_from, line_to] */
static long line_to;
static int line_left_only; /* only the left sensor ever sees the tape */
static int line_lag;      /* > 0: the right sensor sees it this many periods late; < 0 the left */
static long touch_at;     /* the bumper closes at t >= touch_at (-1: never) */
static long arc_shift;    /* >= 0: the front IR alternates free and blocked every quarter turn
                             of an ALIGN's sweep, shifted by this [1/100 period]; -1: ir_front */
static int arc_noise;     /* 1: a third of those readings, drawn from noise_state, the other
                             verdict's (rough cubes' scatter) */
static long noise_state;
static int timed;         /* 1: the platform tells the core each period's start (10 ms; the
                             one at t = 37, 25 ms) */
static long timed_calls;  /* how many times it did */
static int last_phase = -1;
static int last_left = -1;
static int last_right = -1;
static int last_needs = -1;

static int tape_at(long late)
{
    return t >= line_from + late && t <= line_to + late;
}

static void sensors(void)
{
    int on = tape_at(0);
    in_ir[0] = ir_front;
    if (arc_shift >= 0) {
        in_ir[0] = ((t * 100L + arc_shift) / (long)TURN_QUARTER_CENTITICKS) % 2L ? 200 : 10;
        if (arc_noise) {
            noise_state = (noise_state * 75L + 74L) % 65537L; /* no product past 32 bits */
            if (noise_state % 3L == 0L) {
                in_ir[0] = in_ir[0] == 200 ? 10 : 200;
            }
        }
    }
    in_ir[1] = 20;
    in_ir[2] = 8;
    in_ir[3] = 200;
    in_line[0] = tape_at(line_lag < 0 ? -line_lag : 0) ? 210 : 30;
    in_line[1] = on && !line_left_only ? 205 : 35;
    in_line[2] = tape_at(line_lag > 0 ? line_lag : 0) && !line_left_only ? 200 : 28;
    in_touch = touch_at >= 0 && t >= touch_at;
}

static void trace(void)
{
    int i;
    if (phase == last_phase && out_pulse_left == last_left && out_pulse_right == last_right
        && core_needs == last_needs && out_tx_len == 0) {
        return;
    }
    last_phase = phase;
    last_left = out_pulse_left;
    last_right = out_pulse_right;
    last_needs = core_needs;
    out_int(scenario);
    out_char(' ');
    out_int(t);
    out_char(' ');
    out_int(phase);
    out_char(' ');
    out_int(out_pulse_left);
    out_char(' ');
    out_int(out_pulse_right);
    out_char(' ');
    out_int(core_needs);
    if (out_tx_len > 0) {
        out_text(" tx ");
        for (i = 0; i < out_tx_len; i++) {
            out_hex(out_tx[i]);
        }
        out_tx_len = 0;
    }
    out_char('\n');
}

static void feed(int bytes[], int n)
{
    int i;
    for (i = 0; i < n; i++) {
        core_rx(bytes[i]);
    }
    while (core_next_frame() >= 0) {
        sensors();
        core_handle();
    }
    trace();
}

static int frame[MAX_FRAME];
static int body[MAX_PAYLOAD];

static void request(int flags, int seq, int type, int b0, int b1, int n)
{
    int len;
    body[0] = b0;
    body[1] = b1;
    len = encode_frame(frame, flags, seq, type, body, n);
    feed(frame, len);
}

/* Run the move until it ends or `limit` periods pass; `stop_at` sends STOP at that period,
 * `interrupt_at` a request (type) during the move. */
static void run_move(long limit, long interrupt_at, int type, int seq)
{
    int began = 1; /* a control period begins with the next call */
    while (phase != PH_IDLE && t < limit) {
        sensors();
        if (timed && began) {
            core_period_began(t == 37 ? 25 : 10);
            timed_calls++;
        }
        began = core_tick();
        if (began) {
            t++;
        }
        trace();
        if (t == interrupt_at && phase != PH_IDLE) {
            if (type == MSG_MOVE) {
                request(2, seq, MSG_MOVE, 0, 7, 2);
            } else {
                request(0, seq, type, 0, 0, 0);
            }
            interrupt_at = -1;
        }
    }
}

static void begin(int n)
{
    scenario = n;
    t = 0;
    ir_front = 10;
    line_from = 40;
    line_to = 43;
    line_left_only = 0;
    line_lag = 0;
    touch_at = -1;
    arc_shift = -1;
    arc_noise = 0;
    noise_state = 1L;
    timed = 0;
    timed_calls = 0L;
    last_phase = -1;
    core_boot(0x1234, 'T');
    request(0, 1, MSG_HELLO, 1, 0, 1);
}

static void move(int seq, int direction, int id)
{
    request(0, seq, MSG_MOVE, direction, id, 2);
}

/* Scenario 18's ALIGN sweep with a third of the readings the other verdict (rough cubes). */
static void rough_align(int n)
{
    begin(n);
    arc_shift = (long)TURN_QUARTER_CENTITICKS - 2000L;
    arc_noise = 1;
    request(0, 2, MSG_ALIGN, 96, 0, 1);
}

/* A trace line of its own: "<scenario> <what> <value>". */
static void out_note(const char *what, long value)
{
    out_int(scenario);
    out_char(' ');
    out_text(what);
    out_char(' ');
    out_int(value);
    out_char('\n');
}

int main(void)
{
    int garbage[12];
    int i;
    int saved[CORE_STATE_INTS];
    int turns[8];
    int kept[5];
    int check[5];
    turns[0] = 1;
    turns[1] = 3;
    turns[2] = 0;
    turns[3] = 2;
    turns[4] = 1;
    turns[5] = 0;
    turns[6] = 3;
    turns[7] = 2;
    int n;
#ifdef __AVR__
    UCSR0B = (1 << TXEN0);
#endif
    /* 1: a move into a free cell, no turn */
    begin(1);
    move(2, 0, 11);
    run_move(1000, -1, 0, 0);
    /* 2: blocked by the front IR: no drive */
    begin(2);
    ir_front = 200;
    move(2, 0, 12);
    run_move(1000, -1, 0, 0);
    /* 3: touch while driving: back off what was driven */
    begin(3);
    touch_at = 25;
    move(2, 0, 13);
    run_move(1000, -1, 0, 0);
    /* 4: touch in the last stretch: back off to the cell centre */
    begin(4);
    touch_at = 110;
    move(2, 0, 14);
    run_move(1000, -1, 0, 0);
    /* 5: the watchdog: a half turn, the tape late, a touch at the end, a long back-off */
    begin(5);
    line_from = 340;
    line_to = 343;
    touch_at = 410;
    move(2, 2, 15);
    run_move(2000, -1, 0, 0);
    /* 6: no tape at all: the to-line limit */
    begin(6);
    line_from = 5000;
    line_to = 5001;
    move(2, 0, 16);
    run_move(2000, -1, 0, 0);
    /* 7: STOP mid-move aborts it; a retried STOP gets the cached acknowledgement */
    begin(7);
    move(2, 1, 17);
    run_move(1000, 30, MSG_STOP, 3);
    request(2, 3, MSG_STOP, 0, 0, 0);
    request(0, 4, MSG_STATUS, 0, 0, 0);
    /* 8: a retried MOVE: BUSY while it runs, the cached reply after, executed once */
    begin(8);
    move(5, 0, 7);
    run_move(1000, 10, MSG_MOVE, 5);
    request(2, 5, MSG_MOVE, 0, 7, 2);
    request(0, 6, MSG_STATUS, 0, 0, 0);
    /* 9: any frame during a move gets BUSY; the move's reply still answers the move */
    begin(9);
    move(8, 3, 21);
    run_move(1000, 50, MSG_SENSE, 9);
    request(2, 8, MSG_MOVE, 3, 21, 2);
    request(2, 9, MSG_SENSE, 0, 0, 0);
    /* 10: nothing but HELLO before HELLO, and again after a reboot */
    scenario = 10;
    t = 0;
    core_boot(0x0101, 'T');
    request(0, 1, MSG_SENSE, 0, 0, 0);
    request(0, 2, MSG_HELLO, 2, 0, 1);
    request(0, 3, MSG_HELLO, 1, 0, 1);
    request(0, 4, MSG_SENSE, 0, 0, 0);
    core_boot(0x0202, 'T');
    request(0, 5, MSG_SENSE, 0, 0, 0);
    request(0, 6, MSG_HELLO, 1, 0, 1);
    /* 11: garbage and half frames between commands */
    begin(11);
    for (i = 0; i < 12; i++) {
        garbage[i] = (i * 37 + 11) & 0xFF;
    }
    garbage[3] = PREAMBLE;
    garbage[4] = SYNC;
    feed(garbage, 12);
    n = encode_frame(frame, 0, 7, MSG_SENSE, body, 0);
    feed(frame, n - 3);
    request(0, 8, MSG_SENSE, 0, 0, 0);
    request(0, 9, MSG_BUSY, 0, 0, 0);
    request(1, 10, MSG_SENSE, 0, 0, 0);
    out_int(11);
    out_text(" stats ");
    out_int(stat_frames);
    out_char(' ');
    out_int(stat_crc_errors);
    out_char(' ');
    out_int(stat_length_errors);
    out_char('\n');
    /* 12: timed turns with the carried fraction: E, W, N, S, E, N, W, S; squaring on one side */
    begin(12);
    line_left_only = 1;
    line_from = 200;
    line_to = 203;
    for (i = 0; i < 8; i++) {
        t = 0;
        move(20 + i, turns[i], 40 + i);
        run_move(2000, -1, 0, 0);
    }
    /* 13: a snapshot mid-move restored into a fresh core continues the same */
    begin(13);
    move(2, 1, 50);
    run_move(60, -1, 0, 0);
    n = core_save(saved);
    core_boot(0x7777, 'T');
    core_load(saved);
    out_note("restored", n);
    run_move(1000, -1, 0, 0);
    /* 14: the same move as 13, never interrupted */
    begin(14);
    move(2, 1, 50);
    run_move(1000, -1, 0, 0);
    /* 15: the trim: straight moves that find the tape left first, a turn, right first, and
       left first again until the limit */
    begin(15);
    for (i = 0; i < 11; i++) {
        t = 0;
        line_lag = i < 3 ? 3 : i < 5 ? -5 : 8;
        line_from = i == 2 ? 200 : 40;
        line_to = line_from + 3;
        move(60 + i, i < 2 ? 0 : 1, 60 + i);
        run_move(2000, -1, 0, 0);
    }
    request(0, 80, MSG_STATUS, 0, 0, 0);
    /* 16: the trim across a power cycle, as a platform keeps it: the learned 60 with its
       word (then a straight move on it), -25 with its word, 60 with another word, 200 (past
       the limit) with its word, and memory that holds zeros */
    kept[0] = trim;
    kept[1] = -25;
    kept[2] = trim;
    kept[3] = 200;
    kept[4] = 0;
    for (i = 0; i < 5; i++) {
        check[i] = i == 2 ? core_trim_check(kept[i]) + 1 : i == 4 ? 0 : core_trim_check(kept[i]);
    }
    begin(16);
    for (i = 0; i < 5; i++) {
        t = i;
        last_phase = -1;
        core_boot(0x5000 + i, 'T');
        out_int(16);
        out_text(" kept ");
        out_int(core_keep_trim(kept[i], check[i]));
        out_char('\n');
        request(0, 1, MSG_HELLO, 1, 0, 1);
        request(0, 2, MSG_STATUS, 0, 0, 0);
        if (i == 0) {
            t = 0;
            move(3, 0, 90);
            run_move(2000, -1, 0, 0);
        }
    }
    /* 17: the trim set by TRIM: 25, STATUS, -60 (the byte 196), past the limit (61, the
       byte 195), two bytes, then 30 and a straight move on it, a TRIM during that move,
       and 0 (forgotten) */
    begin(17);
    request(0, 2, MSG_TRIM, 25, 0, 1);
    request(0, 3, MSG_STATUS, 0, 0, 0);
    request(0, 4, MSG_TRIM, 196, 0, 1);
    request(0, 5, MSG_TRIM, 61, 0, 1);
    request(0, 6, MSG_TRIM, 195, 0, 1);
    request(0, 7, MSG_TRIM, 0, 0, 2);
    request(0, 8, MSG_TRIM, 30, 0, 1);
    move(9, 0, 91);
    run_move(2000, 20, MSG_TRIM, 10);
    request(0, 11, MSG_TRIM, 0, 0, 1);
    request(0, 12, MSG_STATUS, 0, 0, 0);
    /* 18, 19: ALIGN with the front IR's verdict changing every quarter turn, its first edge
       20 and 50 periods into the sweep; a SENSE during it, a retried ALIGN after it */
    for (i = 0; i < 2; i++) {
        begin(18 + i);
        arc_shift = (long)TURN_QUARTER_CENTITICKS - 2000L - 3000L * (long)i;
        request(0, 2, MSG_ALIGN, 92 + i, 0, 1);
        run_move(2000, 100, MSG_SENSE, 3);
        request(2, 2, MSG_ALIGN, 92 + i, 0, 1);
        request(0, 4, MSG_STATUS, 0, 0, 0);
    }
    /* 20: ALIGN with nothing in reach all round, then with a two-byte payload */
    begin(20);
    request(0, 2, MSG_ALIGN, 94, 0, 1);
    run_move(2000, -1, 0, 0);
    request(0, 3, MSG_ALIGN, 95, 0, 2);
    /* 21: scenario 18's sweep with a third of the readings the other verdict */
    rough_align(21);
    run_move(2000, -1, 0, 0);
    /* 22: scenario 21's ALIGN, saved in the settle while the sector fit runs and restored
       into a core whose fit holds another robot's sums */
    rough_align(22);
    run_move(295, -1, 0, 0);
    n = core_save(saved);
    core_boot(0x7777, 'T');
    for (i = 0; i < 4; i++) {
        fit_sum[i] = 999L * (i + 1);
        fit_count[i] = 50 + i;
    }
    fit_next = 3;
    core_load(saved);
    out_note("restored", fit_next);
    run_move(2000, -1, 0, 0);
    /* 23: a platform that times its control periods, through a move; then STATUS */
    begin(23);
    timed = 1;
    move(2, 1, 61);
    run_move(1000, -1, 0, 0);
    out_note("timed", timed_calls);
    request(0, 3, MSG_STATUS, 0, 0, 0);
    out_text("end\n");
    out_stop();
    return 0;
}
