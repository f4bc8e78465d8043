"""The radio pair between the host and a served twin robot, on the robot's virtual clock:
each byte takes its airtime and queues behind the one before it, each way. A byte can be
lost on the air (`LinkFaults.drop_byte`, seeded), each sender can hear its own bytes as
they leave (`echo`: a receiver beside its transmitter on one frequency), and a receiver can
put out noise bytes while its sender is silent (`idle_noise`: a receiver without squelch).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from mazelab.link.frames import airtime_s
from twin.sim_link import LinkCounters, LinkFaults

Queue = deque[tuple[float, int]]  # (when the byte is out of the air [virtual s], byte)


def _pop_due(queues: tuple[Queue, ...], now_v: float) -> tuple[int, float, int] | None:
    """(which queue, when, byte) of the earliest byte due by `now_v` among `queues` (on a
    tie, the first queue's); None when none is due."""
    best: int | None = None
    for i, q in enumerate(queues):
        if q and q[0][0] <= now_v and (best is None or q[0][0] < queues[best][0][0]):
            best = i
    if best is None:
        return None
    t, byte = queues[best].popleft()
    return best, t, byte


class RadioAir:
    """Bytes in flight between host and robot, with the radio's faults.

    Args:
        baud: the radio's rate [bits/s]; a byte takes 10 bits.
        faults: lost bytes (`drop_byte`; the other kinds are the server's).
        rng: the random stream of losses and noise.
        echo: each sender hears its own bytes as they leave.
        idle_noise: the chance that a receiver puts out a noise byte in a byte time its
            sender is silent.
    """

    def __init__(
        self,
        baud: int,
        faults: LinkFaults,
        rng: np.random.Generator,
        *,
        echo: bool = False,
        idle_noise: float = 0.0,
    ) -> None:
        self.byte_s = airtime_s(1, baud)
        self.faults = faults
        self.rng = rng
        self.echo = echo
        self.idle_noise = idle_noise
        self.counters = LinkCounters()
        self.echoed_to_host = self.echoed_to_robot = 0
        self.noise_to_host = self.noise_to_robot = 0
        self.to_host: Queue = deque()  # the robot's bytes
        self.echoes: Queue = deque()  # the host's own, heard back
        self.noise_host: Queue = deque()
        self.to_robot: Queue = deque()  # the host's bytes
        self.robot_hears: Queue = deque()  # the robot's own, heard back
        self.noise_robot: Queue = deque()
        self.host_free_at = 0.0  # the robot's transmitter is busy until then
        self.robot_free_at = 0.0  # the host's transmitter is busy until then
        self._noise_at = 0.0  # the noise is drawn up to here

    def _lost(self) -> bool:
        """Whether the radio loses the byte on the air (each byte's own chance)."""
        chance = self.faults.drop_byte
        if chance > 0 and self.rng.random() < chance:
            self.counters.dropped += 1
            return True
        return False

    def send_to_host(self, data: bytes, now_v: float) -> None:
        """The robot's bytes put on the radio at `now_v`, each after the one before it."""
        self.draw_noise(now_v)  # the noise before they go out
        t = max(now_v, self.host_free_at)
        self.counters.bytes_to_host += len(data)
        for byte in data:
            t += self.byte_s  # a lost byte takes its airtime too
            if self.echo:
                self.robot_hears.append((t, byte))
                self.echoed_to_robot += 1
            if not self._lost():
                self.to_host.append((t, byte))
        self.host_free_at = t

    def send_to_robot(self, data: bytes, now_v: float) -> None:
        """The host's bytes put on the radio at `now_v`, each after the one before it."""
        self.draw_noise(now_v)
        t = max(now_v, self.robot_free_at)
        self.counters.bytes_to_robot += len(data)
        for byte in data:
            t += self.byte_s
            if self.echo:  # the host's receiver hears it as it leaves, whatever the robot does
                self.echoes.append((t, byte))
                self.echoed_to_host += 1
            if not self._lost():
                self.to_robot.append((t, byte))
        self.robot_free_at = t

    def draw_noise(self, now_v: float) -> None:
        """The noise each receiver put out up to `now_v`, in the byte times its sender was
        silent (drawn before any byte is sent, so a transmission under way is known)."""
        if self.idle_noise <= 0:
            return
        while self._noise_at + self.byte_s <= now_v:
            self._noise_at += self.byte_s
            t = self._noise_at
            if t > self.host_free_at and self.rng.random() < self.idle_noise:
                self.noise_host.append((t, int(self.rng.integers(256))))
                self.noise_to_host += 1
            if t > self.robot_free_at and self.rng.random() < self.idle_noise:
                self.noise_robot.append((t, int(self.rng.integers(256))))
                self.noise_to_robot += 1

    def at_host(self, now_v: float) -> bytes:
        """What the host's receiver has put out by `now_v`: the robot's bytes, its own
        heard back, noise, in the order they came."""
        out = bytearray()
        while (due := _pop_due((self.to_host, self.echoes, self.noise_host), now_v)) is not None:
            out.append(due[2])
        return bytes(out)

    def at_robot(self, now_v: float) -> tuple[bytes, float | None, bool]:
        """What the robot's receiver has put out by `now_v` (the host's bytes, its own heard
        back, noise, in the order they came), when the last byte came, and whether any was
        the host's."""
        out = bytearray()
        last: float | None = None
        from_host = False
        queues = (self.to_robot, self.robot_hears, self.noise_robot)
        while (due := _pop_due(queues, now_v)) is not None:
            which, last, byte = due
            from_host = from_host or which == 0
            out.append(byte)
        return bytes(out), last, from_host

    def next_due_v(self) -> float | None:
        """When the next byte in flight comes out of the air (None: none in flight)."""
        queues = (self.to_host, self.echoes, self.noise_host, self.to_robot, self.robot_hears,
                  self.noise_robot)  # fmt: skip
        heads = [q[0][0] for q in queues if q]
        return min(heads) if heads else None
