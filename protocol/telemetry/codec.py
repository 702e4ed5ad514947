"""Encode telemetry records in place, and decode them on the host.

Encoding is in place and allocation-free: a :class:`TelemetryRecord` owns one ``bytearray`` of
``schema.record_size`` bytes and one numpy view per field over it, made once. The runtime writes
``record.views["joint_position_rad"][:] = q`` (or ``np.copyto``) and ``record.views["cycle"][0] =
n`` each cycle and hands ``record.buffer`` on; nothing is packed or copied on the way.

Decoding checks magic, version, size and counts first, so a host never misreads a record of
another layout.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from protocol.errors import ConfigError
from protocol.telemetry.codes import TimeBase
from protocol.telemetry.fields import MAGIC
from protocol.telemetry.schema import (
    HEADER_DTYPE,
    SchemaLayoutError,
    SchemaVersionError,
    TelemetrySchema,
)

Value = int | float | np.ndarray


class TelemetryRecord:
    """One preallocated record with writable per-field views.

    Attributes:
        schema: the layout.
        buffer: the record bytes (``schema.record_size``), written in place.
        views: field name -> numpy view into ``buffer``; shape ``(count,)`` (``(1,)`` for scalars).
    """

    def __init__(self, schema: TelemetrySchema, time_base: TimeBase = TimeBase.SIM) -> None:
        self.schema = schema
        self.buffer = bytearray(schema.record_size)
        self._array = np.frombuffer(self.buffer, dtype=schema.dtype, count=1)
        self.views: dict[str, np.ndarray] = {}
        for f in schema.fields:
            view = self._array[f.name]
            self.views[f.name] = view if f.count == 1 else view[0]
        self.views["magic"][0] = MAGIC
        self.views["schema_version"][0] = schema.version
        self.views["record_size"][0] = schema.record_size
        self.views["joint_count"][0] = schema.joint_count
        self.views["chain_count"][0] = schema.chain_count
        self.views["time_base"][0] = int(time_base)

    def set(self, name: str, value: object) -> None:
        """Write one field (a number or a sequence of ``count`` numbers); not for the hot path."""
        view = self.views.get(name)
        if view is None:
            raise ConfigError(f"telemetry record: no field {name!r}")
        view[...] = value

    def load(self, values: Mapping[str, object]) -> None:
        """Write every field of ``values`` (as :meth:`set`); header fields keep their values."""
        for name, value in values.items():
            if name not in _HEADER_CONSTANTS:
                self.set(name, value)


_HEADER_CONSTANTS = frozenset(
    ("magic", "schema_version", "record_size", "joint_count", "chain_count")
)


def peek_header(data: bytes | bytearray | memoryview) -> dict[str, int]:
    """The header fields of a record of any layout; :class:`SchemaLayoutError` if too short."""
    if len(data) < HEADER_DTYPE.itemsize:
        raise SchemaLayoutError(
            f"telemetry record of {len(data)} bytes is shorter than the "
            f"{HEADER_DTYPE.itemsize}-byte header",
            data=bytes(data),
        )
    header = np.frombuffer(data, dtype=HEADER_DTYPE, count=1)[0]
    return {name: int(header[name]) for name in HEADER_DTYPE.names or ()}


def check(schema: TelemetrySchema, data: bytes | bytearray | memoryview) -> None:
    """Raise unless ``data`` is one record of exactly ``schema``'s version and layout."""
    header = peek_header(data)
    if header["magic"] != MAGIC:
        raise SchemaLayoutError(
            f"telemetry record: bad magic 0x{header['magic']:08x} at byte 0 "
            f"(expected 0x{MAGIC:08x}, 'STRT')",
            data=bytes(data[:8]),
            offset=0,
        )
    if header["schema_version"] != schema.version:
        raise SchemaVersionError(
            f"telemetry schema version mismatch: record has version {header['schema_version']}, "
            f"decoder expects version {schema.version}"
        )
    expected = (schema.record_size, schema.joint_count, schema.chain_count)
    got = (header["record_size"], header["joint_count"], header["chain_count"])
    if got != expected or len(data) != schema.record_size:
        raise SchemaLayoutError(
            f"telemetry record layout mismatch: record says size {got[0]} B, {got[1]} joints, "
            f"{got[2]} chains ({len(data)} B received); decoder expects size {expected[0]} B, "
            f"{expected[1]} joints, {expected[2]} chains"
        )


def decode_array(schema: TelemetrySchema, data: bytes | bytearray | memoryview) -> np.ndarray:
    """The checked record as a structured array of shape ``(1,)`` (a copy, safe to keep)."""
    check(schema, data)
    return np.frombuffer(bytes(data), dtype=schema.dtype, count=1).copy()


def decode(schema: TelemetrySchema, data: bytes | bytearray | memoryview) -> dict[str, Value]:
    """The checked record as ``{field: value}``: Python numbers for scalars, arrays otherwise."""
    record = decode_array(schema, data)[0]
    out: dict[str, Value] = {}
    for f in schema.fields:
        value = record[f.name]
        out[f.name] = value.copy() if f.count > 1 else value.item()
    return out
