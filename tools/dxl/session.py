"""Opening the port for a ``dxl`` command: transport, latency report, client, option parsing.

At open the FTDI latency timer of a real USB adapter is reported on stderr, with a warning and
the fix when it is above 1 ms; the reply margin then allows for it (twice the timer plus 2 ms),
unless ``--timeout`` sets the margin explicitly.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from firmware_py.bus import (
    BusError,
    DxlClient,
    LatencyTimer,
    ReplyTiming,
    SerialTransport,
    latency_report,
    latency_warning,
    read_latency_timer,
    reply_margin_s,
)
from tools.errors import CliError

#: Reply margin [s] beyond the wire-time model, when the adapter needs no more.
DEFAULT_MARGIN_S = 0.020
#: Reply margin [s] per ping of a scan (a silent ID costs this much).
SCAN_MARGIN_S = 0.010
#: Multipliers of baud-rate suffixes: ``1M``, ``57.6k``.
_BAUD_SUFFIX = {"k": 1_000, "K": 1_000, "M": 1_000_000, "m": 1_000_000}


def parse_bauds(text: str) -> list[int]:
    """``57600,1000000`` or ``57.6k,1M`` -> bit rates [bit/s]."""
    out = []
    for part in text.split(","):
        part = part.strip()
        scale = _BAUD_SUFFIX.get(part[-1:], 1)
        digits = part[:-1] if scale != 1 else part
        try:
            value = round(float(digits) * scale)
        except ValueError:
            raise CliError(f"--baud: {part!r} is not a bit rate (e.g. 1000000 or 1M)") from None
        if value <= 0:
            raise CliError(f"--baud: {part!r} must be positive")
        out.append(value)
    return out


def parse_ids(text: str, *, low: int = 0, high: int = 252) -> list[int]:
    """``1,2,5-8`` -> ``[1, 2, 5, 6, 7, 8]``, each ``low..high``, no repeats, in order given."""
    out: list[int] = []
    for part in text.split(","):
        first, _, last = part.strip().partition("-")
        try:
            lo, hi = int(first), int(last or first)
        except ValueError:
            raise CliError(f"ID list {text!r}: {part!r} is not an ID or a range A-B") from None
        if not low <= lo <= hi <= high:
            raise CliError(f"ID list {text!r}: {part!r} is outside {low}..{high}")
        out.extend(i for i in range(lo, hi + 1) if i not in out)
    return out


def motor_id(text: str) -> int:
    """An argparse type: a motor ID 0..252."""
    try:
        value = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a motor ID (0..252)") from None
    if not 0 <= value <= 252:
        raise argparse.ArgumentTypeError(f"ID {value} is outside 0..252")
    return value


def one_baud(args: argparse.Namespace) -> int:
    """The single ``--baud`` of a command that talks at one rate."""
    bauds = parse_bauds(args.baud)
    if len(bauds) != 1:
        raise CliError(
            f"--baud {args.baud}: this command takes one bit rate (only scan takes a list)"
        )
    return bauds[0]


def warn(message: str) -> None:
    """A line on stderr for the person at the terminal."""
    print(f"dxl: {message}", file=sys.stderr)


def report_latency(port: str) -> LatencyTimer | None:
    """Print the adapter's latency timer (and a warning with the fix when above 1 ms)."""
    try:
        timer = read_latency_timer(port)
    except BusError as exc:
        warn(f"warning: {exc}")
        return None
    if timer is not None:
        warn(latency_report(timer))
        warning = latency_warning(timer)
        if warning is not None:
            warn(f"warning: {warning}")
    return timer


@dataclass
class Session:
    """An open port and its client (``transport.set_baud`` changes the rate, e.g. for scans)."""

    transport: SerialTransport
    client: DxlClient
    latency: LatencyTimer | None

    def set_baud(self, baud_bps: int) -> None:
        """Talk at ``baud_bps`` from now on (port and timing model)."""
        self.transport.set_baud(baud_bps)
        self.client.baud_bps = baud_bps


@contextmanager
def open_session(
    args: argparse.Namespace, baud_bps: int, *, floor_margin_s: float = DEFAULT_MARGIN_S
) -> Iterator[Session]:
    """Open ``--port`` at ``baud_bps``, report its latency timer, yield the session, close."""
    if not args.port:
        raise CliError("--port is required (e.g. --port /dev/ttyUSB0 or --port socket://HOST:PORT)")
    transport = SerialTransport(args.port, baud_bps)
    try:
        timer = report_latency(args.port)
        margin = args.timeout if args.timeout is not None else reply_margin_s(timer, floor_margin_s)
        timing = ReplyTiming(margin_s=margin)
        client = DxlClient(transport, baud_bps=baud_bps, timing=timing)
        yield Session(transport, client, timer)
    finally:
        transport.close()


def check_model(args: argparse.Namespace, session: Session, dxl_id: int) -> None:
    """With ``--model``, fail (WrongModelError) unless motor ``dxl_id`` is that model."""
    if args.model:
        session.client.expect_model(dxl_id, args.model)


def report_alerts(session: Session) -> None:
    """Warn about motors whose last reply had the hardware-alert bit, naming the error bits."""
    for dxl_id in sorted(session.client.alerts):
        try:
            names = ", ".join(session.client.hardware_errors(dxl_id)) or "no bit named"
        except BusError as exc:
            names = f"hardware_error_status unreadable: {exc}"
        warn(f"warning: ID {dxl_id}: hardware alert: {names} (reboot clears it)")
