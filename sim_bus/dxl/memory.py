"""The control-table memory of one emulated motor, and the device's read/write rules.

The memory is a ``bytearray`` of the model's table size, laid out by ``protocol.tables`` data.
Initial values come from the table (``initial``, else the documented ``assumed_initial``);
items whose initial value no source gives are filled so that the emulator runs: limit items
(``*_limit``, e.g. PRO-R Acceleration Limit) with their range maximum (no limit), Firmware
Version with the configured byte, everything else with 0 (present values are written by the
motor model before every read, Goal Position is set to Present Position at boot).

Rules (dynamixel.md 1.6, 1.7, 3.1), checked for a whole Write before any byte is stored:

1. Access Error (7): a byte past the table, an undefined byte, a read-only item, or an EEPROM
   item while Torque Enable is 1;
2. Data Length Error (5): an item only partly covered by the write (2 bytes of a 4-byte item);
3. Data Range Error (4): a value outside the item's static range or list of values;
4. Data Limit Error (6): a value outside its limit item (Goal Torque vs Torque Limit, Goal
   Position vs the position limits, which apply in position mode 3 only).

Indirect Data n reads and writes the byte at the address held in Indirect Address n (one level;
the rules above apply to the target item). Reads: past the table is an Access Error; undefined
bytes read as zeros or give an Access Error (``DeviceConfig.undefined_read``).

Hot path: a Write of exactly one whole item that is not Indirect Data (a Sync Write of goals)
is checked by :meth:`ControlMemory.check_item_write` with the same rules and results as
:meth:`ControlMemory.plan_write`, from facts about the item computed once (:class:`Slot`).
"""

from __future__ import annotations

from protocol.dxl import ErrorNumber
from protocol.tables import Item, Model
from sim_bus.dxl.config import UndefinedRead

OK = 0


class Slot:
    """What the write rules need of one whole item, computed once (the write fast path)."""

    __slots__ = (
        "address",
        "goal_position",
        "high",
        "item",
        "limit_high",
        "limit_low",
        "low",
        "name",
        "pack",
        "ram",
        "size",
        "unpack",
        "values",
        "writable",
    )

    def __init__(self, item: Item, codec: dict[str, tuple]) -> None:
        self.item, self.name, self.size, self.address = item, item.name, item.size, item.address
        self.unpack, self.pack = item.struct.unpack_from, item.struct.pack_into
        self.values = frozenset(item.values) if item.values is not None else None
        self.low, self.high = item.min, item.max
        self.ram, self.writable = not item.eeprom, item.writable
        self.limit_low = self._limit(item.limit_min, codec)
        self.limit_high = self._limit(item.limit_max, codec)
        self.goal_position = item.name == "goal_position"

    def _limit(self, ref: str | None, codec: dict[str, tuple]) -> tuple | None:
        """``(name, negated, unpack_from, address)`` of a limit reference like ``-torque_limit``."""
        if ref is None:
            return None
        name = ref.lstrip("-")
        unpack, _, address = codec[name]
        return (name, ref.startswith("-"), unpack, address)


def initial_image(model: Model, firmware: int) -> bytearray:
    """The table's bytes after a factory reset (see the module docstring for the fills)."""
    image = bytearray(model.table.size)
    for item in model.table:
        value = item.initial_value()
        if value is None:
            if item.name.endswith("_limit"):
                value = item.max
            elif item.name == "firmware_version":
                value = firmware
            else:
                value = 0
        item.pack_into(image, item.address, value)
    return image


class _Layout:
    """What every memory of one model shares (facts of its table), computed once."""

    def __init__(self, model: Model) -> None:
        size = model.table.size
        self.defined = bytes(0 if model.table.item_at(a) is None else 1 for a in range(size))
        data_items = [it for it in model.table if it.name.startswith("indirect_data_")]
        addr_items = [it for it in model.table if it.name.startswith("indirect_address_")]
        self.ind_start = min((it.address for it in data_items), default=0)
        self.ind_end = self.ind_start + len(data_items)
        self.ind_addr_start = min((it.address for it in addr_items), default=0)
        self.codec = {
            it.name: (it.struct.unpack_from, it.struct.pack_into, it.address) for it in model.table
        }
        self.slots = {
            it.address: Slot(it, self.codec)
            for it in model.table
            if not self.ind_start <= it.address < self.ind_end
        }
        self.images: dict[int, bytes] = {}  # factory image by firmware byte

    def image(self, model: Model, firmware: int) -> bytes:
        image = self.images.get(firmware)
        if image is None:
            image = self.images[firmware] = bytes(initial_image(model, firmware))
        return image


_LAYOUTS: dict[int, tuple[Model, _Layout]] = {}


def _layout_of(model: Model) -> _Layout:
    known = _LAYOUTS.get(id(model))
    if known is None or known[0] is not model:
        known = _LAYOUTS[id(model)] = (model, _Layout(model))
    return known[1]


class ControlMemory:
    """Table bytes plus the checks a real motor applies (see the module docstring)."""

    def __init__(self, model: Model, *, firmware: int, undefined_read: UndefinedRead) -> None:
        layout = _layout_of(model)
        self.model = model
        self.size = model.table.size
        self.undefined_zeros = undefined_read == "zeros"
        self.factory = bytearray(layout.image(model, firmware))
        self.data = bytearray(self.factory)
        #: Bumped by every stored write; the motor model re-reads its parameters when it moves.
        self.version = 0
        self._defined = layout.defined
        self._ind_start, self._ind_end = layout.ind_start, layout.ind_end
        self._ind_addr_start = layout.ind_addr_start
        # name -> (unpack_from, pack_into, address): get/set without Item lookups (hot path).
        self._codec = layout.codec
        #: Address -> Slot of every whole item a Write may address directly (not Indirect
        #: Data); shared by the model's memories (do not modify it).
        self.slots = layout.slots

    def item(self, name: str) -> Item:
        """The model's item called ``name``."""
        return self.model.item(name)

    def get(self, name: str) -> int:
        """Raw value of item ``name`` (KeyError for a name the model does not have)."""
        unpack, _, address = self._codec[name]
        return int(unpack(self.data, address)[0])

    def set(self, name: str, value: int) -> None:
        """Store a raw value without any rule (the device itself, or a test, does this)."""
        self.model.item(name).pack_into(self.data, self._codec[name][2], value)
        self.version += 1

    def byte_address(self, name: str) -> int | None:
        """The address of item ``name`` if it is one unsigned byte (read as ``data[address]``)."""
        item = self.model.item(name)
        return item.address if item.size == 1 and not item.signed else None

    def has(self, name: str) -> bool:
        """Whether the model's table has item ``name``."""
        return name in self.model.table

    def reset(self, area: str, keep: frozenset[str] = frozenset()) -> None:
        """Restore the factory values of every item in ``area`` ("RAM"/"EEPROM") but ``keep``."""
        for item in self.model.table:
            if item.area == area and item.name not in keep:
                self.data[item.address : item.end] = self.factory[item.address : item.end]
        self.version += 1

    def _target(self, address: int) -> int:
        """The address a byte access really touches (Indirect Data -> its Indirect Address)."""
        if self._ind_start <= address < self._ind_end:
            at = self._ind_addr_start + 2 * (address - self._ind_start)
            return self.data[at] | self.data[at + 1] << 8
        return address

    def read(self, address: int, length: int) -> tuple[int, bytes]:
        """``(error number, data)`` of a Read; data is empty on error."""
        end = address + length
        if address < 0 or length < 1 or end > self.size:
            return ErrorNumber.ACCESS, b""
        if end <= self._ind_start or address >= self._ind_end:
            # Undefined bytes are never written, so they hold 0 already.
            if self.undefined_zeros or self._defined.find(0, address, end) < 0:
                return OK, bytes(self.data[address:end])
            return ErrorNumber.ACCESS, b""
        out = bytearray(length)
        for i in range(length):
            at = self._target(address + i)
            if 0 <= at < self.size and self._defined[at]:
                out[i] = self.data[at]
            elif not self.undefined_zeros:
                return ErrorNumber.ACCESS, b""
        return OK, bytes(out)

    def plan_write(
        self, address: int, data: bytes, *, torque_on: bool, position_limited: bool
    ) -> tuple[int, list[tuple[Item, int]]]:
        """``(error number, [(item, new raw value)...])`` of a Write, nothing stored yet."""
        if address < 0 or address + len(data) > self.size or not data:
            return ErrorNumber.ACCESS, []
        staged: dict[str, tuple[Item, bytearray, int]] = {}
        for i, byte in enumerate(data):
            at = self._target(address + i)
            item = self.model.table.item_at(at)
            if item is None or not item.can_write(torque_on):
                return ErrorNumber.ACCESS, []
            _, buf, mask = staged.get(item.name) or (
                item,
                bytearray(self.data[item.address : item.end]),
                0,
            )
            buf[at - item.address] = byte
            staged[item.name] = (item, buf, mask | 1 << (at - item.address))
        if any(mask != (1 << item.size) - 1 for item, _, mask in staged.values()):
            return ErrorNumber.DATA_LENGTH, []
        values = {name: item.decode(buf) for name, (item, buf, _) in staged.items()}
        plan = [(item, values[name]) for name, (item, _, _) in staged.items()]
        if any(not item.in_range(value) for item, value in plan):
            return ErrorNumber.DATA_RANGE, []
        for item, value in plan:
            if item.name == "goal_position" and not position_limited:
                continue
            low = self._bound(item.limit_min, values, item.min)
            high = self._bound(item.limit_max, values, item.max)
            if not low <= value <= high:
                return ErrorNumber.DATA_LIMIT, []
        return OK, plan

    def check_item_write(
        self, slot: Slot, data: bytes, *, torque_on: bool, position_limited: bool
    ) -> tuple[int, int]:
        """``(error number, new raw value)`` of a Write of exactly the whole item of ``slot``:
        :meth:`plan_write`'s checks in its order, for that one item (nothing stored)."""
        if not slot.writable or (torque_on and not slot.ram):
            return ErrorNumber.ACCESS, 0
        value = slot.unpack(data, 0)[0]
        allowed = slot.values
        if (allowed is not None and value not in allowed) or not slot.low <= value <= slot.high:
            return ErrorNumber.DATA_RANGE, 0
        if slot.goal_position and not position_limited:
            return OK, value
        low, high = slot.low, slot.high
        limit = slot.limit_low  # (name, negated, unpack_from, address) of the bounding item
        if limit is not None:
            bound = value if limit[0] == slot.name else limit[2](self.data, limit[3])[0]
            low = -bound if limit[1] else bound
        limit = slot.limit_high
        if limit is not None:
            bound = value if limit[0] == slot.name else limit[2](self.data, limit[3])[0]
            high = -bound if limit[1] else bound
        if not low <= value <= high:
            return ErrorNumber.DATA_LIMIT, 0
        return OK, value

    def _bound(self, ref: str | None, pending: dict[str, int], default: int) -> int:
        """Value of a limit reference like ``"-torque_limit"`` (pending writes count)."""
        if ref is None:
            return default
        name = ref.lstrip("-")
        value = pending.get(name)
        if value is None:
            value = self.get(name)
        return -value if ref.startswith("-") else value

    def commit(self, plan: list[tuple[Item, int]]) -> None:
        """Store the values of a checked plan."""
        for item, value in plan:
            item.pack_into(self.data, item.address, value)
        self.version += 1
