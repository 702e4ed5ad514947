"""Telemetry records as JSON messages (the ``strider.Telemetry`` JSON schema), fast.

The recorder writes every record as JSON so that Foxglove and PlotJuggler show named fields.
``to_json_object(decode(...))`` does that at ~110 us a record; :class:`RecordJsonEncoder`
gives the same bytes at about half the cost: one precompiled ``struct`` format for the whole
layout (padding bytes skipped), then one pass over the fields. Non-finite floats become
``null`` as in :func:`protocol.telemetry.to_json_object`.
"""

from __future__ import annotations

import json
import math
import struct

from protocol.telemetry import TelemetrySchema, check

_STRUCT_CODES = {"u1": "B", "u2": "H", "u4": "I", "u8": "Q", "i1": "b", "i2": "h", "i4": "i",
                 "i8": "q", "f4": "f", "f8": "d"}  # fmt: skip


def layout_struct(schema: TelemetrySchema) -> struct.Struct:
    """A little-endian ``struct`` unpacking every field of a record, padding skipped."""
    parts = ["<"]
    position = 0
    for f in schema.fields:
        parts.append("x" * (f.offset - position) + f"{f.count}{_STRUCT_CODES[f.type]}")
        position = f.offset + f.size
    parts.append("x" * (schema.record_size - position))
    return struct.Struct("".join(parts))


class RecordJsonEncoder:
    """Checked record bytes -> compact UTF-8 JSON of ``{field: number | [numbers]}``."""

    def __init__(self, schema: TelemetrySchema) -> None:
        self.schema = schema
        self._struct = layout_struct(schema)
        plan = []
        index = 0
        for f in schema.fields:
            plan.append((f.name, index, f.count, f.type.startswith("f")))
            index += f.count
        self._plan = tuple(plan)

    def values(self, data: bytes | bytearray | memoryview) -> dict[str, object]:
        """The record as plain JSON values (checked against the schema first)."""
        check(self.schema, data)
        flat = self._struct.unpack(data)
        finite = math.isfinite
        out: dict[str, object] = {}
        for name, index, count, is_float in self._plan:
            if count == 1:
                value = flat[index]
                out[name] = value if not is_float or finite(value) else None
            elif is_float:
                out[name] = [x if finite(x) else None for x in flat[index : index + count]]
            else:
                out[name] = list(flat[index : index + count])
        return out

    def encode(self, data: bytes | bytearray | memoryview) -> bytes:
        """The record as compact JSON bytes."""
        return json.dumps(self.values(data), separators=(",", ":")).encode()
