"""The robot's own C firmware core, running on the twin: one control tick per physics step.

`CoreFirmware` is the twin's platform layer, the counterpart of the Handy Board's
`handyboard.c`: it feeds the core (hardware/firmware/core/) the bytes from the link, the
sensor readings it asks for (`core_needs`: the twin casts IR rays only when the core will read
them) and one call per control period, and carries out what it outputs — servo pulses, turned
back into the twin's servo commands, and the reply bytes. It never reads the true pose.

The core keeps its state in C globals, one set per process; each CoreFirmware owns a copy
and swaps it in before it calls the core, so several twins live in one process.
"""

from __future__ import annotations

import copy
import ctypes
import logging
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from mazelab.directions import Direction
from mazelab.link.frames import MsgType
from mazelab.link.messages import decode_readings
from mazelab.link.results import AlignOutcome, AlignResult, MoveOutcome, MoveResult, Readings
from twin.core_library import CoreLibrary, core_library
from twin.core_parser_view import CoreParserView
from twin.world import TwinWorld

log = logging.getLogger(__name__)
PLATFORM = ord("T")
NEED_IR, NEED_LINE, NEED_TOUCH = 1, 2, 4
STATE_INTS = 360


class _Owner:
    """Which CoreFirmware's state the core's globals hold now."""

    lock = threading.RLock()
    firmware: CoreFirmware | None = None


_OWNER = _Owner()


class CoreFirmware:
    """The C firmware core driving a TwinWorld's servos from its sensors.

    Args:
        world: the twin whose servos, IR, line and touch sensors and clock it uses.
        boot_rng: draws the boot id at power-up and at every reboot.
        heading: the heading the firmware believes at power-up (the robot is placed so).
    """

    name = "c"

    def __init__(
        self, world: TwinWorld, boot_rng: np.random.Generator, heading: Direction = Direction.N
    ) -> None:
        self.world = world
        self.boot_rng = boot_rng
        self.move_log: list[int] = []
        self.parser = CoreParserView(self)
        self._core = core_library()
        self._state = (ctypes.c_int * STATE_INTS)()
        self._commands = (0.0, 0.0)
        self._pulses = (-1, -1)  # the servo pulses last turned into commands
        self._direct_id = 0
        self._boot(heading)

    # -- the core's state --------------------------------------------------------------------
    @contextmanager
    def active(self) -> Iterator[CoreLibrary]:
        """The core with this firmware's state loaded (saved back by the next owner)."""
        with _OWNER.lock:
            if _OWNER.firmware is not self:
                self._release_owner()
                self._core.lib.core_load(self._state)
                _OWNER.firmware = self
            yield self._core

    def _owns_core(self) -> bool:
        return _OWNER.firmware is self

    def _release_owner(self) -> None:
        """Save the current owner's state into its own copy."""
        owner = _OWNER.firmware
        if owner is not None and owner is not self:
            self._core.lib.core_save(owner._state)

    def _boot(self, heading: Direction) -> None:
        with _OWNER.lock:
            self._release_owner()
            _OWNER.firmware = self
            self._core.lib.core_boot(int(self.boot_rng.integers(0, 0x10000)), PLATFORM)
            self._core.heading.value = int(heading)
        self._apply()

    def state_dict(self) -> dict[str, Any]:
        """Everything the core holds, plus the boot stream and the completed moves."""
        with self.active() as core:
            count = core.lib.core_save(self._state)
        return {
            "core": list(self._state[:count]),
            "boot_rng": copy.deepcopy(self.boot_rng.bit_generator.state),
            "move_log": list(self.move_log),
            "commands": list(self._commands),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore what `state_dict` returned (on a fresh twin of the same maze and config)."""
        values = [int(v) for v in state["core"]]
        values += [0] * (STATE_INTS - len(values))  # a shorter snapshot (0.18.0's, no trim)
        with _OWNER.lock:
            self._release_owner()
            for k, value in enumerate(values):
                self._state[k] = value
            self._core.lib.core_load(self._state)
            _OWNER.firmware = self
        self.boot_rng.bit_generator.state = state["boot_rng"]
        self.move_log = [int(v) for v in state["move_log"]]
        left, right = state["commands"]
        self._commands = (float(left), float(right))
        self._pulses = (-1, -1)

    # -- what the protocol side sees ---------------------------------------------------------
    @property
    def busy(self) -> bool:
        """Whether a move is running."""
        if self._owns_core():  # the common case, without the lock
            return bool(self._core.phase.value != 0)
        with self.active() as core:
            return bool(core.phase.value != 0)

    @property
    def boot_id(self) -> int:
        """The id the firmware drew at its last boot (HELLO reports it)."""
        with self.active() as core:
            return int(core.boot_id.value)

    @property
    def executed_moves(self) -> int:
        """Moves this robot completed, across reboots (the twin's evaluation counter; STATUS
        reports the core's own count since boot)."""
        return len(self.move_log)

    @property
    def trim_per_mille(self) -> int:
        """The straight-drive trim the core has learned from its squarings [per mille of
        speed]: > 0 slows the left servo, < 0 the right."""
        with self.active() as core:
            return int(core.trim.value)

    @property
    def heading(self) -> Direction:
        """The heading the firmware believes."""
        with self.active() as core:
            return Direction(core.heading.value & 3)

    def receive(self, data: bytes) -> bytes:
        """Bytes from the host; returns the replies to send back at once."""
        with self.active() as core:
            for byte in data:
                core.lib.core_rx(byte)
            return self._serve(core, core.lib.core_next_frame)

    def flush(self) -> bytes:
        """The line from the host went quiet: repair a burst one byte short, answer it."""
        with self.active() as core:
            return self._serve(core, core.lib.core_gap)

    def _serve(self, core: CoreLibrary, next_frame: Any) -> bytes:
        while True:
            needs = next_frame()
            if needs < 0:
                return self._take_tx(core)
            self._read(core, needs)
            core.lib.core_handle()
            self._apply()
            next_frame = core.lib.core_next_frame

    def tick(self) -> bytes:
        """One control period of the running move (one physics step); its reply when it ends."""
        with self.active() as core:
            return self._tick(core)

    def run_until(self, limit_s: float) -> bytes:
        """Control periods of the running move while the next one ends by `limit_s` on the
        virtual clock; stops early at the first reply bytes (the move's end, usually)."""
        clock, tick_s = self.world.clock, self.world.params.time_step_s
        with self.active() as core:
            phase = core.phase
            while phase.value != 0 and clock.now_s + tick_s <= limit_s:
                out = self._tick(core)
                if out:
                    return out
        return b""

    def _tick(self, core: CoreLibrary) -> bytes:
        while True:
            self._read(core, core.needs.value)
            period = core.lib.core_tick()
            self._apply()
            if period:
                self.world.step()
                break
            if core.phase.value == 0:
                if core.job_type.value == MsgType.MOVE:  # an ALIGN is no move
                    self.move_log.append(int(core.last_command_id.value))
                break
        return self._take_tx(core)

    def reboot(self) -> None:
        """Power cycle: motors off, new boot id, no cache, no greeting; heading believed N.
        The servo trim survives, as the Handy Board's persistent globals keep it."""
        kept = self.trim_per_mille
        self._boot(Direction.N)
        with self.active() as core:
            core.lib.core_keep_trim(kept, core.lib.core_trim_check(kept))
        log.info("robot rebooted, boot id %04x, servo trim kept %+d per mille", self.boot_id, kept)

    # -- direct commands (the Gymnasium env, calibration, tests) ------------------------------
    def sense(self) -> Readings:
        """Read every sensor, as a SENSE would."""
        with self.active() as core:
            self._read(core, NEED_IR | NEED_LINE | NEED_TOUCH)
            core.lib.sense_payload()
            return decode_readings(bytes(core.payload[:9]))

    def move(self, direction: Direction) -> MoveResult:
        """Run one MOVE to its end without the link; its readings are read right after it."""
        started = self.world.clock.now_s
        self._direct_id = (self._direct_id + 1) & 0xFF
        with self.active() as core:
            core.lib.core_start_move(int(direction), self._direct_id, -1)
            while core.phase.value != 0:
                self._tick(core)  # the core is ours already: no lock a tick
            core.tx_len.value = 0
            outcome = MoveOutcome(core.outcome.value)
            core.lib.sense_payload()  # the readings the reply was made from
            readings = decode_readings(bytes(core.payload[:9]))
        return MoveResult(outcome, readings, self.world.clock.now_s - started)

    def align(self) -> AlignResult:
        """Run one ALIGN to its end without the link; its readings are read right after it."""
        started = self.world.clock.now_s
        self._direct_id = (self._direct_id + 1) & 0xFF
        with self.active() as core:
            core.lib.core_start_align(self._direct_id, -1)
            while core.phase.value != 0:
                self._tick(core)
            core.tx_len.value = 0
            outcome = AlignOutcome(core.outcome.value)
            core.lib.sense_payload()
            readings = decode_readings(bytes(core.payload[:9]))
        return AlignResult(outcome, readings, self.world.clock.now_s - started)

    # -- sensors in, servos out ---------------------------------------------------------------
    def _read(self, core: CoreLibrary, needs: int) -> None:
        world = self.world
        if needs & NEED_IR:
            core.ir[:] = list(world.read_ir().counts)
        if needs & NEED_LINE and needs & NEED_TOUCH:  # every tick of a drive
            counts, touch = world.read_line_and_touch()
            core.line[:] = list(counts)
            core.touch.value = touch
        elif needs & NEED_LINE:
            core.line[:] = list(world.read_line_counts())
        elif needs & NEED_TOUCH:
            core.touch.value = world.read_touch()

    def _apply(self) -> None:
        core = self._core
        if core.motion.value:
            self.world.jitter_servos()
        pulses = (core.pulse_left.value, core.pulse_right.value)
        if pulses == self._pulses:
            return
        self._pulses = pulses
        commands = (
            (pulses[0] - core.stop_left) / core.span,
            (core.stop_right - pulses[1]) / core.span,
        )
        if commands != self._commands:
            self.world.robot.set_commands(*commands)
            self._commands = commands

    @staticmethod
    def _take_tx(core: CoreLibrary) -> bytes:
        n = core.tx_len.value
        if n == 0:
            return b""
        data = bytes(core.tx[:n])
        core.tx_len.value = 0
        return data
