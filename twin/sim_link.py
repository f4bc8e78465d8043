"""The twin's in-process link: the same bytes as a serial line, airtime on the virtual clock,
and seeded faults (dropped bytes, bit flips, duplicated frames, delays, noise, disconnects)."""

from __future__ import annotations

import copy
import logging
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from mazelab.errors import ConfigError
from mazelab.link.frames import airtime_s
from twin.core_firmware import CoreFirmware
from twin.world import TwinWorld

log = logging.getLogger(__name__)
Way = Literal["to_robot", "to_host"]
GAP_BYTES = 3  # a quiet line this many byte times long ends a burst


@dataclass(frozen=True)
class LinkFaults:
    """Random faults, per byte or per frame (each sent chunk), in both directions."""

    drop_byte: float = 0.0
    flip_bit: float = 0.0
    duplicate_frame: float = 0.0
    delay_max_s: float = 0.0
    noise_burst: float = 0.0
    reboot: float = 0.0  # the robot power-cycles, idle, as a burst from the host reaches it
    disconnect_at_s: float | None = None

    def __post_init__(self) -> None:
        for name in ("drop_byte", "flip_bit", "duplicate_frame", "noise_burst", "reboot"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ConfigError(name, f"{value}", allowed="a probability 0..1")
        if self.delay_max_s < 0:
            raise ConfigError("delay_max_s", f"{self.delay_max_s}", allowed=">= 0")


@dataclass
class OneShot:
    """A fault aimed at the next chunk sent one way: drop it, flip a bit, repeat it, delay it,
    or cut the line after `cut_after` of its bytes."""

    way: Way
    drop: bool = False
    drop_index: int | None = None  # lose just this byte of the chunk
    flip: tuple[int, int] | None = None  # (byte index, bit)
    duplicate: bool = False
    delay_s: float = 0.0
    cut_after: int | None = None


@dataclass
class LinkCounters:
    """What the simulated line did."""

    bytes_to_robot: int = 0
    bytes_to_host: int = 0
    dropped: int = 0
    flipped: int = 0
    duplicated: int = 0
    noise_bytes: int = 0
    reboots: int = 0
    one_shots: list[str] = field(default_factory=list)


class SimulatedLink:
    """A `Link` to the firmware core inside a TwinWorld, driven by the world's virtual clock.

    Host reads run a small event loop: bytes arrive after their airtime, the robot's move
    advances one physics tick at a time, and replies go back the same way.

    Args:
        world: the twin's scene, whose virtual clock the link runs on.
        server: the robot's firmware core, which hears the host's bytes and answers.
        rng: the random stream of the faults.
        baud: the line's rate [bits/s]; a byte takes 10 bits.
        faults: what the radio and the robot do wrong (none by default).
    """

    def __init__(
        self,
        world: TwinWorld,
        server: CoreFirmware,
        rng: np.random.Generator,
        *,
        baud: int = 300,
        faults: LinkFaults | None = None,
    ) -> None:
        if baud <= 0:
            raise ConfigError("baud", f"{baud}", allowed="a positive rate")
        self.world = world
        self.server = server
        self.rng = rng
        self.baud = baud
        self.faults = faults or LinkFaults()
        self.counters = LinkCounters()
        self._queues: dict[Way, deque[tuple[float, int]]] = {
            "to_robot": deque(),
            "to_host": deque(),
        }
        self._free_at: dict[Way, float] = {"to_robot": 0.0, "to_host": 0.0}
        self._one_shots: list[OneShot] = []
        self._robot_flush_at: float | None = None
        self.gap_s = GAP_BYTES * airtime_s(1, baud)
        self._dead = False
        self.closed = False
        self.robot_wall_s = 0.0  # wall time spent simulating the line and the robot

    # -- Link ----------------------------------------------------------------------------
    def now_s(self) -> float:
        """The twin's virtual clock."""
        return self.world.clock.now_s

    def write(self, data: bytes) -> None:
        """Put host bytes on the line."""
        self._transmit(bytes(data), "to_robot")

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        """Run the world until `size` host-bound bytes have arrived or `timeout_s` passes."""
        started = time.perf_counter()
        try:
            return self._read(timeout_s, max(1, size))
        finally:
            self.robot_wall_s += time.perf_counter() - started

    def _read(self, timeout_s: float, size: int) -> bytes:
        deadline = self.now_s() + max(0.0, timeout_s)
        clock = self.world.clock
        tick_s = self.world.params.time_step_s
        got = bytearray()
        while True:
            now = clock.now_s
            got += self._take_arrived(now)
            if len(got) >= size:
                return bytes(got)
            events = []
            if self._queues["to_robot"]:
                events.append(self._queues["to_robot"][0][0])
            if self._queues["to_host"]:
                events.append(self._queues["to_host"][0][0])
            if self._robot_flush_at is not None:
                events.append(self._robot_flush_at)
            next_event = min(events) if events else None
            if self.server.busy and (next_event is None or now + tick_s <= next_event):
                if now + tick_s > deadline:
                    clock.advance_s(max(0.0, deadline - now))
                    return bytes(got)
                limit = deadline if next_event is None else min(deadline, next_event)
                self._send_reply(self.server.run_until(limit))
                continue
            if next_event is None or next_event > deadline:
                clock.advance_s(max(0.0, deadline - now))
                return bytes(got + self._take_arrived(clock.now_s))
            clock.advance_s(max(0.0, next_event - now))
            if self._robot_flush_at is not None and clock.now_s >= self._robot_flush_at:
                self._robot_flush_at = None
                self._send_reply(self.server.flush())
            self._deliver_to_robot(clock.now_s)

    def close(self) -> None:
        """Nothing to release; later writes are an error."""
        self.closed = True

    # -- test and study hooks --------------------------------------------------------------
    def inject(self, fault: OneShot) -> None:
        """Aim a one-shot fault at the next chunk sent `fault.way`."""
        self._one_shots.append(fault)

    def disconnect(self) -> None:
        """Cut the line now: everything in flight and after is lost."""
        self._dead = True
        for queue in self._queues.values():
            queue.clear()

    # -- snapshots -----------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """The bytes in flight, when each way is free, the pending burst's end, whether the
        line is cut, and the fault stream (JSON-ready)."""
        return {
            "queues": {way: [[t, b] for t, b in q] for way, q in self._queues.items()},
            "free_at": dict(self._free_at),
            "robot_flush_at": self._robot_flush_at,
            "dead": self._dead,
            "rng": copy.deepcopy(self.rng.bit_generator.state),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Inverse of `state_dict`."""
        self._queues = {
            way: deque((float(t), int(b)) for t, b in q) for way, q in state["queues"].items()
        }
        self._free_at = {way: float(v) for way, v in state["free_at"].items()}
        flush_at = state["robot_flush_at"]
        self._robot_flush_at = None if flush_at is None else float(flush_at)
        self._dead = bool(state["dead"])
        self.rng.bit_generator.state = copy.deepcopy(state["rng"])

    # -- internals -----------------------------------------------------------------------
    def _take_arrived(self, now: float) -> bytes:
        queue = self._queues["to_host"]
        out = bytearray()
        while queue and queue[0][0] <= now:
            out.append(queue.popleft()[1])
        return bytes(out)

    def _deliver_to_robot(self, now: float) -> None:
        queue = self._queues["to_robot"]
        chunk = bytearray()
        while queue and queue[0][0] <= now:
            chunk.append(queue.popleft()[1])
        if chunk:
            starts = self._robot_flush_at is None  # the line was quiet: a new command begins
            if starts and not self.server.busy and self._chance(self.faults.reboot):
                self.counters.reboots += 1
                self.server.reboot()  # a power glitch between commands
            self._robot_flush_at = now + self.gap_s
            self._send_reply(self.server.receive(bytes(chunk)))

    def _send_reply(self, data: bytes) -> None:
        if data:
            self._transmit(data, "to_host")

    def _transmit(self, data: bytes, way: Way) -> None:
        if self.closed and way == "to_robot":
            raise ConfigError("link", "write after close")
        if self.faults.disconnect_at_s is not None and self.now_s() >= self.faults.disconnect_at_s:
            self._dead = True
        if self._dead:
            return
        shot = next((s for s in self._one_shots if s.way == way), None)
        if shot is not None:
            self._one_shots.remove(shot)
            self.counters.one_shots.append(f"{way}: {shot}")
        chunks = [self._corrupt(data, shot)]
        if (shot is not None and shot.duplicate) or self._chance(self.faults.duplicate_frame):
            chunks.append(chunks[0])
            self.counters.duplicated += 1
        delay = (shot.delay_s if shot is not None else 0.0) + (
            float(self.rng.uniform(0, self.faults.delay_max_s)) if self.faults.delay_max_s else 0.0
        )
        byte_s = airtime_s(1, self.baud)
        t = max(self.now_s() + delay, self._free_at[way])
        for chunk in chunks:
            for byte in chunk:
                t += byte_s
                self._queues[way].append((t, byte))
        self._free_at[way] = t
        if shot is not None and shot.cut_after is not None:
            cut_time = self.now_s() + delay + (shot.cut_after + 0.5) * byte_s
            self._queues[way] = deque((tb, b) for tb, b in self._queues[way] if tb <= cut_time)
            self._dead = True
        if way == "to_robot":
            self.counters.bytes_to_robot += len(data)
        else:
            self.counters.bytes_to_host += len(data)

    def _corrupt(self, data: bytes, shot: OneShot | None) -> bytes:
        if shot is not None and shot.drop:
            self.counters.dropped += len(data)
            return b""
        out = bytearray()
        if self._chance(self.faults.noise_burst):
            noise = (
                self.rng.integers(0, 256, int(self.rng.integers(1, 9))).astype(np.uint8).tobytes()
            )
            out += noise
            self.counters.noise_bytes += len(noise)
        for i, sent in enumerate(data):
            if (shot is not None and shot.drop_index == i) or self._chance(self.faults.drop_byte):
                self.counters.dropped += 1
                continue
            value = sent
            if shot is not None and shot.flip is not None and shot.flip[0] == i:
                value ^= 1 << shot.flip[1]
                self.counters.flipped += 1
            elif self._chance(self.faults.flip_bit):
                value ^= 1 << int(self.rng.integers(8))
                self.counters.flipped += 1
            out.append(value)
        return bytes(out)

    def _chance(self, probability: float) -> bool:
        return probability > 0 and float(self.rng.random()) < probability
