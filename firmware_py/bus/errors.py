"""Errors of the host-side DYNAMIXEL bus: ports, replies, device status, models, values.

Every error derives from :class:`BusError` (a :class:`firmware_py.errors.FirmwareError`) and
names what is wrong: the port, the motor ID, the bytes received, the item and its range.
"""

from __future__ import annotations

from firmware_py.errors import FirmwareError
from protocol.dxl import ErrorNumber, StatusError


class BusError(FirmwareError):
    """Base of every error of :mod:`firmware_py.bus`."""


# --- ports ---------------------------------------------------------------------------------
class PortError(BusError):
    """A port cannot be opened or used; ``port`` is its name or URL."""

    def __init__(self, message: str, *, port: str) -> None:
        super().__init__(message)
        self.port = port


class PortNotFoundError(PortError):
    """No such device (or nothing listens at the ``socket://`` address)."""


class PortBusyError(PortError):
    """The port is open elsewhere (EBUSY, or another process holds its exclusive lock)."""


class PortPermissionError(PortError):
    """The user may not open the port (EACCES / EPERM: usually the ``dialout`` group)."""


class PortIOError(PortError):
    """Reading or writing an open port failed (adapter unplugged, peer closed the socket)."""


# --- replies -------------------------------------------------------------------------------
class NoReplyError(BusError):
    """Motor ``dxl_id`` sent no status packet within ``timeout_s`` [s]."""

    def __init__(self, dxl_id: int, timeout_s: float, detail: str = "") -> None:
        extra = f"; {detail}" if detail else ""
        super().__init__(f"ID {dxl_id}: no reply within {timeout_s * 1e3:.1f} ms{extra}")
        self.dxl_id = dxl_id
        self.timeout_s = timeout_s


class CorruptReplyError(BusError):
    """Bytes arrived for motor ``dxl_id`` but no valid reply: ``data`` holds them all."""

    def __init__(self, dxl_id: int, reason: str, data: bytes = b"") -> None:
        shown = data[:64].hex(" ")
        more = " ..." if len(data) > 64 else ""
        received = f" (received {len(data)} bytes: {shown}{more})" if data else ""
        super().__init__(f"ID {dxl_id}: corrupt reply: {reason}{received}")
        self.dxl_id = dxl_id
        self.reason = reason
        self.data = bytes(data)


#: The device's error numbers in words, with what usually causes them (dynamixel.md §1.7).
ERROR_WORDS: dict[int, tuple[str, str]] = {
    ErrorNumber.RESULT_FAIL: ("Result Fail", "the instruction could not be processed"),
    ErrorNumber.INSTRUCTION: (
        "Instruction Error",
        "unknown instruction or Action without Reg Write",
    ),
    ErrorNumber.CRC: ("CRC Error", "the device received a corrupted packet"),
    ErrorNumber.DATA_RANGE: ("Data Range Error", "value outside the item's range"),
    ErrorNumber.DATA_LENGTH: ("Data Length Error", "fewer bytes than the item's size"),
    ErrorNumber.DATA_LIMIT: ("Data Limit Error", "value outside the configured limit item"),
    ErrorNumber.ACCESS: (
        "Access Error",
        "read-only or undefined address, or write to EEPROM while torque is on?",
    ),
}


class DeviceStatusError(BusError):
    """Motor ``dxl_id`` answered with an error in its status packet.

    ``status`` is the protocol's :class:`protocol.dxl.StatusError`; ``hint`` says what usually
    causes it in this context (e.g. "write to EEPROM while torque is on?"); ``action`` is what
    was being done ("writing return_delay_time @9").
    """

    def __init__(self, status: StatusError, *, hint: str = "", action: str = "") -> None:
        name, default_hint = ERROR_WORDS.get(
            status.error_number, ("Hardware Alert" if status.error_number == 0 else "Error", "")
        )
        if status.error_number not in ERROR_WORDS and status.error_number:
            name = f"undefined error number {status.error_number}"
        words = f"{name} ({hint or default_hint})" if hint or default_hint else name
        alert = "; hardware alert bit set (read hardware_error_status)" if status.alert else ""
        doing = f" while {action}" if action else ""
        super().__init__(f"ID {status.dxl_id}: {words}{doing}{alert}")
        self.status = status
        self.dxl_id = status.dxl_id
        self.error_number = status.error_number
        self.alert = status.alert
        self.name = name


# --- models, items, values -----------------------------------------------------------------
class UnknownModelError(BusError):
    """Motor ``dxl_id`` reports a model number that ``protocol.tables`` does not define."""

    def __init__(self, dxl_id: int, model_number: int) -> None:
        super().__init__(f"ID {dxl_id}: unknown model {model_number} (not in protocol.tables)")
        self.dxl_id = dxl_id
        self.model_number = model_number


class WrongModelError(BusError):
    """Motor ``dxl_id`` is not the model that was expected."""

    def __init__(self, dxl_id: int, expected: str, actual: str) -> None:
        super().__init__(f"ID {dxl_id}: expected model {expected}, the motor is {actual}")
        self.dxl_id = dxl_id
        self.expected = expected
        self.actual = actual


class UnknownItemError(BusError, LookupError):
    """A control-table item name the motor's model does not have (message lists close names)."""


class ItemAccessError(BusError):
    """The item cannot be used this way (e.g. writing a read-only item); checked before sending."""


class ValueRangeError(BusError, ValueError):
    """A value to write is outside the item's allowed raw range; nothing was sent.

    Attributes: ``dxl_id``, ``item`` (name), ``raw`` (the rejected raw value), ``low``/``high``
    (the allowed raw bounds), ``values`` (the allowed raw values if the table lists them),
    ``si_unit`` and ``si_per_raw`` (``""`` and ``None`` for unitless items), ``limits`` (the
    items that set the bounds at run time, e.g. ``("min_position_limit", "max_position_limit")``).
    """

    def __init__(
        self,
        dxl_id: int,
        item: str,
        raw: int,
        low: int,
        high: int,
        *,
        si_unit: str = "",
        si_per_raw: float | None = None,
        values: tuple[int, ...] | None = None,
        limits: tuple[str, ...] = (),
    ) -> None:
        self.dxl_id, self.item, self.raw = dxl_id, item, raw
        self.low, self.high, self.values = low, high, values
        self.si_unit, self.si_per_raw, self.limits = si_unit, si_per_raw, limits
        super().__init__(f"ID {dxl_id}: {item}: {self.describe_value(raw)} is {self.allowed()}")

    def describe_value(self, raw: int) -> str:
        """``raw`` with its SI value when the item has a unit: ``279617 raw (3.5000 rad)``."""
        if self.si_per_raw is None or not self.si_unit:
            return str(raw)
        return f"{raw} raw ({raw * self.si_per_raw:.4f} {self.si_unit})"

    def allowed(self) -> str:
        """What is allowed, in SI when the item has a unit: ``outside -3.1416..3.1416 rad``."""
        if self.values is not None:
            return "not one of " + ", ".join(str(v) for v in self.values)
        if self.si_per_raw is None or not self.si_unit:
            bounds = f"{self.low}..{self.high}"
        else:
            lo, hi = self.low * self.si_per_raw, self.high * self.si_per_raw
            bounds = f"{lo:.4f}..{hi:.4f} {self.si_unit} (raw {self.low}..{self.high})"
        by = f", set by {'/'.join(self.limits)}" if self.limits else ""
        return f"outside {bounds}{by}"


class BusArgumentError(BusError, ValueError):
    """A bus call got an impossible argument (buffer too small, negative size, bad ID)."""
