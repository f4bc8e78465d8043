/* Maze robot firmware for the Handy Board (Motorola 68HC11), Interactive C: the platform layer.
 *
 * The robot's behaviour is the firmware core in core/ (frames, commands, the move state
 * machine), the same C the twin runs. This file is what only the Handy Board has: the main
 * loop at the control period, the servos on the expansion board, the analog and digital
 * ports, and the 68HC11's serial port (SCI) at 300 baud for the RF link. Load the files in
 * the order of handyboard.lis; main() starts at reset. Ports: wiring.md.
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

/* ---- 68HC11 serial (SCI) registers; the RF module is on the SCI at 300 baud ---- */
#define BAUD_REG 0x102B
#define SCSR 0x102E
#define SCDR 0x102F
#define BAUD_300 0x35
#define TIMER_HI 0x100E
#define TIMER_LO 0x100F
#define GAP_MS 100

long last_rx_ms;
int rx_pending;
long last_period_ms;    /* when the last control period began */

/* The servo trim and its check word where a power cycle or a reset keeps them (IC's
 * persistent globals; a new download leaves them arbitrary, and the check word then makes
 * the core start over at 0). Declared here, after the core, so that a download forgets
 * them: after trimming the servos by hand, load the firmware again. */
persistent int kept_trim;
persistent int kept_check;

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

/* Send what the core queued. */
void send_tx()
{
    int i;
    for (i = 0; i < out_tx_len; i++) {
        sci_put(out_tx[i]);
    }
    out_tx_len = 0;
}

/* Every sensor, whatever core_needs asks for: on the Handy Board a reading is cheap. */
void read_sensors()
{
    in_ir[0] = analog(IR_FRONT);
    in_ir[1] = analog(IR_RIGHT);
    in_ir[2] = analog(IR_BACK);
    in_ir[3] = analog(IR_LEFT);
    in_line[0] = analog(LINE_LEFT);
    in_line[1] = analog(LINE_MIDDLE);
    in_line[2] = analog(LINE_RIGHT);
    in_touch = digital(TOUCH_PORT);
}

/* Keep the trim the core has learned: the value, then its word (a power cut between the two
 * leaves a pair the next boot refuses, and the trim starts over at 0). */
void keep_trim()
{
    if (trim != kept_trim) {
        kept_trim = trim;
        kept_check = core_trim_check(trim);
    }
}

void drive_servos()
{
    servo0 = out_pulse_left;
    servo1 = out_pulse_right;
}

void receive()
{
    while (peek(SCSR) & 0x20) {
        core_rx(peek(SCDR));
        last_rx_ms = mseconds();
        rx_pending = 1;
    }
}

/* Answer every frame the parser finds (`needs` < 0: none). */
void answer(int needs)
{
    while (needs >= 0) {
        read_sensors();
        core_handle();
        drive_servos();
        send_tx();
        needs = core_next_frame();
    }
}

/* One control period: the core's decisions until one of them lets a period pass. */
void control_period()
{
    int period;
    while (1) {
        read_sensors();
        period = core_tick();
        drive_servos();
        send_tx();
        if (period || phase == PH_IDLE) {
            break;
        }
    }
}

/* Tell the core how long ago the last control period began (STATUS reports the periods'
   lengths: timed turns count periods), then run this one. */
void timed_period()
{
    long now;
    long gap;
    now = mseconds();
    gap = now - last_period_ms;
    if (gap > 32767L) {
        gap = 32767L;
    }
    last_period_ms = now;
    core_period_began((int)gap);
    control_period();
}

void main()
{
    long next_tick;
    disable_pcode_serial();
    init_expbd_servos(1);
    sci_init();
    /* the free-running timer at reset differs from power-up to power-up: a new boot id */
    core_boot((peek(TIMER_HI) << 8) | peek(TIMER_LO), 'H');
    core_keep_trim(kept_trim, kept_check);
    drive_servos();
    rx_pending = 0;
    next_tick = mseconds();
    last_period_ms = next_tick;
    while (1) {
        receive();
        answer(core_next_frame());
        if (rx_pending && mseconds() - last_rx_ms > (long)GAP_MS) {
            rx_pending = 0;
            answer(core_gap());
        }
        if (mseconds() >= next_tick) {
            next_tick = mseconds() + (long)TICK_MS;
            timed_period();
            keep_trim();
        }
    }
}
