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
from dataclasses import dataclass, field

import cv2

from mazelab.errors import ConfigError
from mazelab.link.frames import airtime_s
from mazelab.maze.model import Maze
from mazelab.seeding import make_rng
from twin.link_factory import TwinRobot, twin_robot
from twin.radio_air import RadioAir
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
    `counters` says what it served and lost, `air` what the radios did (`RadioAir`),
    `frames_served` and `frames_dropped` what the camera did.

    Args:
        maze: the maze the twin is built on.
        config: the twin's settings (seed, noise, surfaces, camera).
        speed: times faster than real time.
        baud: the radio's rate [bits/s].
        faults: lost bytes, reboots and falling silent (`LinkFaults`; no other kind).
        frame_drop: the chance that the served camera drops a frame asked for.
        echo: host and robot hear each byte they send as it goes out.
        idle_noise: the chance that a receiver puts out a noise byte in a byte time its
            sender is silent (a receiver without squelch).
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
        idle_noise: float = 0.0,
    ) -> None:
        if speed <= 0:
            raise ValueError(f"speed {speed} (allowed: > 0)")
        if not 0.0 <= frame_drop < 1.0:
            raise ConfigError("frame_drop", f"{frame_drop}", allowed="0 <= chance < 1")
        if not 0.0 <= idle_noise <= 1.0:
            raise ConfigError("idle_noise", f"{idle_noise}", allowed="a chance 0..1")
        self.faults = faults or LinkFaults()
        kinds = dataclasses.replace(self.faults, drop_byte=0.0, reboot=0.0, disconnect_at_s=None)
        if kinds != LinkFaults():
            raise ConfigError(
                "faults", f"{kinds}", allowed="drop_byte, reboot and disconnect_at_s on a pty"
            )
        self.speed = speed
        self.baud = baud
        self.robot: TwinRobot = twin_robot(maze, config, baud=baud)
        self._fault_rng = make_rng(self.robot.world.config.seed, "twin/pty")
        self.air = RadioAir(baud, self.faults, self._fault_rng, echo=echo, idle_noise=idle_noise)
        self.counters: LinkCounters = self.air.counters
        self.frame_drop = frame_drop
        self._frame_rng = make_rng(self.robot.world.config.seed, "twin/pty-camera")
        self.frames_served = self.frames_dropped = 0
        self.master, slave = os.openpty()
        tty.setraw(slave)
        self.device = os.ttyname(slave)
        self._slave = slave
        self._stop = threading.Event()
        self._first_byte_v: float | None = None  # when the host's first byte came [virtual s]
        self._last_rx_v: float | None = None  # the last byte the robot's receiver put out
        self._last_host_v: float | None = None  # ... of the host's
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

    def _queue(self, data: bytes, now_v: float) -> None:
        """The robot's reply bytes put on the radio (none from a robot fallen silent)."""
        if not self.silent:
            self.air.send_to_host(data, now_v)

    def _arrive(self, data: bytes, now_v: float) -> None:
        """Host bytes put on the radio now (a robot fallen silent hears none)."""
        if self._first_byte_v is None:
            self._first_byte_v = now_v
        if self.silent:
            self.counters.bytes_to_robot += len(data)
        else:
            self.air.send_to_robot(data, now_v)

    def _maybe_reboot(self) -> None:
        """A power glitch, with the faults' chance, as a command begins to reach an idle robot."""
        chance = self.faults.reboot
        if chance > 0 and not self.robot.firmware.busy and self._fault_rng.random() < chance:
            self.counters.reboots += 1
            self.robot.firmware.reboot()

    def _write_due(self, now_v: float) -> None:
        """Write to the host what its receiver has put out by `now_v`."""
        self.air.draw_noise(now_v)
        out = self.air.at_host(now_v)
        if out:
            os.write(self.master, out)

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
        due_v = self.air.next_due_v()
        if due_v is not None:
            wait_v = min(wait_v, max(0.0, due_v - now_v))
        if self.air.idle_noise > 0:  # the noise is drawn as the loop goes: a few bytes at a time
            wait_v = min(wait_v, GAP_BYTES * self.air.byte_s)
        return wait_v / self.speed

    def serve(self) -> None:
        """Run until stopped: read the host's bytes, run the robot, write replies on time."""
        world, server = self.robot.world, self.robot.firmware
        clock = world.clock
        tick_s = world.params.time_step_s
        gap_v = GAP_BYTES * airtime_s(1, self.baud)
        start_wall = time.monotonic()
        self._last_rx_v = self._last_host_v = None
        try:
            while not self._stop.is_set():
                now_v = self._virtual_now(start_wall)
                while server.busy and clock.now_s + tick_s <= now_v:
                    self._queue(server.tick(), clock.now_s)
                if not server.busy and clock.now_s < now_v:
                    clock.advance_s(now_v - clock.now_s)
                if self._last_rx_v is not None and now_v - self._last_rx_v >= gap_v:
                    self._last_rx_v = None
                    self._queue(server.flush(), clock.now_s)
                self._write_due(now_v)
                if server.busy:
                    wait_v = tick_s
                elif self._last_rx_v is not None:  # a burst may be ending: watch for its gap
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
                self._hear(self._virtual_now(start_wall), gap_v)
        finally:
            self.close()

    def _hear(self, now_v: float, gap_v: float) -> None:
        """Hand the robot what its receiver put out by `now_v`; a command from a host that
        had been quiet for `gap_v` may meet a reboot."""
        arrived, at_v, from_host = self.air.at_robot(now_v)
        if not arrived or at_v is None:
            return
        if from_host:
            if self._last_host_v is None or at_v - self._last_host_v >= gap_v:
                self._maybe_reboot()
            self._last_host_v = at_v
        self._last_rx_v = at_v
        clock = self.robot.world.clock
        self._queue(self.robot.firmware.receive(arrived), max(clock.now_s, at_v))

    def close(self) -> None:
        """Release the pty and the twin."""
        for fd in (self.master, self._slave, self._wake_r, self._wake_w):
            with contextlib.suppress(OSError):
                os.close(fd)
        self.robot.close()
