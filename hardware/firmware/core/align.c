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
 * The reply is a MOVE's (command id, outcome | heading << 4, detections). Load after
 * motion.c and before tick.c; the same Interactive C subset as robot_core.c.
 */

#define SWEEP_TICKS 291             /* a little over one full turn: 4 x 72.57 periods */
#define SWEEP_LAG_CENTITICKS 400    /* an edge is read this late: the servo ramp, the debounce */
#define QUARTER_HALF_CENTITICKS 3628
#define OUT_NO_EDGE 1

int sweep_free;         /* the front IR's debounced verdict: 1 free, 0 blocked, -1 not read */
int sweep_streak;       /* readings in a row against that verdict */
int edge_count;
int edge_first;         /* the sweep period of the first edge */
long edge_offsets;      /* the edges' offsets from the first, modulo a quarter [1/100 period] */
int align_quarters;     /* quarter turns counter-clockwise the ALIGN made */

/* Begin an ALIGN; its reply answers `seq` (-1: none). */
void core_start_align(int command_id, int seq)
{
    last_command_id = command_id & 0xFF;
    job_seq = seq;
    job_type = MSG_ALIGN;
    job_len = 1;
    job_payload[0] = command_id & 0xFF;
    move_ticks = 0;
    edge_count = 0;
    edge_first = 0;
    edge_offsets = 0L;
    sweep_free = -1;
    sweep_streak = 0;
    align_quarters = 0;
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
    }
    edge_count++;
}

/* One period of the sweep: the front IR's verdict, and an edge where it changed. */
void sweep_step()
{
    int free_now;
    phase_ticks++;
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
    nearest = way_near_start();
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
