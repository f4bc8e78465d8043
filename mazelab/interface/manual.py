"""The user-interface mode before a learning run (paper §3.2): drive the robot N/E/S/W, read
each sensor, see where the camera puts it — on the twin or the real robot."""

from __future__ import annotations

import logging

from mazelab.directions import Direction
from mazelab.errors import ConfigError, MazelabError, ProtocolError
from mazelab.interface.backends import Backend
from mazelab.interface.squaring import knows_align
from mazelab.link.client import RobotClient
from mazelab.link.messages import (
    TRIM_LIMIT_PER_MILLE,
    StatusReply,
    describe_periods,
    describe_trim,
    trim_payload,
)
from mazelab.link.results import Readings
from mazelab.maze.model import Maze
from mazelab.vision.calibrate import calibrate_for_maze
from mazelab.vision.track import TrackingDetector

log = logging.getLogger(__name__)
HELP = (
    "commands: n | e | s | w (move one cell), sense (all sensors), where (camera), "
    "status (moves, servo trim), trim [PER_MILLE] (read or set the servo trim; 0 forgets "
    "it), align (a full turn on the spot, then square on the grid), stop, link (statistics), "
    "help, quit"
)


def format_readings(r: Readings, turned: int = 0) -> str:
    """The sensors as the lab reads them, one per line; the heading and the blocked ways on
    the floor, for a robot whose own heading frame a reboot `turned` (quarter turns)."""
    believed = f" (it believes {r.heading.name}: it rebooted)" if turned % 4 else ""
    return "\n".join(
        [
            f"heading {r.heading.turned(turned).name}{believed}",
            f"IR front/right/back/left counts {list(r.ir_counts)} detected {list(r.ir_detected)}",
            f"line left/middle/right counts {list(r.line_counts)} detected {list(r.line_detected)}",
            f"touch {r.touch}",
            "blocked N/E/S/W " + " ".join("yes" if b else "no" for b in r.blocked(turned)),
        ]
    )


def format_status(s: StatusReply) -> str:
    """A STATUS reply as the lab reads it, one line: busy, the last command, the moves since
    boot, the servo trim the firmware has learned and its control periods."""
    return (
        f"busy {s.busy}, last command {s.last_command_id}, moves since boot {s.moves}, "
        + describe_trim(s.trim_per_mille)
        + (" (firmware before c3)" if s.trim_per_mille is None else "")
        + f", {describe_periods(s)}"
    )


def set_trim_text(client: RobotClient, trim_per_mille: int | None) -> str:
    """The robot's servo trim, after setting it to `trim_per_mille` if given; a firmware
    without TRIM (before c5) is a ProtocolError that says what to do instead."""
    if trim_per_mille is None:
        return describe_trim(client.status().trim_per_mille)
    try:
        return f"set: {describe_trim(client.set_trim(trim_per_mille))}"
    except ProtocolError as exc:
        if "UNKNOWN_TYPE" not in str(exc):
            raise
        raise ProtocolError(
            f"{exc}: firmware {client.firmware} knows no TRIM (core version 5 and later do); "
            "load the firmware again to forget its trim"
        ) from None


def align_text(client: RobotClient, turned: int = 0) -> str:
    """ALIGN the robot and say how it ended, for a robot whose own heading frame a reboot
    `turned`; firmware without ALIGN (before c6) is a ProtocolError that says so."""
    if not knows_align(client.firmware):
        raise ProtocolError(
            f"firmware {client.firmware} knows no ALIGN (core version 6 and later do): load "
            "the firmware again"
        )
    result = client.align()
    return (
        f"align: {result.outcome.name} in {result.duration_s:.2f} s, heading "
        f"{result.readings.heading.turned(turned).name}, IR detected "
        f"{list(result.readings.ir_detected)}"
    )


def parse_trim(text: str) -> int:
    """A trim as typed [per mille]; ConfigError (a ValueError) naming what is allowed."""
    try:
        value = int(text)
        trim_payload(value)  # within the firmware's limit
    except ValueError:
        allowed = f"an integer from -{TRIM_LIMIT_PER_MILLE} to {TRIM_LIMIT_PER_MILLE}"
        raise ConfigError("trim", text, allowed=allowed) from None
    return value


class ManualSession:
    """One robot and camera under manual control; `execute` runs one typed command."""

    def __init__(self, backend: Backend, maze: Maze) -> None:
        self.backend = backend
        self.maze = maze
        self.client = RobotClient(backend.link)
        self.calibration = calibrate_for_maze(backend.camera.grab(), maze)
        self.detector = TrackingDetector()
        self.turned = 0  # quarter turns the robot's own frame turned at its reboots
        self.client.on_reboot = self._on_reboot
        hello = self.client.hello()
        self.greeting = (
            f"robot: firmware {hello.firmware}, protocol {hello.version}, "
            f"boot id {hello.boot_id:04x}; {HELP}"
        )

    def where(self) -> str:
        """Where the camera sees the disc."""
        found = self.detector(self.backend.camera.grab(), self.calibration)
        if not found.found or found.cell is None:
            return "camera: no robot in view"
        x, y = self.calibration.disc_floor_point(found.u, found.v)
        return (
            f"camera: cell {list(found.cell)} at pixel ({found.u:.1f}, {found.v:.1f}), "
            f"{x:.2f} cells east and {y:.2f} cells south of the maze's north-west corner, "
            f"confidence {found.confidence:.2f}"
        )

    def execute(self, line: str) -> str | None:
        """Run one command; returns what to print, or None to quit. Bad commands answer
        with the help line (the session goes on)."""
        word = line.strip().lower()
        if word in ("quit", "exit", "q"):
            return None
        simple = {
            "": lambda: HELP,
            "help": lambda: HELP,
            "?": lambda: HELP,
            "sense": lambda: format_readings(self.client.sense(), self.turned),
            "where": self.where,
            "status": lambda: format_status(self.client.status()),
            "align": lambda: align_text(self.client, self.turned) + "\n" + self.where(),
            "stop": self._stop,
            "link": self._link,
        }
        if word in simple:
            return simple[word]()
        if word.split()[0] == "trim":
            return self._trim(word.split()[1:])
        try:
            direction = Direction.parse(word)
        except ValueError:
            return f"unknown command {line.strip()!r}; {HELP}"
        reboots = self.client.stats.reboots
        result = self.client.move(Direction((int(direction) - self.turned) % 4))
        rebooted = self.client.stats.reboots > reboots
        note = "the robot rebooted; n, e, s, w keep their ways on the floor\n" if rebooted else ""
        return (
            f"{note}move {direction.name}: {result.outcome.name} in {result.duration_s:.2f} s, "
            f"heading {result.readings.heading.turned(self.turned).name}, IR detected "
            f"{list(result.readings.ir_detected)}\n" + self.where()
        )

    def _on_reboot(self, turned: int) -> None:
        """A reboot turned the robot's own heading frame (it believes N where it stands)."""
        self.turned = (self.turned + turned) % 4

    def _trim(self, given: list[str]) -> str:
        if len(given) > 1:
            return f"trim takes one number; {HELP}"
        try:
            value = parse_trim(given[0]) if given else None
        except ValueError as exc:
            return f"{exc}; the trim is unchanged"
        return set_trim_text(self.client, value)

    def _stop(self) -> str:
        self.client.stop()
        return "stopped"

    def _link(self) -> str:
        stats = self.client.stats.as_dict()
        return "link: " + ", ".join(f"{k} {v:g}" for k, v in stats.items())

    def close(self) -> None:
        """Release the backend."""
        try:
            self.client.stop()
        except MazelabError as exc:
            log.warning("could not stop the robot: %s", exc)
        self.backend.close()
