"""The interface loop (paper §3.2 "Interface", Fig. 3): sense, see, correct, choose, move,
learn, log — the same code for the twin and the real robot.

One learning step: SENSE over the link; the camera says which cell the robot is in; if that
is not the cell the learner believes, the robot is commanded back until both agree; the
learner picks a direction (environmental-information learners see what the IR sees); MOVE;
reward (100 at the goal) and update; a step record before the command and one after. At the
goal the robot returns to the start by gradient descent on a distance field over the cells
it is known to have been in.
"""

from __future__ import annotations

import logging
import time
from collections import deque
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from learners.base import Learner
from learners.schedule import EpsilonSchedule
from mazelab.directions import Cell, Direction
from mazelab.envs.grid import GOAL_REWARD
from mazelab.errors import MazelabError, ProtocolError
from mazelab.link import Link
from mazelab.loop_state import LoopState
from mazelab.maze import Maze
from mazelab.maze_graph import descend
from mazelab.protocol import PROTOCOL_VERSION, airtime_s
from mazelab.robot import RobotClient
from mazelab.robot_types import MoveOutcome, MoveResult, Readings
from mazelab.vision.camera import Camera
from mazelab.vision.types import Calibration, Detection

log = logging.getLogger(__name__)
Detector = Callable[[Any, Calibration], Detection]
LOOK_ATTEMPTS = 3
RECENTRE_CELLS = 0.07  # 0.42 in of a 6-in cell: beyond this the robot drives out and back
SKIP_LINE_CELLS = 0.15  # this far toward a side, the line sensors are at its tape already


class CorrectionError(MazelabError):
    """Vision and the learner could not be brought to agree."""


class UnconfirmedCellError(CorrectionError):
    """The robot claimed a move into a cell it cannot be brought to (an obstacle, say)."""


class InterfaceLoop:
    """Runs learning trials over one robot client and one camera."""

    def __init__(
        self,
        maze: Maze,
        client: RobotClient,
        camera: Camera,
        calibration: Calibration,
        detector: Detector,
        learner: Learner,
        schedule: EpsilonSchedule,
        *,
        max_steps_per_trial: int = 20_000,
        max_corrections: int = 12,
        record: Callable[[dict[str, Any]], None] | None = None,
        place: Callable[[Cell], None] | None = None,
        max_interventions: int = 0,
    ) -> None:
        self.maze = maze
        self.client = client
        self.link: Link = client.link
        self.camera = camera
        self.calibration = calibration
        self.detector = detector
        self.learner = learner
        self.schedule = schedule
        self.max_steps_per_trial = max_steps_per_trial
        self.max_corrections = max_corrections
        self.place = place  # a lab assistant's hand: lifts the robot onto a cell
        self.max_interventions = max_interventions if place is not None else 0
        self.record = record or (lambda _: None)
        self.state = LoopState(cell=maze.start, known_free={maze.start})
        self.readings: Readings | None = None
        self.last_detection: Detection | None = None
        self.fresh_look = False  # no command since last_detection was taken

    # -- timing ---------------------------------------------------------------------------
    def _timed(self, phase: str, action: Callable[[], Any]) -> Any:
        sim0, wall0 = self.link.now_s(), time.perf_counter()
        result = action()
        self.state.phase_sim_s[phase] += self.link.now_s() - sim0
        self.state.phase_wall_s[phase] += time.perf_counter() - wall0
        return result

    # -- start-up -------------------------------------------------------------------------
    def initialise(self) -> None:
        """HELLO with a version check, then the robot checked (and corrected) onto the cell
        the learner starts from."""
        hello = self.client.hello()
        if hello.version != PROTOCOL_VERSION:
            raise ProtocolError(
                f"robot speaks protocol {hello.version}, this host {PROTOCOL_VERSION}"
            )
        log.info("robot %s, boot id %04x", hello.firmware, hello.boot_id)
        self.readings = self.client.sense()
        self.bring_to(self.state.cell)

    # -- vision and correction ----------------------------------------------------------
    def look(self) -> Cell | None:
        """The cell the camera sees the robot in (a few frames if it is not found at once).
        No command since the last look: the robot has not moved, that look still holds.
        Every cell the camera sees the robot in is known to be free."""
        if self.fresh_look and self.last_detection is not None:
            return self.last_detection.cell
        for _ in range(LOOK_ATTEMPTS):
            detection = self.detector(self.camera.grab(), self.calibration)
            if detection.found and detection.cell is not None:
                self.last_detection = detection
                self.fresh_look = True
                self.state.known_free.add(detection.cell)
                return detection.cell
        return None

    def _intervene(self, target: Cell, seen: Cell | None) -> bool:
        """Corrections ran out: if a hand is allowed, lift the robot onto `target` facing the
        way it believes it faces (counted and logged); False if none is left."""
        st = self.state
        if self.place is None or st.interventions >= self.max_interventions:
            return False
        st.interventions += 1
        st.heading_offset = 0
        st.pending_move = None
        self.record(
            {
                "kind": "intervention",
                "cell": list(target),
                "seen": None if seen is None else list(seen),
            }
        )
        log.warning("corrections ran out: the robot is placed on %s by hand", list(target))
        self.place(target)
        self.fresh_look = False
        return True

    def vision_state_dict(self) -> dict[str, Any]:
        """The last look and the tracker's window (a resumed run looks where this one would)."""
        det = self.last_detection
        return {
            "last": None
            if det is None
            else [det.u, det.v, None if det.cell is None else list(det.cell), det.confidence],
            "fresh": self.fresh_look,
            "tracker": getattr(self.detector, "last", None),
        }

    def load_vision_state_dict(self, data: dict[str, Any]) -> None:
        """Inverse of `vision_state_dict`."""
        last = data["last"]
        self.last_detection = (
            None
            if last is None
            else Detection(
                True,
                float(last[0]),
                float(last[1]),
                None if last[2] is None else (int(last[2][0]), int(last[2][1])),
                float(last[3]),
            )
        )
        self.fresh_look = bool(data["fresh"])
        if hasattr(self.detector, "last"):
            tracker = data["tracker"]
            self.detector.last = None if tracker is None else (float(tracker[0]), float(tracker[1]))

    def offset_in_cell(self) -> tuple[float, float]:
        """How far (in cells, east and south) the last seen disc is from its cell's centre."""
        det = self.last_detection
        if det is None or det.cell is None:
            return 0.0, 0.0
        x, y = self.calibration.disc_floor_point(det.u, det.v)
        return x - (det.cell[1] + 0.5), y - (det.cell[0] + 0.5)

    def recentre(self, cell: Cell) -> None:
        """Out to a known-free neighbour and back across the tape, for each axis on which the
        robot stands off its cell centre by more than RECENTRE_CELLS: crossing the tape is
        what resets the firmware's position along the axis it drives. It leaves on the side
        away from the offset where it can (toward it, the line sensors may already be past
        the tape and the drive overshoots a cell, which the correction then undoes)."""
        dx, dy = self.offset_in_cell()
        for off, (east_or_south, west_or_north) in (
            (dx, (Direction.E, Direction.W)),
            (dy, (Direction.S, Direction.N)),
        ):
            if abs(off) < RECENTRE_CELLS:
                continue
            away, toward = (
                (west_or_north, east_or_south) if off > 0 else (east_or_south, west_or_north)
            )
            out = next((d for d in (away, toward) if d.step(cell) in self.state.known_free), None)
            if out is None:
                continue
            self.record({"kind": "recentre_needed", "cell": list(cell), "offset": round(off, 3)})
            self.state.recentres += 1
            self._timed("correction", partial(self._drive, cell, out, "recentre"))
            self._timed(
                "correction", partial(self._drive, out.step(cell), out.opposite, "recentre")
            )
            self.bring_to(cell, recentre=False)

    def _offset_toward(self, direction: Direction) -> float:
        """How far (cells) the last seen disc stands from its cell centre toward `direction`."""
        dx, dy = self.offset_in_cell()
        dr, dc = direction.delta
        return dx * dc + dy * dr

    def bring_to(self, target: Cell, recentre: bool = True) -> int:
        """Command the robot until vision sees it on `target`, near its centre; returns the
        corrections made. A move the robot refuses twice is routed around (or, with no way
        round, the robot steps aside to a known-free cell and tries again)."""
        made = 0
        refused: dict[tuple[Cell, Direction], int] = {}
        while True:
            seen = self._timed("vision", self.look)
            self._check_heading(seen)
            if seen == target:
                if recentre:
                    self.recentre(target)
                return made
            if made >= self.max_corrections and self._intervene(target, seen):
                made = 0
                continue
            if made >= self.max_corrections:
                raise CorrectionError(
                    f"the robot cannot be brought to cell {list(target)}: the camera sees it in "
                    f"{'no cell' if seen is None else list(seen)} after {made} corrections"
                )
            made += 1
            if seen is None:
                continue
            avoid = {edge for edge, n in refused.items() if n >= 2}
            direction = self._route(seen, target, avoid)
            if self._offset_toward(direction) > SKIP_LINE_CELLS:
                back = direction.opposite
                if back.step(seen) in self.state.known_free:  # out the far side and in again
                    self.state.recentres += 1
                    self._timed("correction", partial(self._drive, seen, back, "recentre"))
                    self._timed(
                        "correction",
                        partial(self._drive, back.step(seen), direction, "recentre"),
                    )
                    continue
            result = self._timed(
                "correction", partial(self._drive, seen, direction, "correction", target)
            )
            self.state.corrections += 1
            if result.outcome is not MoveOutcome.MOVED:
                refused[(seen, direction)] = refused.get((seen, direction), 0) + 1
                if (
                    target not in self.state.known_free
                    and direction.step(seen) == target
                    and refused[(seen, direction)] >= 2
                ):
                    raise UnconfirmedCellError(
                        f"cell {list(target)} refuses the robot and the camera has never "
                        "seen it there"
                    )

    # -- heading --------------------------------------------------------------------------
    def _drive(
        self,
        cell: Cell,
        physical: Direction,
        purpose: str | None = None,
        target: Cell | None = None,
    ) -> MoveResult:
        """MOVE so that the robot goes `physical` on the floor, whatever its own heading
        belief is off by; remember the move so the next look can check where it went. With a
        `purpose` (correction, recentre, return) the command is logged before and after."""
        st = self.state
        command = Direction((int(physical) - st.heading_offset) % 4)
        if purpose is not None:
            intent: dict[str, Any] = {"kind": purpose, "cell": list(cell), "move": physical.name}
            if target is not None:
                intent["target"] = list(target)
            self.record(intent)
        clean_start = self._near_centre(0.2)
        self.fresh_look = False
        result = self.client.move(command)
        if purpose is not None:
            self.record({"kind": f"{purpose}_result", "outcome": result.outcome.name})
        moved = result.outcome is MoveOutcome.MOVED
        st.pending_move = (cell, int(physical)) if moved and clean_start else None
        return result

    def _near_centre(self, cells: float) -> bool:
        """Whether the last seen disc was within `cells` of its cell's centre on both axes."""
        dx, dy = self.offset_in_cell()
        return self.last_detection is not None and abs(dx) <= cells and abs(dy) <= cells

    def _check_heading(self, seen: Cell | None) -> None:
        """If the last move went another way than asked, the robot's heading belief is off by
        that many quarter turns: remember it and ask for directions accordingly."""
        st = self.state
        if st.pending_move is None or seen is None:
            return
        start, asked = st.pending_move
        st.pending_move = None
        if not self._near_centre(0.25):  # not a clean one-cell move: no evidence either way
            return
        for went in Direction:
            if went.step(start) == seen and int(went) != asked:
                st.heading_offset = (st.heading_offset + int(went) - asked) % 4
                st.heading_fixes += 1
                self.record(
                    {"kind": "heading", "reason": "moved astray", "offset": st.heading_offset}
                )
                return

    def physical_blocked(self, readings: Readings) -> tuple[bool, bool, bool, bool]:
        """The IR's blocked flags for N, E, S, W on the floor (belief rotated by the offset)."""
        believed = readings.blocked()
        k = self.state.heading_offset
        out = [False] * 4
        for d in range(4):
            out[(d + k) % 4] = believed[d]
        return (out[0], out[1], out[2], out[3])

    def _route(
        self, start: Cell, target: Cell, avoid: set[tuple[Cell, Direction]] | None = None
    ) -> Direction:
        """First move of a shortest route over known-free cells that uses no `avoid` edge;
        with no such route, a step to a known-free neighbour (else straight toward it)."""
        avoid = avoid or set()
        allowed = self.state.known_free | {target}
        previous: dict[Cell, tuple[Cell, Direction]] = {}
        queue = deque([start])
        seen = {start}
        while queue:
            cell = queue.popleft()
            if cell == target:
                while previous[cell][0] != start:
                    cell = previous[cell][0]
                return previous[cell][1]
            for d in Direction:
                nxt = d.step(cell)
                if nxt in allowed and nxt not in seen and (cell, d) not in avoid:
                    seen.add(nxt)
                    previous[nxt] = (cell, d)
                    queue.append(nxt)
        for d in Direction:
            if d.step(start) in self.state.known_free and (start, d) not in avoid:
                return d
        dr, dc = target[0] - start[0], target[1] - start[1]
        if abs(dr) >= abs(dc):
            return Direction.S if dr > 0 else Direction.N
        return Direction.E if dc > 0 else Direction.W

    # -- learning -------------------------------------------------------------------------
    def env_info(self, cell: Cell, readings: Readings, bumped: bool) -> dict[str, Any]:
        """What the robot knows of its surroundings: IR-blocked directions and neighbours."""
        here = self.maze.state(cell)
        next_states = tuple(
            self.maze.state(d.step(cell)) if self.maze.in_bounds(d.step(cell)) else here
            for d in Direction
        )
        known = self.state.known_blocked.get(cell, set())
        blocked = tuple(
            b or int(d) in known
            for b, d in zip(self.physical_blocked(readings), Direction, strict=True)
        )
        return {"blocked": blocked, "next_states": next_states, "bumped": bumped}

    def begin_trial(self) -> None:
        """The learner starts an attempt from the start cell."""
        readings = self.readings or self.client.sense()
        self.learner.begin_trial(
            self.maze.state(self.maze.start), self.env_info(self.maze.start, readings, False)
        )

    def step(self) -> bool:
        """One learning step; True when a trial ended with it."""
        st = self.state
        self.readings = readings = self._timed("sense", self.client.sense)
        self.bring_to(st.cell)
        state = self.maze.state(st.cell)
        info = self.env_info(st.cell, readings, False)
        action = self._timed(
            "learner", lambda: self.learner.act(state, self.schedule.value, None, info)
        )
        direction = Direction(action)
        self.record(
            {
                "kind": "intent",
                "trial": st.trial + 1,
                "step": st.steps_in_trial + 1,
                "cell": list(st.cell),
                "move": direction.name,
                "epsilon": self.schedule.value,
            }
        )
        result = self._move(st.cell, direction)
        nxt = self._verified_next(st.cell, direction, result)
        bumped = result.outcome in (MoveOutcome.BLOCKED, MoveOutcome.BUMPED)
        st.bumps += bumped
        st.blocked += result.outcome is MoveOutcome.BLOCKED
        st.touches += result.outcome is MoveOutcome.BUMPED
        st.timeouts += result.outcome is MoveOutcome.TIMEOUT
        if bumped:
            st.known_blocked.setdefault(st.cell, set()).add(int(direction))
        terminated = nxt in self.maze.goal_cells
        reward = GOAL_REWARD if terminated else 0.0
        info_after = self.env_info(nxt, result.readings, bumped)
        self._timed(
            "learner",
            lambda: self.learner.update(
                state, action, reward, self.maze.state(nxt), terminated, info_after
            ),
        )
        st.steps_in_trial += 1
        st.total_actions += 1
        self.record(
            {
                "kind": "result",
                "trial": st.trial + 1,
                "step": st.steps_in_trial,
                "outcome": result.outcome.name,
                "cell": list(nxt),
                "reward": reward,
                "ir": list(result.readings.ir_detected),
                "touch": result.readings.touch,
                "heading": result.readings.heading.name,
                "sim_s": round(self.link.now_s(), 4),
            }
        )
        st.cell = nxt
        if terminated or self.learner.gives_up() or st.steps_in_trial >= self.max_steps_per_trial:
            self.learner.end_trial()
            if terminated:
                st.actions_per_trial.append(st.steps_in_trial)
                self.schedule.on_trial_end(success=True)
                st.trial += 1
                st.steps_in_trial = 0
            else:
                st.gave_up += 1
            self._timed("return", self.return_to_start)
            self.begin_trial()
            return terminated
        return False

    def _verified_next(self, cell: Cell, direction: Direction, result: MoveResult) -> Cell:
        """The cell the learner moves to: where the move was meant to go if it reported
        MOVED, the camera agrees or the robot can be corrected there; else where it was."""
        claimed = direction.step(cell)
        if result.outcome is not MoveOutcome.MOVED or not self.maze.in_bounds(claimed):
            return cell
        try:
            self.bring_to(claimed, recentre=False)  # the next step's look recentres
        except UnconfirmedCellError as exc:
            log.info("move %s from %s not taken: %s", direction.name, list(cell), exc)
            self.record({"kind": "unconfirmed", "cell": list(claimed)})
            return cell
        return claimed

    def _move(self, cell: Cell, direction: Direction) -> MoveResult:
        """MOVE, its time split into the link's airtime and the robot's motion."""
        sim0, wall0 = self.link.now_s(), time.perf_counter()
        sent, got = self.client.stats.bytes_sent, self.client.stats.bytes_received
        result = self._drive(cell, direction)
        sim = self.link.now_s() - sim0
        wall = time.perf_counter() - wall0
        air = airtime_s(
            self.client.stats.bytes_sent - sent + self.client.stats.bytes_received - got,
            self.link.baud,
        )
        air = min(air, sim)
        self.state.phase_sim_s["link"] += air
        self.state.phase_sim_s["motion"] += sim - air
        self.state.phase_wall_s["motion"] += wall
        return result

    def return_to_start(self) -> None:
        """Gradient descent on the distance to the start over known-free cells."""
        st = self.state
        self.bring_to(st.cell)
        failures: dict[tuple[Cell, int], int] = {}
        avoid: set[Cell] = set()
        limit = 4 * self.maze.n_cells
        while st.cell != self.maze.start and limit > 0:
            limit -= 1
            walkable = (st.known_free - avoid) | {st.cell, self.maze.start}
            dist = _bfs_over(walkable, self.maze.start, (self.maze.rows, self.maze.cols))
            direction = descend(dist, st.cell)
            if direction is None and avoid:  # the only ways back were refused: try them again
                avoid.clear()
                continue
            if direction is None:
                raise CorrectionError(f"no known way back from {list(st.cell)} to the start")
            result = self._drive(st.cell, direction, "return")
            st.return_moves += 1
            claimed = direction.step(st.cell)
            if result.outcome is MoveOutcome.MOVED:
                try:
                    self.bring_to(claimed)
                    st.cell = claimed
                    continue
                except UnconfirmedCellError:
                    pass
            key = (st.cell, int(direction))  # refused: try again; after six refusals go round
            failures[key] = failures.get(key, 0) + 1
            if failures[key] >= 6:
                avoid.add(claimed)
            self.bring_to(st.cell)
        self.readings = self.client.sense()


def _bfs_over(cells: set[Cell], target: Cell, shape: tuple[int, int]) -> np.ndarray:
    """BFS distances to `target` walking only on `cells`; −1 elsewhere."""
    dist = np.full(shape, -1, dtype=np.int64)
    dist[target] = 0
    queue = deque([target])
    while queue:
        cell = queue.popleft()
        for d in Direction:
            nxt = d.step(cell)
            if nxt in cells and dist[nxt] == -1:
                dist[nxt] = dist[cell] + 1
                queue.append(nxt)
    return dist
