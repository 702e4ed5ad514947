"""DxlClient: the synchronous DYNAMIXEL driver with models, items by name and SI units.

Built on :class:`firmware_py.bus.raw.RawClient` (ping, scan, read/write bytes, reboot, factory
reset, sync read/write over any :class:`protocol.transport.Transport`). The model of a motor
comes from its ping (or :meth:`DxlClient.set_model`); items are looked up by name in
``protocol.tables``, encoded there, converted to SI there, and checked before any byte is sent:
read-only items, listed values, the static range and the run-time limits read from the motor
(goal position within the position limits, goal torque within +-torque limit).

Example::

    client = DxlClient(SerialTransport("/dev/ttyUSB0"), baud_bps=1_000_000)
    client.ping(1).model_name                      # 'H54-200-S500-R'
    client.read_item(1, "present_position")        # rad
    client.write_item(1, "goal_position", 0.5)     # rad -> raw 39946, range-checked
"""

from __future__ import annotations

from collections.abc import Sequence

from firmware_py.bus.errors import BusArgumentError, UnknownModelError, WrongModelError
from firmware_py.bus.items import (
    EXTENDED_POSITION_MODES,
    check_value,
    check_writable,
    find_item,
    limit_items,
    read_plan,
    si_unit,
)
from firmware_py.bus.raw import RawClient
from firmware_py.bus.timing import ReplyTiming
from protocol import tables
from protocol.dxl import FactoryResetOption
from protocol.tables import Item, Model, UnknownNameError
from protocol.transport import Transport

#: The factory default ID a motor takes after a reset that does not keep its ID.
FACTORY_ID = 1


class DxlClient(RawClient):
    """Request/response driver for one chain, with items by name (see the module docstring)."""

    def __init__(
        self,
        transport: Transport,
        *,
        baud_bps: int = 1_000_000,
        timing: ReplyTiming | None = None,
        status_return_level: int = 2,
        rx_capacity: int = 8192,
    ) -> None:
        super().__init__(
            transport,
            baud_bps=baud_bps,
            timing=timing,
            status_return_level=status_return_level,
            rx_capacity=rx_capacity,
        )
        self._models: dict[int, Model] = {}

    # --- models ---------------------------------------------------------------------------
    def model_of(self, dxl_id: int) -> Model:
        """The model of ``dxl_id`` (pinged once, then remembered)."""
        model = self._models.get(dxl_id)
        if model is None:
            reply = self.ping(dxl_id)
            if reply.model is None:
                raise UnknownModelError(dxl_id, reply.model_number)
            model = self._models[dxl_id] = reply.model
        return model

    def set_model(self, dxl_id: int, model: Model | None) -> None:
        """Declare (or with ``None`` forget) the model of ``dxl_id`` without pinging it."""
        if model is None:
            self._models.pop(dxl_id, None)
        else:
            self._models[dxl_id] = model

    def expect_model(self, dxl_id: int, expected: Model | str | int) -> Model:
        """Ping ``dxl_id``; :class:`WrongModelError` unless it is ``expected`` (name or number)."""
        try:
            want = expected if isinstance(expected, Model) else tables.model(expected)
        except UnknownNameError as exc:
            raise BusArgumentError(str(exc)) from None
        reply = self.ping(dxl_id)
        if reply.model_number != want.number:
            actual = f"{reply.model_name} (model number {reply.model_number})"
            raise WrongModelError(dxl_id, f"{want.name} ({want.number})", actual)
        self._models[dxl_id] = want
        return want

    def factory_reset(self, dxl_id: int, option: FactoryResetOption) -> None:
        """Factory-reset ``dxl_id``; without keeping the ID the motor answers as ID 1 after."""
        super().factory_reset(dxl_id, option)
        self._models.pop(dxl_id, None)
        if option == FactoryResetOption.ALL:
            self._models.pop(FACTORY_ID, None)

    # --- items ----------------------------------------------------------------------------
    def item(self, dxl_id: int, name: str) -> Item:
        """The item ``name`` of the motor's model (:class:`UnknownItemError` with close names)."""
        return find_item(self.model_of(dxl_id), name, dxl_id)

    def read_items_raw(self, dxl_id: int, names: Sequence[str]) -> dict[str, int]:
        """Raw values of ``names`` (neighbouring items share one Read), in the order asked."""
        model = self.model_of(dxl_id)
        wanted = [find_item(model, name, dxl_id) for name in names]
        values: dict[str, int] = {}
        for address, length, group in read_plan(model, wanted):
            data = self.read(dxl_id, address, length, group[0] if len(group) == 1 else None)
            for it in group:
                values[it.name] = it.decode(data, it.address - address)
        return {it.name: values[it.name] for it in wanted}

    def read_item_raw(self, dxl_id: int, name: str) -> int:
        """Raw value of item ``name``."""
        return self.read_items_raw(dxl_id, [name])[name]

    def read_item(self, dxl_id: int, name: str) -> float:
        """SI value of item ``name`` (rad, rad/s, A, V, degC, s; unitless items as read)."""
        model = self.model_of(dxl_id)
        it = find_item(model, name, dxl_id)
        raw = self.read_item_raw(dxl_id, name)
        _, scale = si_unit(model, it)
        return float(raw) if scale is None else raw * scale

    def limits_for(self, dxl_id: int, item: Item) -> dict[str, int]:
        """Raw values of the items bounding writes of ``item`` now (read from the motor).

        Position limits do not apply in extended position mode (the tables' note), so none
        are returned for a position goal then.
        """
        names = [bound[0] for bound in limit_items(item) if bound is not None]
        if not names:
            return {}
        model = self.model_of(dxl_id)
        if (
            item.unit == "position"
            and "operating_mode" in model.table
            and self.read_item_raw(dxl_id, "operating_mode") in EXTENDED_POSITION_MODES
        ):
            return {}
        return self.read_items_raw(dxl_id, names)

    def check_write(self, dxl_id: int, name: str, raw: int) -> Item:
        """The item, if ``raw`` may be written to it now; else the error (nothing is sent)."""
        model = self.model_of(dxl_id)
        it = find_item(model, name, dxl_id)
        check_writable(model, it, dxl_id)
        check_value(model, it, raw, dxl_id, self.limits_for(dxl_id, it))
        return it

    def write_item_raw(self, dxl_id: int, name: str, raw: int) -> None:
        """Write raw value ``raw`` to item ``name`` after :meth:`check_write`."""
        it = self.check_write(dxl_id, name, raw)
        self.write(dxl_id, it.address, it.encode(raw), it)

    def to_raw(self, dxl_id: int, name: str, value: float) -> int:
        """The raw value nearest to SI ``value`` for item ``name`` (not range-checked)."""
        model = self.model_of(dxl_id)
        it = find_item(model, name, dxl_id)
        _, scale = si_unit(model, it)
        if scale is not None:
            return round(value / scale)
        if value != int(value):
            raise BusArgumentError(f"ID {dxl_id}: {name} takes whole raw values, not {value}")
        return int(value)

    def write_item(self, dxl_id: int, name: str, value: float) -> int:
        """Write SI ``value`` to item ``name``; returns the raw value sent."""
        raw = self.to_raw(dxl_id, name, value)
        self.write_item_raw(dxl_id, name, raw)
        return raw

    # --- common settings ------------------------------------------------------------------
    def torque(self, dxl_id: int, on: bool) -> None:
        """Switch torque on (EEPROM locked) or off."""
        self.write_item_raw(dxl_id, "torque_enable", 1 if on else 0)

    def change_id(self, dxl_id: int, new_id: int) -> None:
        """Give motor ``dxl_id`` the ID ``new_id`` (EEPROM: torque must be off)."""
        model = self.model_of(dxl_id)
        self.write_item_raw(dxl_id, "id", new_id)
        self._models.pop(dxl_id, None)
        self._models[new_id] = model

    def hardware_errors(self, dxl_id: int) -> tuple[str, ...]:
        """Names of the bits set in the motor's Hardware Error Status (empty when healthy)."""
        model = self.model_of(dxl_id)
        return model.hardware_errors(self.read_item_raw(dxl_id, "hardware_error_status"))
