"""Errors of the CAN sensor frame layer; all derive from :class:`protocol.errors.ProtocolError`.

Every error names the frame's arbitration ID and, where one byte is at fault, its offset in the
8-byte payload, and carries the payload itself (``data``), so a log line says exactly which
frame and which byte was wrong.
"""

from __future__ import annotations

from protocol.errors import ProtocolError


class CanFrameError(ProtocolError):
    """A CAN sensor frame cannot be encoded or decoded.

    ``arbitration_id`` is the 11-bit CAN ID, ``offset`` the byte offset in the payload (or
    ``None`` when no single byte is at fault), ``data`` the payload as received.
    """

    def __init__(
        self,
        message: str,
        *,
        arbitration_id: int,
        data: bytes | bytearray | memoryview | None = None,
        offset: int | None = None,
    ) -> None:
        where = f" at byte offset {offset}" if offset is not None else ""
        super().__init__(
            f"CAN frame 0x{arbitration_id:03X}: {message}{where}",
            data=bytes(data) if data is not None else None,
            offset=offset,
        )
        self.arbitration_id = arbitration_id


class CanCrcError(CanFrameError):
    """The CRC-8 in byte 7 does not match the frame's ID and bytes 0..6 (a corrupted frame)."""


class CanEncodeError(CanFrameError):
    """Values cannot be put into a frame at all (NaN, infinity, a zero quaternion)."""


class SlcanError(ProtocolError):
    """A line of the SLCAN (LAWICEL) ASCII protocol is malformed; names the byte offset."""
