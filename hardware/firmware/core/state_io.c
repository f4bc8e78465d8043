/* Snapshots of the firmware core: every state variable of protocol.c and robot_core.c, copied
 * to or from one int array, so that a host (the twin) can save the robot and restore it
 * exactly. Load after requests.c. The same Interactive C subset as the rest of the core;
 * longs travel as two 16-bit halves. CORE_STATE_INTS bounds the array.
 */

#define CORE_STATE_INTS 360

/* A long at buf[n], buf[n + 1] as two 16-bit halves: `value` saved there (and returned), or
   the long loaded from there. A host whose int is wider keeps the halves as 0 to 65535:
   the high one is taken back signed (a negative long comes back negative). */
long long_io(int buf[], int n, long value, int save)
{
    long high;
    if (save) {
        buf[n] = (int)((value >> 16) & 0xFFFFL);
        buf[n + 1] = (int)(value & 0xFFFFL);
        return value;
    }
    high = (long)buf[n];
    if (high > 32767L) {
        high = high - 65536L;
    }
    return high * 65536L + ((long)buf[n + 1] & 0xFFFFL);
}

int core_state_io(int buf[], int save)
{
    int n;
    int i;
    n = 0;
    if (save) { buf[n] = frame_flags; } else { frame_flags = buf[n]; }
    n++;
    if (save) { buf[n] = frame_seq; } else { frame_seq = buf[n]; }
    n++;
    if (save) { buf[n] = frame_type; } else { frame_type = buf[n]; }
    n++;
    if (save) { buf[n] = frame_len; } else { frame_len = buf[n]; }
    n++;
    if (save) { buf[n] = rx_count; } else { rx_count = buf[n]; }
    n++;
    if (save) { buf[n] = rx_need; } else { rx_need = buf[n]; }
    n++;
    if (save) { buf[n] = queue_head; } else { queue_head = buf[n]; }
    n++;
    if (save) { buf[n] = queue_count; } else { queue_count = buf[n]; }
    n++;
    if (save) { buf[n] = residue_count; } else { residue_count = buf[n]; }
    n++;
    if (save) { buf[n] = stat_frames; } else { stat_frames = buf[n]; }
    n++;
    if (save) { buf[n] = stat_crc_errors; } else { stat_crc_errors = buf[n]; }
    n++;
    if (save) { buf[n] = stat_length_errors; } else { stat_length_errors = buf[n]; }
    n++;
    if (save) { buf[n] = stat_repaired; } else { stat_repaired = buf[n]; }
    n++;
    if (save) { buf[n] = boot_id; } else { boot_id = buf[n]; }
    n++;
    if (save) { buf[n] = platform; } else { platform = buf[n]; }
    n++;
    if (save) { buf[n] = greeted; } else { greeted = buf[n]; }
    n++;
    if (save) { buf[n] = heading; } else { heading = buf[n]; }
    n++;
    if (save) { buf[n] = last_command_id; } else { last_command_id = buf[n]; }
    n++;
    if (save) { buf[n] = cache_valid; } else { cache_valid = buf[n]; }
    n++;
    if (save) { buf[n] = cache_seq; } else { cache_seq = buf[n]; }
    n++;
    if (save) { buf[n] = cache_type; } else { cache_type = buf[n]; }
    n++;
    if (save) { buf[n] = cache_len; } else { cache_len = buf[n]; }
    n++;
    if (save) { buf[n] = cache_reply_len; } else { cache_reply_len = buf[n]; }
    n++;
    if (save) { buf[n] = job_seq; } else { job_seq = buf[n]; }
    n++;
    if (save) { buf[n] = phase; } else { phase = buf[n]; }
    n++;
    if (save) { buf[n] = phase_ticks; } else { phase_ticks = buf[n]; }
    n++;
    if (save) { buf[n] = phase_length; } else { phase_length = buf[n]; }
    n++;
    if (save) { buf[n] = after_settle; } else { after_settle = buf[n]; }
    n++;
    if (save) { buf[n] = move_ticks; } else { move_ticks = buf[n]; }
    n++;
    if (save) { buf[n] = target; } else { target = buf[n]; }
    n++;
    if (save) { buf[n] = outcome; } else { outcome = buf[n]; }
    n++;
    if (save) { buf[n] = left_cmd; } else { left_cmd = buf[n]; }
    n++;
    if (save) { buf[n] = right_cmd; } else { right_cmd = buf[n]; }
    n++;
    if (save) { buf[n] = drive_ticks; } else { drive_ticks = buf[n]; }
    n++;
    if (save) { buf[n] = square_tick; } else { square_tick = buf[n]; }
    n++;
    if (save) { buf[n] = squarings; } else { squarings = buf[n]; }
    n++;
    if (save) { buf[n] = frame_handled; } else { frame_handled = buf[n]; }
    n++;
    if (save) { buf[n] = core_needs; } else { core_needs = buf[n]; }
    n++;
    if (save) { buf[n] = out_pulse_left; } else { out_pulse_left = buf[n]; }
    n++;
    if (save) { buf[n] = out_pulse_right; } else { out_pulse_right = buf[n]; }
    n++;
    for (i = 0; i < MAX_PAYLOAD; i++) {
        if (save) { buf[n] = frame_payload[i]; } else { frame_payload[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < MAX_FRAME; i++) {
        if (save) { buf[n] = rx_buf[i]; } else { rx_buf[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < QUEUE_SIZE; i++) {
        if (save) { buf[n] = queue[i]; } else { queue[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < MAX_FRAME; i++) {
        if (save) { buf[n] = residue[i]; } else { residue[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < MAX_PAYLOAD; i++) {
        if (save) { buf[n] = cache_payload[i]; } else { cache_payload[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < MAX_FRAME; i++) {
        if (save) { buf[n] = cache_reply[i]; } else { cache_reply[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < 2; i++) {
        if (save) { buf[n] = job_payload[i]; } else { job_payload[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < 2; i++) {
        if (save) { buf[n] = turn_carry[i]; } else { turn_carry[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < 3; i++) {
        if (save) { buf[n] = streak[i]; } else { streak[i] = buf[n]; }
        n++;
    }
    for (i = 0; i < 3; i++) {
        if (save) { buf[n] = latched[i]; } else { latched[i] = buf[n]; }
        n++;
    }
    move_count = long_io(buf, n, move_count, save);
    n = n + 2;
    progress = long_io(buf, n, progress, save);
    n = n + 2;
    if (save) { buf[n] = square_side; } else { square_side = buf[n]; }
    n++;
    if (save) { buf[n] = turned; } else { turned = buf[n]; }
    n++;
    if (save) { buf[n] = trim; } else { trim = buf[n]; }
    n++;
    if (save) { buf[n] = job_type; } else { job_type = buf[n]; }
    n++;
    if (save) { buf[n] = job_len; } else { job_len = buf[n]; }
    n++;
    if (save) { buf[n] = sweep_free; } else { sweep_free = buf[n]; }
    n++;
    if (save) { buf[n] = sweep_streak; } else { sweep_streak = buf[n]; }
    n++;
    if (save) { buf[n] = edge_count; } else { edge_count = buf[n]; }
    n++;
    if (save) { buf[n] = edge_first; } else { edge_first = buf[n]; }
    n++;
    edge_offsets = long_io(buf, n, edge_offsets, save);
    n = n + 2;
    if (save) { buf[n] = align_quarters; } else { align_quarters = buf[n]; }
    n++;
    for (i = 0; i < LEVEL_WORDS; i++) {
        if (save) { buf[n] = sweep_levels[i]; } else { sweep_levels[i] = buf[n]; }
        n++;
    }
    edge_squares = long_io(buf, n, edge_squares, save);
    n = n + 2;
    if (save) { buf[n] = fit_next; } else { fit_next = buf[n]; }
    n++;
    if (save) { buf[n] = fit_best; } else { fit_best = buf[n]; }
    n++;
    fit_score = long_io(buf, n, fit_score, save);
    n = n + 2;
    for (i = 0; i < 4; i++) {
        fit_sum[i] = long_io(buf, n, fit_sum[i], save);
        n = n + 2;
        if (save) { buf[n] = fit_count[i]; } else { fit_count[i] = buf[n]; }
        n++;
    }
    period_total_ms = long_io(buf, n, period_total_ms, save);
    n = n + 2;
    period_count = long_io(buf, n, period_count, save);
    n = n + 2;
    if (save) { buf[n] = period_longest_ms; } else { period_longest_ms = buf[n]; }
    n++;
    if (save) { buf[n] = period_busy; } else { period_busy = buf[n]; }
    n++;
    return n;
}

int core_save(int buf[])
{
    return core_state_io(buf, 1);
}

int core_load(int buf[])
{
    return core_state_io(buf, 0);
}
