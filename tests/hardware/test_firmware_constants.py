"""The firmware core's calibration constants match the twin's robot.yaml."""

from __future__ import annotations

import re

from mazelab.link.messages import CONTROL_PERIOD_MS, TRIM_LIMIT_PER_MILLE
from tests.conftest import REPO_ROOT
from twin.params import load_robot_params


def _defines() -> dict[str, int]:
    path = REPO_ROOT / "hardware" / "firmware" / "core" / "robot_core.c"
    text = path.read_text(encoding="utf-8")
    return {m[1]: int(m[2]) for m in re.finditer(r"#define (\w+) (-?\d+)\b", text)}


def test_c_constants_equal_the_yaml_calibration() -> None:
    prm = load_robot_params()
    fw, dt = prm.firmware, prm.time_step_s
    expected = {
        "TICK_MS": round(dt * 1000),
        "IR_THRESHOLD": round(prm.ir.threshold_counts),
        "LINE_THRESHOLD": round(prm.line.threshold_counts),
        "TURN_QUARTER_CENTITICKS": round(fw.turn_time_per_quarter_s / dt * 100),
        "TURN_HALF_CENTITICKS": round(fw.turn_time_half_s / dt * 100),
        "APPROACH_FAST_TICKS": round(fw.approach_fast_m / fw.drive_speed_m_per_s / dt),
        "LINE_TO_CENTRE_TICKS": round(fw.line_to_centre_m / fw.drive_speed_m_per_s / dt),
        "TO_LINE_LIMIT_TICKS": round(fw.to_line_limit_s / dt),
        "SQUARE_LIMIT_TICKS": round(fw.square_limit_s / dt),
        "SETTLE_TICKS": fw.settle_ticks,
        "DEBOUNCE_TICKS": fw.debounce_ticks,
        "MOVE_LIMIT_TICKS": round(fw.move_time_limit_s / dt),
        "DRIVE": round(100 * fw.drive_command),
        "TURN": round(100 * fw.turn_command),
        "SQUARE": round(100 * fw.square_command),
        "CREEP": round(100 * fw.creep_command),
        "TRIM_GAIN": round(1000 * fw.trim_per_square_tick),
        "TRIM_LIMIT": round(1000 * fw.trim_limit),
    }
    defines = _defines()
    wrong = {k: (defines.get(k), v) for k, v in expected.items() if defines.get(k) != v}
    assert not wrong, f"robot_core.c (got, expected from robot.yaml): {wrong}"


def test_the_hosts_trim_limit_is_the_firmwares() -> None:
    """The host refuses a TRIM past the limit before sending it, and its parser vets
    repaired TRIM requests against it; the core's protocol.c, loaded before robot_core.c
    defines TRIM_LIMIT, spells the same limit out."""
    limit = _defines()["TRIM_LIMIT"]
    assert limit == TRIM_LIMIT_PER_MILLE, f"mazelab.link.messages: {TRIM_LIMIT_PER_MILLE}"
    protocol = (REPO_ROOT / "hardware" / "firmware" / "core" / "protocol.c").read_text()
    spelled = f"work[6] <= {limit} || work[6] >= {256 - limit}"
    assert spelled in protocol, f"protocol.c should vet a TRIM as `{spelled}`"


def test_the_hosts_control_period_is_the_firmwares() -> None:
    """STATUS's control periods are read against the period the firmware counts on."""
    assert _defines()["TICK_MS"] == CONTROL_PERIOD_MS, f"mazelab.link.messages: {CONTROL_PERIOD_MS}"
