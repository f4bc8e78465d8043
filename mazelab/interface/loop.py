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
from typing import Any

from learners.base import Learner
from learners.schedule import EpsilonSchedule
from mazelab.directions import Cell, Direction
from mazelab.envs.grid import GOAL_REWARD
from mazelab.errors import MazelabError
from mazelab.interface.correction import Corrector, UnconfirmedCellError
from mazelab.interface.records import RecordKind, intent_record, result_record
from mazelab.interface.return_walk import walk_to_start
from mazelab.interface.state import LoopState
from mazelab.interface.surroundings import Surroundings
from mazelab.link.client import RobotClient
from mazelab.link.frames import airtime_s
from mazelab.link.port import Link
from mazelab.link.results import REFUSALS, MoveOutcome, MoveResult, Readings
from mazelab.maze.model import Maze

log = logging.getLogger(__name__)


class TrialStepLimitError(MazelabError):
    """A trial's attempts took the loop's `max_steps_per_trial` and never reached the goal."""


class InterfaceLoop:
    """Runs learning trials over one robot client and one camera."""

    def __init__(
        self,
        maze: Maze,
        corrector: Corrector,
        learner: Learner,
        schedule: EpsilonSchedule,
        *,
        max_steps_per_trial: int = 20_000,
    ) -> None:
        """
        Args:
            maze: the maze the learner's states are cells of.
            corrector: sees the robot and commands it onto a cell; its client, link, state
                (the robot on the maze's start cell) and step-log hook are the loop's too.
            learner: chooses each move and learns from its result.
            schedule: the exploration rate ε, stepped at every trial's end.
            max_steps_per_trial: a trial that has not reached the goal in this many steps
                (its given-up attempts' steps included) stops the run.
        """
        self.maze = maze
        self.corrector = corrector
        self.client: RobotClient = corrector.client
        self.link: Link = corrector.link
        self.learner = learner
        self.schedule = schedule
        self.max_steps_per_trial = max_steps_per_trial
        self.readings: Readings | None = None
        # readings taken since the robot last moved (a MOVE's reply, the SENSE after a return):
        # they answer the next step's query for its surroundings without a SENSE over the link
        self.fresh_readings: Readings | None = None
        self.surroundings = Surroundings(maze)

    def record(self, record: dict[str, Any]) -> None:
        """Write a step-log record through the corrector's hook."""
        self.corrector.record(record)

    @property
    def state(self) -> LoopState:
        """The loop's state (shared with the corrector)."""
        return self.corrector.state

    @state.setter
    def state(self, state: LoopState) -> None:
        self.corrector.state = state

    # -- start-up -------------------------------------------------------------------------
    def greet(self) -> None:
        """HELLO (the client checks the protocol version), logged before and after."""
        self.record({"kind": RecordKind.HELLO})
        hello = self.client.hello()
        self.record(
            {
                "kind": RecordKind.HELLO_RESULT,
                "firmware": hello.firmware,
                "protocol": hello.version,
                "boot_id": hello.boot_id,
            }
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
        return self.surroundings.info(cell, readings, bumped, self.state)

    def begin_trial(self) -> None:
        """The learner starts an attempt from the start cell."""
        readings = self.readings or self.client.sense()
        self.learner.begin_trial(
            self.maze.state(self.maze.start), self.env_info(self.maze.start, readings, False)
        )

    def step(self) -> bool:
        """One learning step — observe, choose, execute, learn, log — and, when it ends the
        trial, the trial's end; True when a trial ended with it."""
        st = self.state
        readings = self._observe()
        state, info = self.maze.state(st.cell), self.env_info(st.cell, readings, False)
        action = self.corrector.timed(
            "learner", lambda: self.learner.act(state, self.schedule.value, None, info)
        )
        direction = Direction(action)
        result, nxt, still = self._execute(direction)
        bumped = self._count(result, direction, taken=nxt != st.cell)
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
        self._log_result(result, nxt, reward)
        st.cell = nxt
        if not terminated and st.steps_in_trial >= self.max_steps_per_trial:
            raise TrialStepLimitError(
                f"trial {st.trial + 1} has not reached the goal in {st.steps_in_trial} steps "
                f"(max_steps_per_trial; {st.gave_up} attempts given up in the run): the robot may "
                "be stuck, or the cap too low (raise it in config.yaml, or --trial-step-cap)"
            )
        if terminated or self.learner.gives_up():
            self._finish_trial(terminated)
            return terminated
        if still and result.outcome is not MoveOutcome.TIMEOUT:  # no command since the reply
            self.fresh_readings = result.readings
        return False

    def _observe(self) -> Readings:
        """The robot's surroundings (the last reply if nothing moved it since, else a SENSE),
        and the robot checked, and corrected, onto the learner's cell."""
        readings, self.fresh_readings = self.fresh_readings, None
        if readings is None:  # the robot may have moved since the last reply: ask it
            readings = self.corrector.timed("sense", self.client.sense)
        self.readings = readings
        self.corrector.bring_to(self.state.cell)
        return readings

    def _execute(self, direction: Direction) -> tuple[MoveResult, Cell, bool]:
        """The intent record, the MOVE, and the cell the camera confirms it reached: (the
        result, that cell, whether no command followed the MOVE's reply)."""
        st = self.state
        self.record(intent_record(st, direction, self.schedule.value))
        hands = st.interventions  # a hand during the MOVE (a stuck robot's) moved it too
        result = self._move(st.cell, direction)
        mark = self._commands_so_far()
        nxt = self._verified_next(st.cell, direction, result)
        return result, nxt, self._commands_so_far() == (mark[0], hands)

    def _count(self, result: MoveResult, direction: Direction, taken: bool) -> bool:
        """Count the move's refusal, collision or time-out; True if it was refused or bumped,
        or claimed but not `taken` (off the maze, or into a cell the robot cannot be brought
        to): that way is then known to be blocked, and the learner sees a bump, as on the
        grid. A refusal toward a cell the camera has seen the robot in is no obstacle (the
        obstacles fill cells): a fault of the robot's (its heading belief off, a scrape), so
        not remembered, and the learner sees a stay, as after a time-out where it began."""
        st = self.state
        refused = result.outcome in REFUSALS
        st.bumps += refused
        st.blocked += result.outcome is MoveOutcome.BLOCKED
        st.touches += result.outcome is MoveOutcome.BUMPED
        st.timeouts += result.outcome is MoveOutcome.TIMEOUT
        if refused and direction.step(st.cell) in st.known_free:  # (the corrector checked it)
            return False
        bumped = refused or (result.outcome is MoveOutcome.MOVED and not taken)
        if bumped:
            st.known_blocked.setdefault(st.cell, set()).add(int(direction))
        return bumped

    def _log_result(self, result: MoveResult, nxt: Cell, reward: float) -> None:
        """The step's result record: what the robot reported and where the camera saw it."""
        seen = self.corrector.sight.last_detection
        seen_cell = None if seen is None else seen.cell
        self.record(result_record(self.state, result, nxt, reward, seen_cell, self.link.now_s()))

    def _finish_trial(self, reached_goal: bool) -> None:
        """The trial's end (the goal reached, or given up): ε steps on a success, the robot
        walks back to the start and the next trial begins."""
        st = self.state
        self.learner.end_trial()
        if reached_goal:
            st.actions_per_trial.append(st.steps_in_trial)
            self.schedule.on_trial_end(success=True)
            st.trial += 1
            st.steps_in_trial = 0
        else:
            st.gave_up += 1
        self.corrector.timed("return", self.return_to_start)
        self.begin_trial()

    def _verified_next(self, cell: Cell, direction: Direction, result: MoveResult) -> Cell:
        """The cell the learner moves to: where the move was meant to go if it reported
        MOVED, the camera agrees or the robot can be corrected there; where it was meant to
        go, too, if it timed out there (`_timed_out_in`); else where it was."""
        claimed = direction.step(cell)
        if not self.maze.in_bounds(claimed):
            return cell
        if result.outcome is MoveOutcome.TIMEOUT:
            return claimed if self._timed_out_in(result, claimed) else cell
        if result.outcome is not MoveOutcome.MOVED:
            return cell
        try:
            self.corrector.bring_to(claimed, recentre=False)  # the next step's look recentres
        except UnconfirmedCellError as exc:
            log.info("move %s from %s not taken: %s", direction.name, list(cell), exc)
            self.record({"kind": RecordKind.UNCONFIRMED, "cell": list(claimed)})
            return cell
        return claimed

    def _timed_out_in(self, result: MoveResult, claimed: Cell) -> bool:
        """Whether the step's MOVE timed out in the cell it was sent to
        (`Corrector.timed_out_in`; the next look recentres the robot), counted in
        `timeouts_arrived`."""
        if not self.corrector.timed_out_in(result, claimed):
            return False
        self.state.timeouts_arrived += 1
        log.info("a MOVE timed out in the cell it was sent to, %s: taken as made", list(claimed))
        return True

    def _move(self, cell: Cell, direction: Direction) -> MoveResult:
        """MOVE, its time split into the link's airtime and the robot's motion: the robot's
        seconds by the bytes' airtime, the wall seconds in the same shares (the real robot's
        clock is the wall; the twin steps its physics through the airtime as through the
        motion)."""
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
        wall_air = wall * air / sim if sim > 0 else 0.0
        self.state.phases.add("link", air, wall_air)
        self.state.phases.add("motion", sim - air, wall - wall_air)
        return result

    def return_to_start(self) -> None:
        """Walk the robot back to the start (`walk_to_start`); read its surroundings there."""
        walk_to_start(self.corrector, self.maze)
        self.readings = self.fresh_readings = self.client.sense()
