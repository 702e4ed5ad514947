"""Exceptions of the DYNAMIXEL codec, all derived from :class:`protocol.errors.ProtocolError`.

Two families:

* local errors: a builder got an impossible argument (:class:`DxlArgumentError`) or received
  bytes are not a well-formed packet (:class:`MalformedPacketError` and subclasses);
* device errors: a status packet's ERR byte reports a failure (:class:`StatusError` and one
  subclass per error number 1..7, plus :class:`HardwareAlert` for the alert bit alone).

:func:`status_exception` is the non-raising decode (returns the exception or ``None``);
:func:`raise_for_error_byte` raises it (:func:`protocol.dxl.status.raise_for_status` does the
same for a parsed packet).
"""

from __future__ import annotations

from enum import IntEnum

from protocol.dxl.constants import ERROR_ALERT_BIT, ERROR_NUMBER_MASK
from protocol.errors import ProtocolError


class DxlError(ProtocolError):
    """Base of every error of :mod:`protocol.dxl`."""


class DxlArgumentError(DxlError, ValueError):
    """A builder or encoder was given a value that cannot go on the wire (ID, length, data)."""


class MalformedPacketError(DxlError):
    """Bytes that are not a well-formed packet (framing, LEN, parameters); carries the bytes."""


class ChecksumMismatchError(MalformedPacketError):
    """The CRC-16 received does not match the one computed over the received bytes."""


class StuffingError(MalformedPacketError):
    """An ``FF FF FD`` in a stuffed body is not followed by the stuffing ``FD``."""


class UnknownInstructionError(MalformedPacketError):
    """An instruction packet with a code this codec does not know (a device answers 0x02)."""


class FastReplyError(MalformedPacketError):
    """A Fast Sync/Bulk Read reply does not have the segment layout that was expected."""


class ErrorNumber(IntEnum):
    """Error numbers of the status ERR byte (bits 6..0), dynamixel.md §1.7."""

    RESULT_FAIL = 1
    INSTRUCTION = 2
    CRC = 3
    DATA_RANGE = 4
    DATA_LENGTH = 5
    DATA_LIMIT = 6
    ACCESS = 7


class StatusError(DxlError):
    """A device reported an error in its status packet.

    Attributes: ``dxl_id`` (the replying device), ``data`` (the status packet bytes),
    ``error_byte`` (the whole ERR byte), ``error_number`` (bits 6..0) and ``alert`` (bit 7: the
    device also has a hardware problem; read its Hardware Error Status).
    """

    description = "device error"

    def __init__(self, dxl_id: int, error_byte: int, data: bytes = b"") -> None:
        number = error_byte & ERROR_NUMBER_MASK
        alert = " with hardware alert" if error_byte & ERROR_ALERT_BIT else ""
        super().__init__(
            f"ID {dxl_id}: {self.description} (ERR 0x{error_byte:02X}{alert})",
            dxl_id=dxl_id,
            data=data,
        )
        self.error_byte = error_byte
        self.error_number = number
        self.alert = bool(error_byte & ERROR_ALERT_BIT)


class ResultFail(StatusError):  # noqa: N818 - the e-manual's name
    description = "Result Fail: the instruction could not be processed"


class InstructionError(StatusError):
    description = "Instruction Error: unknown instruction or Action without Reg Write"


class CrcError(StatusError):
    description = "CRC Error: the device received a packet with a wrong CRC"


class DataRangeError(StatusError):
    description = "Data Range Error: value outside the item's range"


class DataLengthError(StatusError):
    description = "Data Length Error: fewer bytes than the item's size"


class DataLimitError(StatusError):
    description = "Data Limit Error: value outside the configured limit"


class AccessError(StatusError):
    description = "Access Error: address not readable/writable now"


class UnknownStatusError(StatusError):
    description = "undefined error number"


class HardwareAlert(StatusError):  # noqa: N818 - the e-manual's name
    description = "Hardware Alert: read Hardware Error Status"


_BY_NUMBER: dict[int, type[StatusError]] = {
    ErrorNumber.RESULT_FAIL: ResultFail,
    ErrorNumber.INSTRUCTION: InstructionError,
    ErrorNumber.CRC: CrcError,
    ErrorNumber.DATA_RANGE: DataRangeError,
    ErrorNumber.DATA_LENGTH: DataLengthError,
    ErrorNumber.DATA_LIMIT: DataLimitError,
    ErrorNumber.ACCESS: AccessError,
}


def status_exception(dxl_id: int, error_byte: int, data: bytes = b"") -> StatusError | None:
    """The exception an ERR byte stands for, or ``None`` if it is 0 (non-raising decode).

    An error number (1..7, others :class:`UnknownStatusError`) wins over the alert bit, because
    it says what happened to the instruction; its ``alert`` attribute still tells about bit 7.
    The alert bit alone gives :class:`HardwareAlert` (the instruction itself succeeded).
    """
    if error_byte == 0:
        return None
    number = error_byte & ERROR_NUMBER_MASK
    if number == 0:
        return HardwareAlert(dxl_id, error_byte, data)
    return _BY_NUMBER.get(number, UnknownStatusError)(dxl_id, error_byte, data)


def raise_for_error_byte(dxl_id: int, error_byte: int, data: bytes = b"") -> None:
    """Raise the :class:`StatusError` for a non-zero ERR byte; return if it is 0."""
    exc = status_exception(dxl_id, error_byte, data)
    if exc is not None:
        raise exc
