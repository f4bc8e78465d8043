"""A twin robot behind a pseudo-terminal, paced to real time (or X times faster).

The host opens the slave device like any serial port; bytes take their airtime at the
configured baud rate in both directions (scaled by the speed): the robot sees a host byte only
when it would have arrived over the radio, and its replies leave as fast as the radio allows.
The robot's moves take their simulated time (scaled likewise). The radio can lose bytes
either way, and the robot can reboot as a command reaches it, as on the twin's in-process
link (`LinkFaults.drop_byte` and `reboot`, seeded from the twin's seed), and it can fall
silent for good (`disconnect_at_s`, counted from the host's first byte). The radios can hear
themselves (`echo`): each byte the host or the robot sends comes back to its sender as it
goes out, as a receiver beside its own transmitter on one frequency hears it. Frames for
the served camera (`render`) can be dropped, each with its chance, as a USB camera
drops one.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import os
import queue
import select
import threading
import time
import tty
from collections import deque
from dataclasses import dataclass, field

import cv2

from mazelab.errors import ConfigError
from mazelab.link.frames import airtime_s
from mazelab.maze.model import Maze
from mazelab.seeding import make_rng
from twin.link_factory import TwinRobot, twin_robot
from twin.sim_link import GAP_BYTES, LinkCounters, LinkFaults
from twin.world import TwinConfig

log = logging.getLogger(__name__)
IDLE_WAIT_S = 0.05  # an idle robot's loop wakes this often [wall s], to notice stop()


class FrameDropped(RuntimeError):
    """The served camera dropped the frame asked for (`PtyServer.frame_drop`)."""


@dataclass
class _FrameRequest:
    ext: str  # the image format, by its file extension
    done: threading.Event = field(default_factory=threading.Event)
    data: bytes | None = None
    dropped: bool = False


class PtyServer:
    """Serves one twin robot on a pty until `stop()`, with the radio's and the robot's
    `faults` (lost bytes, reboots, falling silent), radios that hear themselves (`echo`)
    and a camera that drops frames (each `render` fails with chance `frame_drop`).
    `counters` says what it served and lost, `echoed_to_host` and `echoed_to_robot` the
    bytes each side heard of its own, `frames_served` and `frames_dropped` what the camera
    did.

    Args:
        maze: the maze the twin is built on.
        config: the twin's settings (seed, noise, surfaces, camera).
        speed: times faster than real time.
        baud: the radio's rate [bits/s].
        faults: lost bytes, reboots and falling silent (`LinkFaults`; no other kind).
        frame_drop: the chance that the served camera drops a frame asked for.
        echo: host and robot hear each byte they send as it goes out.
    """

    def __init__(
        self,
        maze: Maze,
        config: TwinConfig | None = None,
        *,
        speed: float = 1.0,
        baud: int = 300,
        faults: LinkFaults | None = None,
        frame_drop: float = 0.0,
        echo: bool = False,
    ) -> None:
        if speed <= 0:
            raise ValueError(f"speed {speed} (allowed: > 0)")
        if not 0.0 <= frame_drop < 1.0:
            raise ConfigError("frame_drop", f"{frame_drop}", allowed="0 <= chance < 1")
        self.faults = faults or LinkFaults()
        kinds = dataclasses.replace(self.faults, drop_byte=0.0, reboot=0.0, disconnect_at_s=None)
        if kinds != LinkFaults():
            raise ConfigError(
                "faults", f"{kinds}", allowed="drop_byte, reboot and disconnect_at_s on a pty"
            )
        self.speed = speed
        self.baud = baud
        self.robot: TwinRobot = twin_robot(maze, config, baud=baud)
        self.counters = LinkCounters()
        self._fault_rng = make_rng(self.robot.world.config.seed, "twin/pty")
        self.frame_drop = frame_drop
        self._frame_rng = make_rng(self.robot.world.config.seed, "twin/pty-camera")
        self.frames_served = self.frames_dropped = 0
        self.echo = echo
        self.echoed_to_host = self.echoed_to_robot = 0
        self.master, slave = os.openpty()
        tty.setraw(slave)
        self.device = os.ttyname(slave)
        self._slave = slave
        self._stop = threading.Event()
        self._outgoing: deque[tuple[float, int]] = deque()
        self._echoes: deque[tuple[float, int]] = deque()  # (back at the host [virtual s], byte)
        self._robot_hears: deque[tuple[float, int]] = deque()  # the robot's own, heard back
        self._free_at = 0.0
        self._incoming: deque[tuple[float, int]] = deque()  # (arrival [virtual s], byte)
        self._rx_free_at = 0.0
        self._first_byte_v: float | None = None  # when the host's first byte came [virtual s]
        self._frame_requests: queue.Queue[_FrameRequest] = queue.Queue()
        self._wake_r, self._wake_w = os.pipe()

    def render(self, ext: str = ".png", timeout_s: float = 10.0) -> bytes:
        """A camera frame encoded as `ext` says (".png", ".jpg"), rendered by the serving
        loop (call from any thread); FrameDropped when the camera drops it."""
        request = _FrameRequest(ext)
        self._frame_requests.put(request)
        os.write(self._wake_w, b"f")
        answered = request.done.wait(timeout_s)
        if request.dropped:
            raise FrameDropped("the served camera dropped the frame")
        if not answered or request.data is None:
            raise TimeoutError("the twin did not render a frame")
        return request.data

    def _serve_frames(self) -> None:
        with contextlib.suppress(OSError):
            os.read(self._wake_r, 256)
        while True:
            try:
                request = self._frame_requests.get_nowait()
            except queue.Empty:
                return
            if self.frame_drop > 0 and self._frame_rng.random() < self.frame_drop:
                self.frames_dropped += 1
                request.dropped = True
            else:
                ok, data = cv2.imencode(request.ext, self.robot.world.camera_frame())
                request.data = data.tobytes() if ok else None
                self.frames_served += 1
            request.done.set()

    def stop(self) -> None:
        """Ask the serving loop to end."""
        self._stop.set()

    def _virtual_now(self, start_wall: float) -> float:
        return (time.monotonic() - start_wall) * self.speed

    @property
    def silent(self) -> bool:
        """Whether the robot has fallen silent: `LinkFaults.disconnect_at_s` of its time have
        passed since the host's first byte (a flat battery, a radio out of range). It hears
        and answers nothing after."""
        after, first = self.faults.disconnect_at_s, self._first_byte_v
        if after is None or first is None:
            return False
        return self.robot.world.clock.now_s - first >= after

    def _lost(self) -> bool:
        """Whether the radio loses the byte on the air (each byte's own chance)."""
        chance = self.faults.drop_byte
        if chance > 0 and self._fault_rng.random() < chance:
            self.counters.dropped += 1
            return True
        return False

    def _queue(self, data: bytes, now_v: float) -> None:
        """The robot's reply bytes put on the radio: each leaves after the one before it."""
        if self.silent:
            return
        t = max(now_v, self._free_at)
        byte_s = airtime_s(1, self.baud)
        self.counters.bytes_to_host += len(data)
        for byte in data:
            t += byte_s  # a lost byte takes its airtime too
            if self.echo:
                self._robot_hears.append((t, byte))
                self.echoed_to_robot += 1
            if not self._lost():
                self._outgoing.append((t, byte))
        self._free_at = t

    def _arrive(self, data: bytes, now_v: float) -> None:
        """Host bytes put on the radio now: each reaches the robot after its airtime."""
        t = max(now_v, self._rx_free_at)
        byte_s = airtime_s(1, self.baud)
        self.counters.bytes_to_robot += len(data)
        if self._first_byte_v is None:
            self._first_byte_v = now_v
        if self.silent:
            return
        for byte in data:
            t += byte_s
            if self.echo:  # the host's receiver hears it as it leaves, whatever the robot does
                self._echoes.append((t, byte))
                self.echoed_to_host += 1
            if not self._lost():
                self._incoming.append((t, byte))
        self._rx_free_at = t

    def _maybe_reboot(self) -> None:
        """A power glitch, with the faults' chance, as a command begins to reach an idle robot."""
        chance = self.faults.reboot
        if chance > 0 and not self.robot.firmware.busy and self._fault_rng.random() < chance:
            self.counters.reboots += 1
            self.robot.firmware.reboot()

    def _arrived(self, now_v: float) -> tuple[bytes, float | None, bool]:
        """The bytes that have reached the robot's receiver by `now_v` in the order they
        came (the host's, and with `echo` its own), when the last one did, and whether any
        was the host's."""
        out = bytearray()
        last: float | None = None
        from_host = False
        hosts, own = self._incoming, self._robot_hears
        while True:
            host_due = bool(hosts) and hosts[0][0] <= now_v
            own_due = bool(own) and own[0][0] <= now_v
            if host_due and (not own_due or hosts[0][0] <= own[0][0]):
                last, byte = hosts.popleft()
                from_host = True
            elif own_due:
                last, byte = own.popleft()
            else:
                return bytes(out), last, from_host
            out.append(byte)

    def _write_due(self, now_v: float) -> None:
        """Write the reply bytes (and the host's echoed ones) whose airtime has passed, in
        the order they came off the air."""
        out = bytearray()
        replies, echoes = self._outgoing, self._echoes
        while True:
            reply_due = bool(replies) and replies[0][0] <= now_v
            echo_due = bool(echoes) and echoes[0][0] <= now_v
            if reply_due and (not echo_due or replies[0][0] <= echoes[0][0]):
                out.append(replies.popleft()[1])
            elif echo_due:
                out.append(echoes.popleft()[1])
            else:
                break
        if out:
            os.write(self.master, bytes(out))

    def _read_host(self, now_v: float) -> None:
        """Take what the host wrote and put it on the (simulated) air."""
        try:
            data = os.read(self.master, 256)
        except OSError:  # the host closed the slave end
            data = b""
        if data:
            self._arrive(data, now_v)

    def _until_due(self, wait_v: float, now_v: float) -> float:
        """Wall seconds to wait: `wait_v` of virtual time, or less if a byte on the air
        arrives sooner."""
        for pending in (self._outgoing, self._incoming, self._echoes, self._robot_hears):
            if pending:
                wait_v = min(wait_v, max(0.0, pending[0][0] - now_v))
        return wait_v / self.speed

    def serve(self) -> None:
        """Run until stopped: read the host's bytes, run the robot, write replies on time."""
        world, server = self.robot.world, self.robot.firmware
        clock = world.clock
        tick_s = world.params.time_step_s
        gap_v = GAP_BYTES * airtime_s(1, self.baud)
        start_wall = time.monotonic()
        last_rx_v: float | None = None
        try:
            while not self._stop.is_set():
                now_v = self._virtual_now(start_wall)
                while server.busy and clock.now_s + tick_s <= now_v:
                    self._queue(server.tick(), clock.now_s)
                if not server.busy and clock.now_s < now_v:
                    clock.advance_s(now_v - clock.now_s)
                if last_rx_v is not None and now_v - last_rx_v >= gap_v:
                    last_rx_v = None
                    self._queue(server.flush(), clock.now_s)
                self._write_due(now_v)
                if server.busy:
                    wait_v = tick_s
                elif last_rx_v is not None:  # a burst may be ending: watch for its gap
                    wait_v = gap_v / 3
                else:  # idle: the host's bytes or a frame request wake the loop at once
                    wait_v = IDLE_WAIT_S * self.speed
                ready, _, _ = select.select(
                    [self.master, self._wake_r], [], [], self._until_due(wait_v, now_v)
                )
                if self._wake_r in ready:
                    self._serve_frames()
                if self.master in ready:
                    self._read_host(self._virtual_now(start_wall))
                arrived, at_v, from_host = self._arrived(self._virtual_now(start_wall))
                if arrived and at_v is not None:
                    if last_rx_v is None and from_host:  # the line was quiet: a command begins
                        self._maybe_reboot()
                    last_rx_v = at_v
                    self._queue(server.receive(arrived), max(clock.now_s, at_v))
        finally:
            self.close()

    def close(self) -> None:
        """Release the pty and the twin."""
        for fd in (self.master, self._slave, self._wake_r, self._wake_w):
            with contextlib.suppress(OSError):
                os.close(fd)
        self.robot.close()
