"""Typed handles on the firmware core's shared library: its entry points and the C globals
through which the platform layer feeds it sensor readings and takes its outputs."""

from __future__ import annotations

import ctypes
import functools

from twin.core_build import load_core


class CoreLibrary:
    """Typed handles on the core library's functions and globals."""

    def __init__(self) -> None:
        lib = load_core()
        self.lib = lib
        self.ir = (ctypes.c_int * 4).in_dll(lib, "in_ir")
        self.line = (ctypes.c_int * 3).in_dll(lib, "in_line")
        self.touch = ctypes.c_int.in_dll(lib, "in_touch")
        self.pulse_left = ctypes.c_int.in_dll(lib, "out_pulse_left")
        self.pulse_right = ctypes.c_int.in_dll(lib, "out_pulse_right")
        self.motion = ctypes.c_int.in_dll(lib, "out_motion")
        self.tx = (ctypes.c_int * 96).in_dll(lib, "out_tx")
        self.tx_len = ctypes.c_int.in_dll(lib, "out_tx_len")
        self.needs = ctypes.c_int.in_dll(lib, "core_needs")
        self.phase = ctypes.c_int.in_dll(lib, "phase")
        self.heading = ctypes.c_int.in_dll(lib, "heading")
        self.outcome = ctypes.c_int.in_dll(lib, "outcome")
        self.trim = ctypes.c_int.in_dll(lib, "trim")
        self.boot_id = ctypes.c_int.in_dll(lib, "boot_id")
        self.last_command_id = ctypes.c_int.in_dll(lib, "last_command_id")
        self.job_type = ctypes.c_int.in_dll(lib, "job_type")
        self.payload = (ctypes.c_int * 16).in_dll(lib, "payload_out")
        self.stats = {
            name: ctypes.c_int.in_dll(lib, f"stat_{name}")
            for name in ("frames", "crc_errors", "length_errors", "repaired")
        }
        self.rx_count = ctypes.c_int.in_dll(lib, "rx_count")
        self.queue_count = ctypes.c_int.in_dll(lib, "queue_count")
        self.stop_left, self.stop_right, self.span = (lib.core_constant(k) for k in (1, 2, 3))


@functools.cache
def core_library() -> CoreLibrary:
    """The core's library, built on first use and loaded once per process."""
    return CoreLibrary()
