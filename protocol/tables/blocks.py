"""Declarative layouts of the data blocks a bus master reads every cycle.

A :class:`BlockLayout` says where a block starts, how long it is and which fields sit at which
offset, e.g. the PRO-R present block (611, 12 bytes: position int32 @0, velocity int32 @4,
2 undocumented bytes @8, current int16 @10) or the P-series block (574, 10 bytes: current int16
@0, velocity int32 @2, position int32 @6). An *indirect* layout is read from Indirect Data
(PRO-R: 634, 10 bytes) after its ``indirect_targets`` were written once to Indirect Address
``first_indirect`` onwards (:meth:`BlockLayout.indirect_setup`).

Decoding in the 5 ms loop: ``layout.struct.unpack_from(buf, offset)`` gives the raw values in
field order with no per-field work; :meth:`BlockLayout.decode` returns a dict for tools.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import NamedTuple

from protocol.errors import ProtocolError
from protocol.tables.item import UnknownNameError, close_names

_CODES = {
    (1, False): "B",
    (1, True): "b",
    (2, False): "H",
    (2, True): "h",
    (4, False): "I",
    (4, True): "i",
}


class BlockField(NamedTuple):
    """One field of a block: ``(name, offset, size, signed)``; ``name`` is the item's name."""

    name: str
    offset: int
    size: int
    signed: bool


def _format(fields: tuple[BlockField, ...], length: int) -> str:
    """A little-endian struct format with ``x`` pad bytes for gaps (e.g. ``<iixxh``)."""
    out, pos = ["<"], 0
    for f in sorted(fields, key=lambda f: f.offset):
        out.append("x" * (f.offset - pos) + _CODES[(f.size, f.signed)])
        pos = f.offset + f.size
    out.append("x" * (length - pos))
    return "".join(out)


@dataclass(frozen=True)
class BlockLayout:
    """A block of ``length`` bytes read from ``address`` (a Read / Sync Read of one range).

    ``fields`` are in offset order. ``indirect_targets`` is empty for a direct block; for an
    indirect block it lists, per block byte, the control-table address that Indirect Address
    ``first_indirect + k`` must point at, and ``indirect_address`` is the address of that first
    Indirect Address item. ``note`` documents open questions (e.g. the PRO-R 619-620 gap).
    """

    name: str
    address: int
    length: int
    fields: tuple[BlockField, ...]
    indirect_targets: tuple[int, ...] = ()
    first_indirect: int = 0
    indirect_address: int = 0
    note: str = ""

    def __post_init__(self) -> None:
        # Computed once; frozen dataclasses need object.__setattr__ for derived fields.
        object.__setattr__(self, "_struct", struct.Struct(_format(self.fields, self.length)))

    @property
    def indirect(self) -> bool:
        """True if the block is read through Indirect Data."""
        return bool(self.indirect_targets)

    @property
    def struct(self) -> struct.Struct:
        """``struct.Struct`` whose ``unpack_from`` yields the raw field values in field order."""
        return self._struct  # type: ignore[attr-defined,no-any-return]

    def names(self) -> tuple[str, ...]:
        """Field names in offset order."""
        return tuple(f.name for f in self.fields)

    def field(self, name: str) -> BlockField:
        """The field called ``name``; UnknownNameError listing close names otherwise."""
        for f in self.fields:
            if f.name == name:
                return f
        hint = close_names(name, list(self.names()))
        raise UnknownNameError(f"block {self.name}: no field {name!r}{hint}")

    def as_tuples(self) -> list[tuple[str, int, int, bool]]:
        """The layout as plain ``(field name, offset, size, signed)`` tuples."""
        return [tuple(f) for f in self.fields]  # type: ignore[misc]

    def unpack_from(self, data: bytes | bytearray | memoryview, offset: int = 0) -> tuple[int, ...]:
        """Raw field values in field order from ``data[offset:offset+length]``."""
        if offset < 0 or len(data) < offset + self.length:
            raise ProtocolError(
                f"block {self.name}: need {self.length} bytes at offset {offset}, got {len(data)}",
                data=bytes(data),
                offset=offset,
            )
        return self.struct.unpack_from(data, offset)

    def decode(self, data: bytes | bytearray | memoryview, offset: int = 0) -> dict[str, int]:
        """``{field name: raw value}`` (convenience; the hot path uses :attr:`struct`)."""
        return dict(zip(self.names(), self.unpack_from(data, offset), strict=True))

    def encode(self, values: dict[str, int]) -> bytes:
        """The block's bytes for ``{field name: raw value}`` (gap bytes are zero); for emulators."""
        missing = [n for n in self.names() if n not in values]
        if missing:
            raise ProtocolError(f"block {self.name}: missing fields {missing}")
        try:
            return self.struct.pack(*(values[n] for n in self.names()))
        except struct.error as exc:
            raise ProtocolError(f"block {self.name}: value does not fit: {exc}") from exc

    def indirect_setup(self) -> tuple[int, bytes]:
        """``(address, data)`` of the one Write that maps this block through Indirect Address.

        For the PRO-R present block: address 49 (Indirect Address 1) and 20 bytes holding
        611..618, 621, 622 as uint16 little-endian. ProtocolError for a direct block.
        """
        if not self.indirect:
            raise ProtocolError(f"block {self.name} is read directly, not through Indirect Data")
        n = len(self.indirect_targets)
        return self.indirect_address, struct.pack(f"<{n}H", *self.indirect_targets)
