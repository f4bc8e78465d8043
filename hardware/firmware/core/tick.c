/* The firmware core's control tick: each call makes one decision of the running MOVE
 * (motion.c) or ALIGN (align.c) and says which sensors the next call reads. Load after
 * align.c and before requests.c; the same Interactive C subset as robot_core.c.
 */

/* What the call after a control period reads, given the phase it will run in. */
void plan_needs()
{
    core_needs = 0;
    if (move_ticks > MOVE_LIMIT_TICKS) {
        core_needs = NEED_ALL;   /* the watchdog fires next: the reply carries every sensor */
    } else if (phase == PH_SETTLE && phase_ticks + 1 >= phase_length) {
        core_needs = NEED_ALL;
        if (after_settle == PH_CHECK) {
            core_needs = NEED_IR;
        }
        if (after_settle == PH_ALIGN_TURN) {
            core_needs = 0;
        }
    } else if (phase == PH_DRIVE) {
        core_needs = NEED_TOUCH | NEED_LINE;
        if (drive_ticks + 1 > TO_LINE_LIMIT_TICKS) {
            core_needs = NEED_ALL;
        }
    } else if (phase == PH_CENTRE) {
        core_needs = NEED_TOUCH;
    } else if (phase == PH_SWEEP) {
        core_needs = NEED_IR;
    }
}

/* The platform's clock, told as a control period begins: `gap_ms` since the one before
   began. The length of a period that began with a job running is kept for STATUS (timed
   turns and sweeps count periods: longer ones turn the robot further). */
void core_period_began(int gap_ms)
{
    if (period_busy) {
        period_total_ms = period_total_ms + (long)gap_ms;
        period_count = period_count + 1L;
        if (gap_ms > period_longest_ms) {
            period_longest_ms = gap_ms;
        }
    }
    period_busy = phase != PH_IDLE;
}

int core_tick()
{
    int have;
    have = core_needs;
    out_motion = 0;
    if (phase == PH_IDLE) {
        core_needs = 0;
        return 0;
    }
    if (phase != PH_REPORT && move_ticks > MOVE_LIMIT_TICKS) {
        report(OUT_TIMEOUT);
    }
    if (phase == PH_START && job_type == MSG_ALIGN) {
        start_sweep();
    } else if (phase == PH_START) {
        turned = start_turn();
        if (!turned) {
            check_front();
        }
    } else if (phase == PH_TURN) {
        phase_ticks++;
        if (phase_ticks >= phase_length) {
            heading = target;
            settle_then(PH_CHECK);
        }
    } else if (phase == PH_SETTLE) {
        phase_ticks++;
        if (after_settle == PH_ALIGN_TURN) {
            fit_some(FIT_PER_PERIOD);   /* the sector fit, a few candidates a period */
        }
        if (phase_ticks >= phase_length) {
            if (after_settle == PH_CHECK) {
                check_front();
            } else if (after_settle == PH_ALIGN_TURN) {
                start_align_turn();
            } else {
                begin_phase(PH_REPORT, 0);
            }
        }
    } else if (phase == PH_BACK) {
        phase_ticks++;
        if (phase_ticks >= phase_length) {
            settle_then(PH_REPORT);
        }
    } else if (phase == PH_DRIVE || phase == PH_CENTRE) {
        drive_step();
    } else if (phase == PH_SWEEP) {
        sweep_step();
    } else if (phase == PH_ALIGN_TURN) {
        align_turn_step();
    }
    if (phase == PH_REPORT) {
        /* the reply carries every sensor: now if this call read them all, else at once */
        if (have == NEED_ALL) {
            finish_move();
            core_needs = 0;
        } else {
            core_needs = NEED_ALL;
        }
        return 0;
    }
    move_ticks++;
    plan_needs();
    return 1;
}
