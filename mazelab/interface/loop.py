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
from collections.abc import Callable
from typing import Any

from learners.base import Learner
from learners.schedule import EpsilonSchedule
from mazelab.directions import Cell, Direction
from mazelab.envs.grid import GOAL_REWARD
from mazelab.errors import ProtocolError
from mazelab.interface.correction import CorrectionError, Corrector, Detector, UnconfirmedCellError
from mazelab.interface.routes import distance_over
from mazelab.interface.state import LoopState
from mazelab.link.client import RobotClient
from mazelab.link.frames import PROTOCOL_VERSION, airtime_s
from mazelab.link.port import Link
from mazelab.link.results import MoveOutcome, MoveResult, Readings
from mazelab.maze.graph import descend
from mazelab.maze.model import Maze
from mazelab.vision.camera import Camera
from mazelab.vision.types import Calibration

log = logging.getLogger(__name__)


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
        self.learner = learner
        self.schedule = schedule
        self.max_steps_per_trial = max_steps_per_trial
        self.record = record or (lambda _: None)
        self.corrector = Corrector(
            client,
            camera,
            calibration,
            detector,
            LoopState(cell=maze.start, known_free={maze.start}),
            max_corrections=max_corrections,
            record=self.record,
            place=place,
            max_interventions=max_interventions,
        )
        self.readings: Readings | None = None
        # readings taken since the robot last moved (a MOVE's reply, the SENSE after a return):
        # they answer the next step's query for its surroundings without a SENSE over the link
        self.fresh_readings: Readings | None = None
        self._next_states: dict[Cell, tuple[int, ...]] = {}  # per cell, N E S W (the maze is fixed)

    @property
    def state(self) -> LoopState:
        """The loop's state (shared with the corrector)."""
        return self.corrector.state

    @state.setter
    def state(self, state: LoopState) -> None:
        self.corrector.state = state

    # -- start-up -------------------------------------------------------------------------
    def greet(self) -> None:
        """HELLO with a version check, logged before and after."""
        self.record({"kind": "hello"})
        hello = self.client.hello()
        self.record(
            {
                "kind": "hello_result",
                "firmware": hello.firmware,
                "protocol": hello.version,
                "boot_id": hello.boot_id,
            }
        )
        if hello.version != PROTOCOL_VERSION:
            raise ProtocolError(
                f"robot speaks protocol {hello.version}, this host {PROTOCOL_VERSION}"
            )
        log.info("robot %s, boot id %04x", hello.firmware, hello.boot_id)

    def initialise(self) -> None:
        """Greet the robot, then check (and correct) it onto the cell the learner starts
        from."""
        self.greet()
        self.readings = self.client.sense()
        mark = self._commands_so_far()
        self.corrector.bring_to(self.state.cell)
        # not moved since: the first step's answer; else the first step asks again
        self.fresh_readings = self.readings if self._commands_so_far() == mark else None

    def _commands_so_far(self) -> tuple[int, int]:
        """Frames sent and hands lent: while both stand still, nothing moved the robot."""
        return self.client.stats.frames_sent, self.state.interventions

    # -- learning -------------------------------------------------------------------------
    def env_info(self, cell: Cell, readings: Readings, bumped: bool) -> dict[str, Any]:
        """What the robot knows of its surroundings: IR-blocked directions and neighbours."""
        next_states = self._next_states.get(cell)
        if next_states is None:
            here = self.maze.state(cell)
            next_states = self._next_states[cell] = tuple(
                self.maze.state(d.step(cell)) if self.maze.in_bounds(d.step(cell)) else here
                for d in Direction
            )
        blocked: tuple[bool, ...] = self.corrector.physical_blocked(readings)
        known = self.state.known_blocked.get(cell)
        if known:
            blocked = tuple(b or d in known for d, b in enumerate(blocked))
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
        readings, self.fresh_readings = self.fresh_readings, None
        if readings is None:  # the robot may have moved since the last reply: ask it
            readings = self.corrector.timed("sense", self.client.sense)
        self.readings = readings
        self.corrector.bring_to(st.cell)
        state = self.maze.state(st.cell)
        info = self.env_info(st.cell, readings, False)
        action = self.corrector.timed(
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
        mark = self._commands_so_far()
        nxt = self._verified_next(st.cell, direction, result)
        still = self._commands_so_far() == mark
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
        self.corrector.timed(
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
                "seen": self._seen_cell(),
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
            self.corrector.timed("return", self.return_to_start)
            self.begin_trial()
            return terminated
        if still and result.outcome is not MoveOutcome.TIMEOUT:  # no command since the reply
            self.fresh_readings = result.readings
        return False

    def _seen_cell(self) -> list[int] | None:
        """The cell of the camera's last detection (the step log's record of what it saw)."""
        seen = self.corrector.last_detection
        return None if seen is None or seen.cell is None else list(seen.cell)

    def _verified_next(self, cell: Cell, direction: Direction, result: MoveResult) -> Cell:
        """The cell the learner moves to: where the move was meant to go if it reported
        MOVED, the camera agrees or the robot can be corrected there; else where it was."""
        claimed = direction.step(cell)
        if result.outcome is not MoveOutcome.MOVED or not self.maze.in_bounds(claimed):
            return cell
        try:
            self.corrector.bring_to(claimed, recentre=False)  # the next step's look recentres
        except UnconfirmedCellError as exc:
            log.info("move %s from %s not taken: %s", direction.name, list(cell), exc)
            self.record({"kind": "unconfirmed", "cell": list(claimed)})
            return cell
        return claimed

    def _move(self, cell: Cell, direction: Direction) -> MoveResult:
        """MOVE, its time split into the link's airtime and the robot's motion."""
        sim0, wall0 = self.link.now_s(), time.perf_counter()
        sent, got = self.client.stats.bytes_sent, self.client.stats.bytes_received
        result = self.corrector.drive(cell, direction)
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
        self.corrector.bring_to(st.cell)
        failures: dict[tuple[Cell, int], int] = {}
        avoid: set[Cell] = set()
        limit = 4 * self.maze.n_cells
        shape = (self.maze.rows, self.maze.cols)
        walked: set[Cell] | None = None  # the cells the distance field was computed over
        while st.cell != self.maze.start and limit > 0:
            limit -= 1
            walkable = (st.known_free - avoid) | {st.cell, self.maze.start}
            if walkable != walked:  # a new cell seen, or one avoided: the field changes
                walked, dist = walkable, distance_over(walkable, self.maze.start, shape)
            direction = descend(dist, st.cell)
            if direction is None and avoid:  # the only ways back were refused: try them again
                avoid.clear()
                continue
            if direction is None:
                raise CorrectionError(f"no known way back from {list(st.cell)} to the start")
            result = self.corrector.drive(st.cell, direction, "return")
            st.return_moves += 1
            claimed = direction.step(st.cell)
            if result.outcome is MoveOutcome.MOVED:
                try:
                    self.corrector.bring_to(claimed)
                    st.cell = claimed
                    continue
                except UnconfirmedCellError:
                    pass
            key = (st.cell, int(direction))  # refused: try again; after six refusals go round
            failures[key] = failures.get(key, 0) + 1
            if failures[key] >= 6:
                avoid.add(claimed)
            self.corrector.bring_to(st.cell)
        self.readings = self.fresh_readings = self.client.sense()
