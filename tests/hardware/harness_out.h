/* Output for the C programs over the firmware core (core_scenarios.c, fit_check.c and
 * bench/core_ticks.c): text and numbers to stdout on the host, to USART0 on the AVR (simavr
 * prints what it is sent), and the program's end (the AVR sleeps with interrupts off:
 * simavr stops there).
 */

#ifdef __AVR__
#include <avr/io.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>
static void out_char(char c)
{
    while (!(UCSR0A & (1 << UDRE0))) {
    }
    UDR0 = c;
}

static void out_stop(void)
{
    cli();
    sleep_cpu();
}
#else
#include <stdio.h>
static void out_char(char c)
{
    putchar(c);
}

static void out_stop(void)
{
}
#endif

static void out_text(const char *s)
{
    while (*s) {
        out_char(*s++);
    }
}

static void out_int(long v)
{
    char digits[12];
    int n = 0;
    if (v < 0) {
        out_char('-');
        v = -v;
    }
    do {
        digits[n++] = (char)('0' + (int)(v % 10));
        v /= 10;
    } while (v > 0);
    while (n > 0) {
        out_char(digits[--n]);
    }
}
