"""The FTDI latency timer of a USB-RS485 adapter (U2D2 and other FTDI-based adapters).

An FTDI chip holds a partly filled receive buffer until its latency timer expires (16 ms by
default on Linux), so every short reply can arrive up to that late; ROBOTIS recommends 1 ms
(dynamixel.md §4.1). Linux exposes the timer as
``/sys/bus/usb-serial/devices/ttyUSBn/latency_timer`` (milliseconds).

:func:`read_latency_timer` resolves the port's symlinks (``/dev/serial/by-id/...``) to the
kernel name and reads that file; it returns ``None`` for pyserial URLs, ptys and any device
without the file (not FTDI, or not Linux). ``sysfs_root`` is a parameter so tests can point it
at a fake tree. :func:`latency_warning` gives the text to show when the timer is too high.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from firmware_py.bus.errors import BusError
from firmware_py.bus.serial_port import is_url

#: Where Linux mounts sysfs.
SYSFS_ROOT = Path("/sys")
#: The latency timer ROBOTIS recommends [ms].
RECOMMENDED_LATENCY_MS = 1
#: The udev rule that sets 1 ms for every FTDI adapter when it is plugged in.
UDEV_RULE = 'ACTION=="add", SUBSYSTEM=="usb-serial", DRIVER=="ftdi_sio", ATTR{latency_timer}="1"'


@dataclass(frozen=True)
class LatencyTimer:
    """The latency timer of one adapter: ``device`` ("ttyUSB0"), its sysfs ``path``, value [ms]."""

    device: str
    path: Path
    latency_ms: int

    @property
    def latency_s(self) -> float:
        """The timer in seconds."""
        return self.latency_ms * 1e-3


def device_name(port: str) -> str | None:
    """The kernel name of a native port (``ttyUSB0``) with symlinks resolved; ``None`` for URLs."""
    if is_url(port):
        return None
    return os.path.basename(os.path.realpath(port))


def latency_timer_path(port: str, *, sysfs_root: Path = SYSFS_ROOT) -> Path | None:
    """The sysfs ``latency_timer`` file of ``port``, or ``None`` if it has none."""
    name = device_name(port)
    if not name:
        return None
    path = Path(sysfs_root) / "bus" / "usb-serial" / "devices" / name / "latency_timer"
    return path if path.is_file() else None


def read_latency_timer(port: str, *, sysfs_root: Path = SYSFS_ROOT) -> LatencyTimer | None:
    """The adapter's latency timer, or ``None`` for ptys, sockets and non-FTDI devices.

    Raises :class:`BusError` naming the file if it exists but cannot be read or parsed.
    """
    path = latency_timer_path(port, sysfs_root=sysfs_root)
    if path is None:
        return None
    try:
        text = path.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError) as exc:
        raise BusError(f"{path}: cannot read the latency timer: {exc}") from exc
    try:
        value = int(text)
    except ValueError:
        raise BusError(f"{path}: latency timer {text!r} is not a number of ms") from None
    return LatencyTimer(device=path.parent.name, path=path, latency_ms=value)


def latency_report(timer: LatencyTimer) -> str:
    """One line for the user: ``ttyUSB0: FTDI latency timer 16 ms (/sys/...)``."""
    return f"{timer.device}: FTDI latency timer {timer.latency_ms} ms ({timer.path})"


def latency_warning(
    timer: LatencyTimer | None, *, max_ms: int = RECOMMENDED_LATENCY_MS
) -> str | None:
    """The warning (with the fix) when the timer is above ``max_ms`` [ms], else ``None``."""
    if timer is None or timer.latency_ms <= max_ms:
        return None
    return (
        f"{timer.device}: FTDI latency timer is {timer.latency_ms} ms (above {max_ms} ms): "
        f"every reply may wait up to {timer.latency_ms} ms in the adapter. Fix now: "
        f"echo 1 > {timer.path} (as root, or echo 1 | sudo tee {timer.path}); for good, "
        f"a udev rule such as "
        f"/etc/udev/rules.d/99-ftdi-latency.rules: {UDEV_RULE}"
    )


def reply_margin_s(timer: LatencyTimer | None, floor_s: float) -> float:
    """Reply slack [s] for the adapter: twice its latency timer plus 2 ms, at least ``floor_s``.

    The same allowance the ROBOTIS SDK makes (``2 * LATENCY_TIMER + 2`` ms, dynamixel.md §4.1),
    but from the measured timer instead of an assumed 16 ms.
    """
    if timer is None:
        return floor_s
    return max(floor_s, 2.0 * timer.latency_s + 2e-3)
