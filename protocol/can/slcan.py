"""The SLCAN (LAWICEL CAN232/CANUSB) ASCII protocol, as spoken by USB-CAN adapters.

Lines end in carriage return (``\\r``). The host sends commands; the adapter answers ``\\r``
(OK) or BEL (``\\a``, error) and sends every received CAN frame as a line:

- ``tIIILDD..``: 11-bit ID ``III`` (3 hex digits), length ``L`` (0..8), ``L`` bytes in hex;
  ``TIIIIIIIILDD..`` the same with a 29-bit ID; ``r``/``R`` remote frames (no data);
  with timestamps on (``Z1``), 4 hex digits of milliseconds (0..59999) follow;
- commands python-can's ``slcan`` interface sends: ``S0``..``S8`` (bit rate 10 k..1 M),
  ``O`` (open), ``L`` (open listen-only), ``C`` (close), an empty line (a data bit rate of
  none), ``V``/``N`` (version, serial number), and ``t``/``T``/``r``/``R`` to transmit, which
  the adapter acknowledges with ``z\\r`` / ``Z\\r``.

Pure: formatting and parsing only; the pty server in ``sim_bus.sensors`` does the I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

from protocol.can.errors import SlcanError

OK = b"\r"
ERROR = b"\a"
TERMINATOR = 0x0D
MAX_LINE_BYTES = 64
"""Longer than any valid line (``T`` + 8 + 1 + 16 + 4 = 30 characters)."""

BITRATE_COMMANDS = {
    "S0": 10_000,
    "S1": 20_000,
    "S2": 50_000,
    "S3": 100_000,
    "S4": 125_000,
    "S5": 250_000,
    "S6": 500_000,
    "S7": 750_000,
    "S8": 1_000_000,
}
"""Bit-rate commands and their bit rate [bit/s]."""
FRAME_KINDS = frozenset("tTrR")


@dataclass(frozen=True)
class SlcanFrame:
    """A CAN frame carried by one SLCAN line."""

    arbitration_id: int
    data: bytes
    extended: bool = False
    remote: bool = False


def format_frame(frame: SlcanFrame, timestamp_ms: int | None = None) -> bytes:
    """The SLCAN line (terminator included) that reports ``frame``."""
    kind = ("R" if frame.remote else "T") if frame.extended else ("r" if frame.remote else "t")
    ident = f"{frame.arbitration_id:08X}" if frame.extended else f"{frame.arbitration_id:03X}"
    body = "" if frame.remote else frame.data.hex().upper()
    stamp = "" if timestamp_ms is None else f"{timestamp_ms % 60000:04X}"
    return f"{kind}{ident}{len(frame.data)}{body}{stamp}\r".encode("ascii")


def _hex(line: str, start: int, stop: int) -> int:
    digits = line[start:stop]
    if len(digits) != stop - start:
        raise SlcanError(f"SLCAN line {line!r} ends early", offset=len(line))
    for index, char in enumerate(digits):
        if char not in "0123456789ABCDEFabcdef":
            raise SlcanError(f"SLCAN line {line!r}: {char!r} is not hex", offset=start + index)
    return int(digits, 16)


def parse_frame(line: str) -> SlcanFrame:
    """The frame of a ``t``/``T``/``r``/``R`` line (without its terminator)."""
    if not line or line[0] not in FRAME_KINDS:
        raise SlcanError(f"SLCAN line {line!r} is not a frame", offset=0)
    extended = line[0] in "TR"
    remote = line[0] in "rR"
    id_digits = 8 if extended else 3
    arbitration_id = _hex(line, 1, 1 + id_digits)
    if arbitration_id > (0x1FFFFFFF if extended else 0x7FF):
        raise SlcanError(f"SLCAN line {line!r}: ID 0x{arbitration_id:X} out of range", offset=1)
    dlc_offset = 1 + id_digits
    dlc = _hex(line, dlc_offset, dlc_offset + 1)
    if dlc > 8:
        raise SlcanError(f"SLCAN line {line!r}: length {dlc} > 8", offset=dlc_offset)
    data_offset = dlc_offset + 1
    data_chars = 0 if remote else 2 * dlc
    if data_chars:
        _hex(line, data_offset, data_offset + data_chars)
    # Tolerate a trailing 4-digit timestamp; anything else is malformed.
    rest = len(line) - data_offset - data_chars
    if rest not in (0, 4):
        raise SlcanError(f"SLCAN line {line!r} has {rest} extra characters", offset=len(line))
    # A remote frame has no data; its requested length is kept as that many zero bytes.
    data = bytes(dlc) if remote else bytes.fromhex(line[data_offset : data_offset + data_chars])
    return SlcanFrame(arbitration_id, data, extended, remote)


class LineSplitter:
    """Cuts a byte stream into SLCAN lines (terminator removed), bounded in length."""

    def __init__(self, max_line_bytes: int = MAX_LINE_BYTES) -> None:
        self._buffer = bytearray()
        self._max = max_line_bytes
        self._discarding = False
        self.overlong_lines = 0
        """Lines dropped because no terminator came within ``max_line_bytes``."""

    def feed(self, chunk: bytes) -> list[str]:
        """The complete lines in ``chunk`` plus what was buffered before it."""
        lines: list[str] = []
        for byte in chunk:
            if byte == TERMINATOR:
                if not self._discarding:
                    lines.append(self._buffer.decode("ascii", errors="replace"))
                self._discarding = False
                self._buffer.clear()
            elif self._discarding:
                continue
            elif len(self._buffer) >= self._max:
                # Drop the whole overlong line, up to its terminator, not just its head.
                self.overlong_lines += 1
                self._discarding = True
                self._buffer.clear()
            else:
                self._buffer.append(byte)
        return lines
