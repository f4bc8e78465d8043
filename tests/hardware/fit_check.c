/* ALIGN's sector fit against a full count: for random sweeps, the sums the core keeps (counted
 * in during the sweep, then moved a candidate way at a time by fit_shift) must give every
 * candidate the score that counting all 291 readings into that candidate's sectors gives.
 *
 * Built for the host and for the 16-bit AVR by tests/hardware/test_core_align.py; prints
 *     sweeps <n> candidates <n> mismatches <n> best_differs <n>
 * then "end".
 */

#include "protocol.c"
#include "robot_core.c"
#include "motion.c"
#include "align.c"
#include "tick.c"
#include "requests.c"
#include "state_io.c"

#include "harness_out.h"

#define SWEEPS 60

static long noise = 7L;
static int levels[SWEEP_TICKS + 1];

static int draw(int below)
{
    noise = (noise * 75L + 74L) % 65537L; /* no product past 32 bits */
    return (int)(noise % (long)below);
}

/* The score of candidate way `c`, every reading counted into its sector afresh: sector
 * floor((100 (t - 2c) + half a quarter) / quarter) mod 4, in floating point. */
static long full_score(int c)
{
    long sum[4] = {0L, 0L, 0L, 0L};
    long count[4] = {0L, 0L, 0L, 0L};
    long total = 0L;
    long score = 0L;
    long d;
    double place;
    int t;
    int k;
    for (t = 1; t <= SWEEP_TICKS; t++) {
        place = ((double)(t - c * FIT_STEP_TICKS) * 100.0 + QUARTER_HALF_CENTITICKS)
                / (double)TURN_QUARTER_CENTITICKS;
        k = ((int)(place + 8.0)) % 4; /* + 8 quarters: floor of a positive number */
        sum[k] += levels[t];
        count[k]++;
        total += levels[t];
    }
    for (k = 0; k < 4; k++) {
        d = ((long)SWEEP_TICKS * sum[k] - count[k] * total) / 64L;
        score += d * d;
    }
    return score;
}

int main(void)
{
    long mismatches = 0L;
    long best_differs = 0L;
    long candidates = 0L;
    long best;
    long full;
    int best_c;
    int s;
    int c;
    int kind;
    for (s = 0; s < SWEEPS; s++) {
        core_start_align(1, -1);
        kind = s % 3; /* noise everywhere, walls every quarter turn, or a few bright spots */
        for (phase_ticks = 0; phase_ticks < SWEEP_TICKS;) {
            in_ir[0] = draw(256);
            if (kind == 1) {
                in_ir[0] = ((phase_ticks * 100L + 40L * s) / 7257L) % 2L ? 200 + draw(50) : draw(40);
            } else if (kind == 2) {
                in_ir[0] = draw(10) == 0 ? 255 : draw(30);
            }
            phase_ticks++;
            keep_level();
            levels[phase_ticks] = in_ir[0] >> 4;
        }
        best = -1L;
        best_c = 0;
        for (c = 0; c < FIT_CANDIDATES; c++) {
            full = full_score(c);
            if (full > best) {
                best = full;
                best_c = c;
            }
            if (fit_sums_score() != full) {
                mismatches++;
            }
            candidates++;
            fit_some(1);
        }
        if (fit_best != best_c) {
            best_differs++;
        }
    }
    out_text("sweeps ");
    out_int(SWEEPS);
    out_text(" candidates ");
    out_int(candidates);
    out_text(" mismatches ");
    out_int(mismatches);
    out_text(" best_differs ");
    out_int(best_differs);
    out_text("\nend\n");
    out_stop();
    return 0;
}
