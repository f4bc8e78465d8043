/* The firmware core's ALIGN: a robot standing askew sets itself square on the maze's grid.
 *
 * A robot whose body scraped a cube can stand 20-50 degrees off every way, where each of
 * its four timed headings sees a cube or the border and every MOVE is refused. ALIGN turns
 * it one full turn on the spot at turning speed, reading the front IR every control period.
 * Cubes and the border fill whole cells, so what the front IR sees changes near the
 * diagonals between the grid's ways: each change of its verdict (debounced) is an edge, half
 * a quarter turn from a way, and the edges' mean position modulo a quarter turn places the
 * ways. The robot then turns the short way onto the nearest way and takes the quarter turns
 * it made, from the way nearest its start (the one it believed it faced), into its heading;
 * a robot that stood near 45 degrees off may take the other (the host checks the heading
 * against the map). Nothing in reach all round (no edge) leaves it where it began: outcome NO_EDGE.
 *
 * Rough cubes scatter the IR: a reading can be a fifth or five times the smooth one, so the
 * verdict flickers and most edges are noise. The sweep also keeps each reading, in 4-bit
 * levels, and while the robot settles after it a sector fit places the ways from all of them:
 * of the candidate ways a quarter turn round, the one whose four quarter-turn sectors differ
 * most in their mean reading (cubes and the border fill whole cells). The edges are trusted
 * (finer on smooth cubes, and right where only corner cubes are in reach, which the fit
 * takes for walls) when they agree among themselves, or with the fit; else the fit is.
 * The reply is a MOVE's (command id, outcome | heading << 4, detections). Load after
 * motion.c and before tick.c; the same Interactive C subset as robot_core.c.
 */

#define SWEEP_TICKS 291             /* a little over one full turn: 4 x 72.57 periods */
#define SWEEP_LAG_CENTITICKS 400    /* an edge is read this late: the servo ramp, the debounce */
#define QUARTER_HALF_CENTITICKS 3628
#define OUT_NO_EDGE 1
#define LEVEL_WORDS 97              /* the sweep's readings, three 4-bit levels an int */
#define FIT_STEP_TICKS 2            /* the sector fit's candidate ways lie this far apart, */
#define FIT_CANDIDATES 37           /* from 0 to 72 periods into the sweep: a quarter turn */
#define FIT_PER_PERIOD 6            /* scored each period of the settle after the sweep */
#define AGREE_CENTITICKS 900        /* edges this near the fitted way are trusted over it, */
#define EDGE_SPREAD_LIMIT 2250000L  /* as are edges whose offsets' variance is below this
                                       [(1/100 period)^2: 15 periods' standard deviation] */
#define EDGE_SQUARES_LIMIT 1500000000L /* the squares' sum stops growing here (a long) */

int sweep_free;         /* the front IR's debounced verdict: 1 free, 0 blocked, -1 not read */
int sweep_streak;       /* readings in a row against that verdict */
int edge_count;
int edge_first;         /* the sweep period of the first edge */
long edge_offsets;      /* the edges' offsets from the first, modulo a quarter [1/100 period] */
long edge_squares;      /* the sum of their squares */
int align_quarters;     /* quarter turns counter-clockwise the ALIGN made */
int sweep_levels[LEVEL_WORDS]; /* front IR reading k of the sweep, >> 4: word k / 3, nibble k % 3 */
int fit_next;           /* the next candidate way to score */
int fit_best;           /* the best scored so far */
long fit_score;         /* its score (-1: none yet) */
long fit_sum[4];        /* candidate fit_next's sectors: their readings' sum, */
int fit_count[4];       /* and their count (the sweep counts them in for the first) */

/* Begin an ALIGN; its reply answers `seq` (-1: none). */
void core_start_align(int command_id, int seq)
{
    int i;
    last_command_id = command_id & 0xFF;
    job_seq = seq;
    job_type = MSG_ALIGN;
    job_len = 1;
    job_payload[0] = command_id & 0xFF;
    move_ticks = 0;
    edge_count = 0;
    edge_first = 0;
    edge_offsets = 0L;
    edge_squares = 0L;
    sweep_free = -1;
    sweep_streak = 0;
    align_quarters = 0;
    for (i = 0; i < LEVEL_WORDS; i++) {
        sweep_levels[i] = 0;
    }
    for (i = 0; i < 4; i++) {
        fit_sum[i] = 0L;
        fit_count[i] = 0;
    }
    fit_next = 0;
    fit_best = 0;
    fit_score = -1L;
    begin_phase(PH_START, 0);
    core_needs = 0;
}

void start_sweep()
{
    out_motion = 1;
    set_wheels(-TURN, TURN);
    begin_phase(PH_SWEEP, SWEEP_TICKS);
}

void add_edge(int at)
{
    long d;
    if (edge_count == 0) {
        edge_first = at;
    } else {
        d = (long)(at - edge_first) * 100L + (long)QUARTER_HALF_CENTITICKS;
        d = d % (long)TURN_QUARTER_CENTITICKS - (long)QUARTER_HALF_CENTITICKS;
        edge_offsets = edge_offsets + d;
        if (edge_squares < EDGE_SQUARES_LIMIT) {
            edge_squares = edge_squares + d * d;
        }
    }
    edge_count++;
}

/* The sweep's reading `t` (from 1) as a 4-bit level. */
int level_at(int t)
{
    int word;
    word = (t - 1) / 3;
    return (sweep_levels[word] >> (4 * (t - 1 - 3 * word))) & 15;
}

/* Reading `t`, `level` of it, counted into its sector for the first candidate way. */
void fit_count_in(int t, int level)
{
    int sector;
    /* its place, half a quarter past the way at the sweep's start, over a quarter turn */
    sector = (int)((((long)t * 100L + (long)QUARTER_HALF_CENTITICKS)
                    / (long)TURN_QUARTER_CENTITICKS) % 4L);
    fit_sum[sector] = fit_sum[sector] + (long)level;
    fit_count[sector]++;
}

/* Keep the sweep's reading at `phase_ticks` (from 1), as a 4-bit level. */
void keep_level()
{
    int k;
    int level;
    k = phase_ticks - 1;
    level = in_ir[0];
    if (level > 255) {
        level = 255;
    }
    if (level < 0) {
        level = 0;
    }
    if (k >= 0 && k < SWEEP_TICKS) {
        sweep_levels[k / 3] = sweep_levels[k / 3] | ((level >> 4) << (4 * (k % 3)));
        fit_count_in(k + 1, level >> 4);
    }
}

/* One period of the sweep: the front IR's verdict, and an edge where it changed. */
void sweep_step()
{
    int free_now;
    phase_ticks++;
    keep_level();
    free_now = in_ir[0] < IR_THRESHOLD;
    if (sweep_free < 0) {
        sweep_free = free_now;
    } else if (free_now == sweep_free) {
        sweep_streak = 0;
    } else {
        sweep_streak++;
        if (sweep_streak >= DEBOUNCE_TICKS) {
            sweep_free = free_now;
            sweep_streak = 0;
            add_edge(phase_ticks - DEBOUNCE_TICKS + 1);
        }
    }
    if (phase_ticks >= phase_length) {
        settle_then(PH_ALIGN_TURN);
    }
}

/* The way of the grid nearest the sweep's start, as sweep periods from it [1/100]: half a
   quarter past the edges' mean. */
long way_near_start()
{
    long way;
    way = (long)edge_first * 100L + edge_offsets / (long)edge_count - SWEEP_LAG_CENTITICKS
          + (long)QUARTER_HALF_CENTITICKS;
    return (way + 8L * (long)TURN_QUARTER_CENTITICKS + (long)QUARTER_HALF_CENTITICKS)
           % (long)TURN_QUARTER_CENTITICKS - (long)QUARTER_HALF_CENTITICKS;
}

/* The sector fit's score of the candidate way whose sectors fit_sum and fit_count hold: how
   much the four quarter-turn sectors differ in their mean reading (between-sector spread,
   x 291 / 64 to stay in a long). */
long fit_sums_score()
{
    long total;
    long d;
    long score;
    int k;
    total = fit_sum[0] + fit_sum[1] + fit_sum[2] + fit_sum[3];
    score = 0L;
    for (k = 0; k < 4; k++) {
        d = ((long)SWEEP_TICKS * fit_sum[k] - (long)fit_count[k] * total) / 64L;
        score = score + d * d;
    }
    return score;
}

/* Reading `t` of the sweep, if it was read, moved from sector `from` to sector `to`. */
void move_reading(int t, int from, int to)
{
    int level;
    if (t >= 1 && t <= SWEEP_TICKS) {
        level = level_at(t);
        fit_sum[from] = fit_sum[from] - (long)level;
        fit_sum[to] = fit_sum[to] + (long)level;
        fit_count[from]--;
        fit_count[to]++;
    }
}

/* Move the sectors from the candidate way fit_next to the next, FIT_STEP_TICKS periods on.
   Candidate c's sectors are the first's moved c * FIT_STEP_TICKS periods on, so only the
   first FIT_STEP_TICKS readings of each of its sectors change: back one sector. The first
   candidate's sector j (mod 4 its index) starts at reading ceil((j quarters - half a
   quarter) / 100): walked here in whole periods and hundredths. */
void fit_shift()
{
    int j;
    int k;
    int start;
    int part;
    j = 0;
    start = fit_next * FIT_STEP_TICKS - QUARTER_HALF_CENTITICKS / 100;
    part = 99 - QUARTER_HALF_CENTITICKS % 100;
    while (start <= SWEEP_TICKS) {
        for (k = 0; k < FIT_STEP_TICKS; k++) {
            move_reading(start + k, j & 3, (j + 3) & 3);
        }
        j++;
        start = start + TURN_QUARTER_CENTITICKS / 100;
        part = part + TURN_QUARTER_CENTITICKS % 100;
        if (part >= 100) {
            start++;
            part = part - 100;
        }
    }
}

/* Score up to `n` more candidate ways of the sector fit, keeping the best. */
void fit_some(int n)
{
    long score;
    while (n > 0 && fit_next < FIT_CANDIDATES) {
        score = fit_sums_score();
        if (score > fit_score) {
            fit_score = score;
            fit_best = fit_next;
        }
        if (fit_next + 1 < FIT_CANDIDATES) {
            fit_shift();
        }
        fit_next++;
        n--;
    }
}

/* The way of the grid nearest the sweep's start by the sector fit [1/100 period]. */
long fitted_way()
{
    long way;
    way = (long)fit_best * (long)FIT_STEP_TICKS * 100L - SWEEP_LAG_CENTITICKS;
    return (way + 8L * (long)TURN_QUARTER_CENTITICKS + (long)QUARTER_HALF_CENTITICKS)
           % (long)TURN_QUARTER_CENTITICKS - (long)QUARTER_HALF_CENTITICKS;
}

/* The way nearest the sweep's start: the edges' where they agree among themselves or with
   the fit, else the fit's [1/100 period]. */
long agreed_way()
{
    long by_edges;
    long by_fit;
    long apart;
    long mean;
    by_edges = way_near_start();
    mean = edge_offsets / (long)edge_count;
    if (edge_squares / (long)edge_count - mean * mean <= EDGE_SPREAD_LIMIT) {
        return by_edges;
    }
    fit_some(FIT_CANDIDATES);
    by_fit = fitted_way();
    apart = (by_edges - by_fit + 8L * (long)TURN_QUARTER_CENTITICKS
             + (long)QUARTER_HALF_CENTITICKS) % (long)TURN_QUARTER_CENTITICKS
            - (long)QUARTER_HALF_CENTITICKS;
    if (apart > (long)AGREE_CENTITICKS || apart < -(long)AGREE_CENTITICKS) {
        return by_fit;
    }
    return by_edges;
}

/* Squared: the quarter turns made (counter-clockwise) into the heading believed. */
void align_done()
{
    heading = (heading + 4 - align_quarters % 4) % 4;
    outcome = OUT_MOVED;
    settle_then(PH_REPORT);
}

/* After the sweep's settle: the turn onto the nearest way, or NO_EDGE. */
void start_align_turn()
{
    long nearest;
    long r;
    int ticks;
    if (edge_count == 0) {
        report(OUT_NO_EDGE);
        return;
    }
    /* the way nearest the start is the one the robot believed it faced; from where the
       sweep ended onto the nearest way, the short way round */
    nearest = agreed_way();
    r = nearest - (long)SWEEP_TICKS * 100L
        + 8L * (long)TURN_QUARTER_CENTITICKS + (long)QUARTER_HALF_CENTITICKS;
    r = r % (long)TURN_QUARTER_CENTITICKS - (long)QUARTER_HALF_CENTITICKS;
    align_quarters = (int)(((long)SWEEP_TICKS * 100L + r - nearest
                            + (long)QUARTER_HALF_CENTITICKS) / (long)TURN_QUARTER_CENTITICKS);
    if (r < 0L) {
        ticks = (int)((50L - r) / 100L);
        set_wheels(TURN, -TURN);
    } else {
        ticks = (int)((r + 50L) / 100L);
        set_wheels(-TURN, TURN);
    }
    out_motion = 1;
    begin_phase(PH_ALIGN_TURN, ticks);
    if (ticks == 0) {
        align_done();
    }
}

void align_turn_step()
{
    phase_ticks++;
    if (phase_ticks >= phase_length) {
        align_done();
    }
}
