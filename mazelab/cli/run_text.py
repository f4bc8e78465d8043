"""The summary `mazelab run` prints when a run ends, from its `summary.json`."""

from __future__ import annotations

import json

from mazelab.link.messages import describe_trim
from mazelab.runs.summary import RunSummary
from mazelab.vision.types import AS_MAPPED

_BACKEND_NAMES = {"twin": "twin", "real": "real robot"}


def _timeouts(summary: RunSummary) -> str:
    """The time-outs, and how many ended in the cell the MOVE was sent to (since 0.21.0)."""
    arrived = summary.get("timeouts_arrived", 0)
    made = f" ({arrived} in the cell asked: moves made)" if arrived else ""
    return f"{summary['timeouts']}{made}"


def _reboots(summary: RunSummary) -> str:
    """The robot's reboots the host saw (a new boot id), when there were any."""
    seen = summary["link"].get("reboots", 0)
    return f", robot reboots {seen} (each greeted again)" if seen else ""


def _aligns(summary: RunSummary) -> str:
    """The robot's ALIGNs (it squared itself), when there were any."""
    made = summary.get("aligns", 0)
    return f" (the robot squared itself {made} times, ALIGN)" if made else ""


def _echoes(summary: RunSummary) -> str:
    """The host's own frames heard back, when there were any (none counted before 0.24.0)."""
    heard = summary["link"].get("echoes", 0)
    return f", own frames heard back {heard} (the radio echoes)" if heard else ""


def _grab_retries(summary: RunSummary) -> str:
    """The lab camera's grabs tried again, when there were any (none before 0.23.0)."""
    retried = summary.get("camera", {}).get("grab_retries", 0)
    return f", camera grabs tried again {retried}" if retried else ""


def summary_text(summary: RunSummary) -> str:
    """The lines `mazelab run` prints at a run's end: what it learned, what went wrong on
    the way, where the time went, the firmware's trim, the camera and a warm start."""
    actions = summary["actions_per_trial"]
    path = summary["final_path_length"]
    lines = [
        f"{summary['maze']} on the {_BACKEND_NAMES[summary['backend']]}, {summary['learner']} "
        f"({summary['preset']}), {summary['trials']} trials, seed {summary['seed']}",
        f"actions per trial: {json.dumps(actions)}",
        f"total actions {summary['total_actions']}, final greedy path "
        + (
            f"not settled: it loops (shortest {summary['shortest_path']}; more trials or "
            "another learner, see the lab-preset table in docs/lab-runs.md)"
            if path is None
            else f"{path} (shortest {summary['shortest_path']})"
        ),
        f"corrections {summary['corrections']}, interventions {summary['interventions']}"
        + _aligns(summary)
        + ", "
        f"refused moves {summary['blocked']} (the IR saw an obstacle), "
        f"collisions {summary['touches']} (the bumper), timeouts {_timeouts(summary)}, "
        f"link retries {summary['link']['retries']}, CRC errors {summary['link']['crc_errors']}"
        + _reboots(summary)
        + _echoes(summary)
        + _grab_retries(summary),
        f"robot time {summary['robot_seconds']:.0f} s in {summary['wall_seconds']:.1f} s wall; "
        f"host {summary['host_ms_per_step']:.2f} ms per step "
        f"({summary.get('vision_ms_per_step', 0.0):.2f} of them finding the robot in the frame; "
        f"+ {summary['fsync_ms_per_step']:.2f} ms waiting on the disk's fsyncs)",
    ]
    if "servo_trim_per_mille" in summary:  # (summaries before 0.20.0 have none)
        lines.append(f"robot's firmware {summary['firmware_name']}: "
                     f"{describe_trim(summary['servo_trim_per_mille'])} at the end")  # fmt: skip
    seen_as = summary.get("camera", {}).get("seen_as", AS_MAPPED)
    if seen_as != AS_MAPPED:
        lines.append(f"camera: the frame shows the maze {seen_as} (told by its cubes; cells "
                     "named as the maze file has them)")  # fmt: skip
    warm = summary.get("warm_start")
    if warm:
        layout = "the same layout" if warm["same_layout"] else "another layout"
        dropped = f"; dropped {', '.join(warm['dropped'])}" if warm["dropped"] else ""
        lines.append(f"warm start from {warm['source']} (learned on {warm['source_maze']}, "
                     f"{layout}): carried {', '.join(warm['carried'])}{dropped}")  # fmt: skip
    return "\n".join(lines)
