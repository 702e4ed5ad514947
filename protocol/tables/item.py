"""One control-table item and the table of items of one model.

An :class:`Item` is pure data (address, size, access, area, initial value, range, signedness,
unit name) plus the little-endian byte codec of its raw value. Raw values are the integers on
the wire; their SI meaning comes from the model (:meth:`protocol.tables.Model.to_si`).

Unknown facts stay visible: ``initial is None`` means the sources give no initial value;
``assumed_initial`` (with ``assumption``) is a documented stand-in for the emulator, never a
fact; ``uncertain`` names the fields the sources disagree on or leave open.
"""

from __future__ import annotations

import difflib
import struct
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from protocol.errors import ProtocolError

#: Little-endian struct per (size, signed); shared so encode/decode allocate no Struct.
_STRUCTS: Mapping[tuple[int, bool], struct.Struct] = {
    (size, signed): struct.Struct("<" + (code.lower() if signed else code))
    for size, code in ((1, "B"), (2, "H"), (4, "I"))
    for signed in (False, True)
}


class UnknownNameError(ProtocolError, LookupError):
    """A model or item name (or model number) that the tables do not define."""


def close_names(name: str, candidates: list[str]) -> str:
    """A ``"; did you mean a, b?"`` suffix listing up to three close candidates, or ``""``."""
    close = difflib.get_close_matches(name, candidates, n=3, cutoff=0.6)
    return f"; did you mean {', '.join(close)}?" if close else ""


@dataclass(frozen=True)
class Item:
    """One control-table item, e.g. ``goal_torque`` at address 604, 2 bytes, signed.

    Attributes: ``address`` (byte address), ``size`` (1, 2 or 4 bytes), ``access`` ("R" or
    "RW"), ``area`` ("EEPROM": writable only with torque off; or "RAM"), ``initial`` (raw
    initial value, ``None`` if unknown), ``min``/``max`` (the static raw range; a write outside
    is a Data Range Error), ``signed`` (two's complement), ``unit`` (unit name, resolved to an SI
    scale by the model), ``values`` (the only allowed raw values, if the table lists them),
    ``limit_min``/``limit_max`` (name of the item that bounds writes dynamically, with a
    leading ``-`` for a negated bound, e.g. ``"-torque_limit"``; a write outside is a Data
    Limit Error), ``assumed_initial``/``assumption`` (documented stand-in when ``initial`` is
    unknown), ``uncertain`` (names of fields the sources leave open), ``note`` (free text).
    """

    name: str
    address: int
    size: int
    access: str
    area: str
    initial: int | None
    min: int
    max: int
    signed: bool
    unit: str
    values: tuple[int, ...] | None = None
    limit_min: str | None = None
    limit_max: str | None = None
    assumed_initial: int | None = None
    assumption: str = ""
    uncertain: tuple[str, ...] = ()
    note: str = ""

    @property
    def end(self) -> int:
        """First address after this item (``address + size``)."""
        return self.address + self.size

    @property
    def writable(self) -> bool:
        """True for RW items (EEPROM items only while Torque Enable is 0)."""
        return self.access == "RW"

    @property
    def eeprom(self) -> bool:
        """True if the item is in the EEPROM area (locked while torque is on)."""
        return self.area == "EEPROM"

    def can_write(self, torque_enabled: bool) -> bool:
        """True if a Write is allowed now: RW, and for EEPROM items only with torque off.

        (Otherwise a motor answers Access Error.)
        """
        return self.writable and not (self.eeprom and torque_enabled)

    @property
    def struct(self) -> struct.Struct:
        """The little-endian ``struct.Struct`` of the raw value (``<b``, ``<H``, ``<i``...)."""
        return _STRUCTS[(self.size, self.signed)]

    def initial_value(self) -> int | None:
        """The initial raw value if known, else the documented assumption, else ``None``."""
        return self.initial if self.initial is not None else self.assumed_initial

    def in_range(self, raw: int) -> bool:
        """True if ``raw`` is inside the static range (and among ``values`` if listed)."""
        if self.values is not None and raw not in self.values:
            return False
        return self.min <= raw <= self.max

    def encode(self, raw: int) -> bytes:
        """The ``size`` little-endian bytes of ``raw``; ProtocolError if it does not fit."""
        try:
            return self.struct.pack(raw)
        except struct.error as exc:
            raise ProtocolError(f"item {self.name}: raw value {raw} does not fit: {exc}") from exc

    def pack_into(self, buffer: bytearray | memoryview, offset: int, raw: int) -> None:
        """Write ``raw`` into ``buffer`` at ``offset`` without allocating (hot path)."""
        try:
            self.struct.pack_into(buffer, offset, raw)
        except struct.error as exc:
            raise ProtocolError(
                f"item {self.name}: raw value {raw} does not fit: {exc}", offset=offset
            ) from exc

    def decode(self, data: bytes | bytearray | memoryview, offset: int = 0) -> int:
        """The raw value stored in ``data[offset:offset + size]`` (little-endian)."""
        if offset < 0 or len(data) < offset + self.size:
            raise ProtocolError(
                f"item {self.name}: need {self.size} bytes at offset {offset}, "
                f"got {len(data)} bytes",
                data=bytes(data),
                offset=offset,
            )
        return int(self.struct.unpack_from(data, offset)[0])


@dataclass(frozen=True)
class ControlTable:
    """The items of one model, by name and by byte address.

    ``size`` is the number of addresses of the table (addresses ``0 .. size-1``); addresses
    that no item covers (e.g. PRO-R 619-620) are undefined.
    """

    items: tuple[Item, ...]
    size: int
    _by_name: Mapping[str, Item] = field(repr=False, compare=False)
    _by_byte: tuple[Item | None, ...] = field(repr=False, compare=False)

    @classmethod
    def build(cls, items: list[Item], size: int) -> ControlTable:
        """A table from already validated, non-overlapping items inside ``0 .. size-1``."""
        ordered = tuple(sorted(items, key=lambda it: it.address))
        by_byte: list[Item | None] = [None] * size
        for it in ordered:
            by_byte[it.address : it.end] = [it] * it.size
        return cls(ordered, size, {it.name: it for it in ordered}, tuple(by_byte))

    def __iter__(self) -> Iterator[Item]:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def names(self) -> list[str]:
        """All item names in address order."""
        return [it.name for it in self.items]

    def item(self, name: str) -> Item:
        """The item called ``name``; UnknownNameError listing close names otherwise."""
        try:
            return self._by_name[name]
        except KeyError:
            hint = close_names(name, list(self._by_name))
            raise UnknownNameError(f"no control-table item {name!r}{hint}") from None

    def item_at(self, address: int) -> Item | None:
        """The item that contains byte ``address``, or ``None`` for an undefined byte."""
        if 0 <= address < self.size:
            return self._by_byte[address]
        return None

    def is_defined(self, address: int, length: int = 1) -> bool:
        """True if every byte of ``address .. address+length-1`` belongs to some item."""
        return length > 0 and all(
            self.item_at(a) is not None for a in range(address, address + length)
        )
