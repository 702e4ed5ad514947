"""The versioned telemetry schema: a fixed little-endian layout built for a robot's counts.

A :class:`TelemetrySchema` resolves the declared fields (:mod:`protocol.telemetry.fields`) for a
number of joints and chains into byte offsets and a numpy structured dtype. Every field is
naturally aligned (its offset a multiple of its element size; zero padding bytes between), so the
runtime's in-place views are aligned arrays. Its
:meth:`~TelemetrySchema.description` is the schema description record a host fetches to check
the version and decode without this code.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from protocol.errors import ConfigError, ProtocolError
from protocol.telemetry.codes import ENUMS
from protocol.telemetry.fields import BODY_FIELDS, HEADER_FIELDS, MAGIC, FieldSpec

SCHEMA_VERSION = 1
"""Bump on any change of the layout or of a code's meaning."""

RECORD_ALIGNMENT = 8
"""Records are padded to a multiple of 8 bytes, so consecutive records stay aligned."""


def _aligned(offset: int, type_: str) -> int:
    """``offset`` rounded up to the element size of ``type_`` (natural alignment)."""
    size = np.dtype(type_).itemsize
    return -(-offset // size) * size


def _structured(fields: tuple[Field, ...], itemsize: int) -> np.dtype:
    """Little-endian structured dtype with the fields at their offsets."""
    return np.dtype(
        {
            "names": [f.name for f in fields],
            "formats": ["<" + f.type if f.count == 1 else f"({f.count},)<{f.type}" for f in fields],
            "offsets": [f.offset for f in fields],
            "itemsize": itemsize,
        }
    )


class SchemaVersionError(ProtocolError):
    """A record or description was written with another schema version than the decoder's."""


class SchemaLayoutError(ProtocolError):
    """A record does not match the decoder's layout (magic, size, joint or chain counts)."""


@dataclass(frozen=True, slots=True)
class Field:
    """One resolved field: ``count`` elements of ``type`` at byte ``offset``."""

    name: str
    type: str
    count: int
    unit: str
    description: str
    offset: int

    @property
    def size(self) -> int:
        """Bytes taken by the field."""
        return np.dtype(self.type).itemsize * self.count


@dataclass(frozen=True)
class TelemetrySchema:
    """The layout for ``joint_count`` joints on ``chain_count`` RS-485 chains."""

    joint_count: int = 20
    chain_count: int = 3
    version: int = SCHEMA_VERSION

    def __post_init__(self) -> None:
        for name in ("joint_count", "chain_count"):
            value = getattr(self, name)
            if not isinstance(value, int) or not 1 <= value <= 252:
                raise ConfigError(
                    f"telemetry schema: {name} must be an int in 1..252, got {value!r}"
                )
        if self.version != SCHEMA_VERSION:
            raise SchemaVersionError(
                f"telemetry schema version {self.version} is not supported: "
                f"this code implements version {SCHEMA_VERSION}"
            )

    @cached_property
    def fields(self) -> tuple[Field, ...]:
        """Header then body fields, with resolved counts and naturally aligned offsets."""
        return _resolve_all(HEADER_FIELDS + BODY_FIELDS, self.joint_count, self.chain_count)

    @cached_property
    def dtype(self) -> np.dtype:
        """Little-endian structured dtype of one record (zero padding between fields)."""
        return _structured(self.fields, self.record_size)

    @cached_property
    def record_size(self) -> int:
        """Bytes per record, a multiple of :data:`RECORD_ALIGNMENT`."""
        last = self.fields[-1]
        return -(-(last.offset + last.size) // RECORD_ALIGNMENT) * RECORD_ALIGNMENT

    def field(self, name: str) -> Field:
        """The field called ``name``; :class:`ConfigError` naming it if there is none."""
        for f in self.fields:
            if f.name == name:
                return f
        raise ConfigError(f"telemetry schema: no field {name!r}")

    def description(self) -> dict[str, object]:
        """The schema description record: version, counts, size, fields, enumerations."""
        return {
            "schema": "strider.telemetry",
            "schema_version": self.version,
            "byte_order": "little",
            "alignment": "natural: each field at a multiple of its element size, zero padding",
            "joint_count": self.joint_count,
            "chain_count": self.chain_count,
            "record_size": self.record_size,
            "magic": MAGIC,
            "fields": [
                {
                    "name": f.name,
                    "type": f.type,
                    "count": f.count,
                    "offset": f.offset,
                    "unit": f.unit,
                    "description": f.description,
                }
                for f in self.fields
            ],
            "enums": {field: {m.name: int(m) for m in enum} for field, enum in ENUMS.items()},
        }

    def description_bytes(self) -> bytes:
        """:meth:`description` as UTF-8 JSON (what is published for hosts)."""
        return json.dumps(self.description(), separators=(",", ":")).encode()

    @classmethod
    def from_description(cls, description: dict[str, object] | bytes) -> TelemetrySchema:
        """Rebuild the schema a description record describes, refusing another version."""
        if isinstance(description, (bytes, bytearray, memoryview)):
            try:
                description = json.loads(bytes(description))
            except (UnicodeDecodeError, json.JSONDecodeError) as exc:
                raise ConfigError(f"telemetry schema description: not JSON ({exc})") from exc
        if not isinstance(description, dict):
            raise ConfigError("telemetry schema description: expected a JSON object")
        version = description.get("schema_version")
        if version != SCHEMA_VERSION:
            raise SchemaVersionError(
                f"telemetry schema version mismatch: description has version {version}, "
                f"this decoder implements version {SCHEMA_VERSION}"
            )
        try:
            schema = cls(int(description["joint_count"]), int(description["chain_count"]))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(
                f"telemetry schema description: bad or missing count ({exc})"
            ) from exc
        if description.get("record_size") != schema.record_size:
            raise SchemaLayoutError(
                f"telemetry schema description: record_size {description.get('record_size')} "
                f"differs from the {schema.record_size} bytes version {SCHEMA_VERSION} gives"
            )
        return schema


def _resolve_all(
    specs: tuple[FieldSpec, ...], joint_count: int, chain_count: int
) -> tuple[Field, ...]:
    """Counts substituted, each field at the next offset aligned to its element size."""
    out = []
    offset = 0
    for name, type_, count, unit, description in specs:
        if count == "joints":
            count = joint_count
        elif count == "chains":
            count = chain_count
        if not isinstance(count, int) or count < 1:
            raise ConfigError(f"telemetry fields: {name}: bad count {count!r}")
        offset = _aligned(offset, type_)
        field = Field(name, type_, count, unit, description, offset)
        out.append(field)
        offset += field.size
    return tuple(out)


_HEADER = _resolve_all(HEADER_FIELDS, 1, 1)
HEADER_DTYPE = _structured(_HEADER, _HEADER[-1].offset + _HEADER[-1].size)
"""The header alone: enough to read version, size and counts before knowing the layout."""
