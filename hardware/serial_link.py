"""The real serial line to the robot's RF module, through pyserial (`serial_for_url`).

Works with device paths (/dev/ttyUSB0, /dev/pts/3) and pyserial URLs (loop://, spy://...,
socket://host:port). Opening errors become one-line DeviceErrors that say what to do.
"""

from __future__ import annotations

import errno
import logging
import time

import serial

from mazelab.errors import DeviceError

log = logging.getLogger(__name__)


def _open_error(port: str, exc: Exception) -> DeviceError:
    code = getattr(exc, "errno", None)
    text = str(exc)
    if code == errno.ENOENT or "No such file" in text:
        return DeviceError(
            f"field '--port': serial port {port} does not exist (allowed: a device such as "
            "/dev/ttyUSB0 or a pyserial URL such as socket://host:port)"
        )
    if code in (errno.EACCES, errno.EPERM) or "Permission denied" in text:
        return DeviceError(
            f"field '--port': no permission to open {port} (add your user to the 'dialout' group)"
        )
    if code == errno.EBUSY or "exclusively lock" in text or "busy" in text.lower():
        return DeviceError(
            f"field '--port': serial port {port} is busy (another program has it open)"
        )
    first_line = " ".join(text.split())
    return DeviceError(f"field '--port': cannot open {port}: {first_line}")


class SerialLink:
    """A `Link` over pyserial; its clock is the wall clock."""

    def __init__(self, port: str, baud: int = 300) -> None:
        if baud <= 0:
            raise DeviceError(f"field '--baud': {baud} (allowed: a positive rate such as 300)")
        self.port = port
        self.baud = baud
        try:
            self._serial = serial.serial_for_url(
                port, baudrate=baud, bytesize=8, parity="N", stopbits=1, timeout=0, exclusive=True
            )
        except (serial.SerialException, OSError, ValueError) as exc:
            raise _open_error(port, exc) from None
        log.info("opened %s at %d baud", port, baud)

    def write(self, data: bytes) -> None:
        """Send bytes."""
        try:
            self._serial.write(data)
            self._serial.flush()
        except (serial.SerialException, OSError) as exc:
            raise DeviceError(f"serial port {self.port} failed while writing: {exc}") from None

    def read(self, timeout_s: float, size: int = 1) -> bytes:
        """Bytes that arrive within `timeout_s`; returns as soon as `size` have (and with
        them whatever else is waiting)."""
        try:
            self._serial.timeout = max(0.0, timeout_s)
            first = self._serial.read(max(1, size))
            if not first:
                return b""
            self._serial.timeout = 0
            return bytes(first) + bytes(self._serial.read(self._serial.in_waiting or 0))
        except (serial.SerialException, OSError) as exc:
            raise DeviceError(f"serial port {self.port} failed while reading: {exc}") from None

    def now_s(self) -> float:
        """Monotonic wall time [s]."""
        return time.monotonic()

    def close(self) -> None:
        """Close the port."""
        self._serial.close()
