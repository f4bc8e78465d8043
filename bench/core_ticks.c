/* The firmware core's control ticks, timed in CPU cycles on a 16-bit-int AVR (simavr).
 *
 * Built by bench/firmware.py with avr-gcc for an ATmega1284P at 16 MHz, against the core in
 * the include path (today's, or an earlier one from git). Timer1 counts every cycle; each
 * core_tick() is timed, and per phase the program prints
 *     <job> <phase> <ticks> <most cycles a tick> <cycles in all>
 * for one MOVE (turn, drive over the tape, run-in) and one ALIGN among rough cubes (the
 * front IR's verdict changing every quarter turn, a third of the readings flipped), then
 * "end".
 */

#include "protocol.c"
#include "robot_core.c"
#include "motion.c"
#include "align.c"
#include "tick.c"
#include "requests.c"
#include "state_io.c"

#include "harness_out.h" /* tests/hardware/: text and numbers out of USART0, the stop */

#define PHASES 16

static volatile unsigned long overflows;
static long t;
static long noise_state;
static int rough;
static unsigned long most[PHASES];
static unsigned long spent[PHASES];
static long ticks[PHASES];

ISR(TIMER1_OVF_vect)
{
    overflows++;
}

static unsigned long cycles_now(void)
{
    unsigned long high;
    unsigned int low;
    uint8_t flags = SREG;
    cli();
    low = TCNT1;
    high = overflows;
    if ((TIFR1 & (1 << TOV1)) && low < 32768u) {
        high++; /* the counter wrapped after the interrupts were held */
    }
    SREG = flags;
    return (high << 16) | low;
}

static void sensors(void)
{
    int on = t >= 120 && t <= 123; /* after the quarter turn and its settle */
    in_ir[0] = 10;
    if (rough) {
        in_ir[0] = ((t * 100L + 5257L) / (long)TURN_QUARTER_CENTITICKS) % 2L ? 200 : 10;
        noise_state = (noise_state * 75L + 74L) % 65537L;
        if (noise_state % 3L == 0L) {
            in_ir[0] = in_ir[0] == 200 ? 10 : 200;
        }
    }
    in_ir[1] = 20;
    in_ir[2] = 8;
    in_ir[3] = 200;
    in_line[0] = on ? 210 : 30;
    in_line[1] = on ? 205 : 35;
    in_line[2] = on ? 200 : 28;
    in_touch = 0;
}

static void request(int seq, int type, int b0, int b1, int n)
{
    int frame[MAX_FRAME];
    int body[MAX_PAYLOAD];
    int len;
    int i;
    body[0] = b0;
    body[1] = b1;
    len = encode_frame(frame, 0, seq, type, body, n);
    for (i = 0; i < len; i++) {
        core_rx(frame[i]);
    }
    while (core_next_frame() >= 0) {
        sensors();
        core_handle();
    }
    out_tx_len = 0;
}

/* Time every tick of the job under way until the core is idle; print its phases. */
static void time_job(const char *job)
{
    int k;
    int ran;
    unsigned long began;
    unsigned long took;
    for (k = 0; k < PHASES; k++) {
        most[k] = spent[k] = 0;
        ticks[k] = 0;
    }
    t = 0;
    while (phase != PH_IDLE && t < 2000) {
        sensors();
        ran = phase;
        began = cycles_now();
        if (core_tick()) {
            t++;
        }
        took = cycles_now() - began;
        out_tx_len = 0;
        if (ran >= 0 && ran < PHASES) {
            ticks[ran]++;
            spent[ran] += took;
            if (took > most[ran]) {
                most[ran] = took;
            }
        }
    }
    for (k = 0; k < PHASES; k++) {
        if (ticks[k] > 0) {
            out_text(job);
            out_char(' ');
            out_int(k);
            out_char(' ');
            out_int(ticks[k]);
            out_char(' ');
            out_int((long)most[k]);
            out_char(' ');
            out_int((long)spent[k]);
            out_char('\n');
        }
    }
}

int main(void)
{
    TCCR1A = 0;
    TCCR1B = 1 << CS10; /* every cycle */
    TIMSK1 = 1 << TOIE1;
    sei();
    noise_state = 1L;
    core_boot(0x1234, 'T');
    request(1, MSG_HELLO, 1, 0, 1);
    rough = 0;
    request(2, MSG_MOVE, 1, 7, 2); /* a quarter turn, then a drive over the tape */
    time_job("move");
    rough = 1;
    request(3, MSG_ALIGN, 96, 0, 1);
    time_job("align");
    out_text("end\n");
    out_stop();
    return 0;
}
