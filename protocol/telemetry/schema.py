"""The versioned telemetry schema: a fixed little-endian layout built for a robot's counts.

A :class:`TelemetrySchema` resolves the declared fields (:mod:`protocol.telemetry.fields`) for a
number of joints and chains into byte offsets and a packed numpy structured dtype. Its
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

HEADER_DTYPE = np.dtype([(n, "<" + t) for n, t, _, _, _ in HEADER_FIELDS])
"""The header alone: enough to read version, size and counts before knowing the layout."""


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
        """Header then body fields, with resolved counts and offsets."""
        out = []
        offset = 0
        for spec in HEADER_FIELDS + BODY_FIELDS:
            field = self._resolve(spec, offset)
            out.append(field)
            offset += field.size
        return tuple(out)

    @cached_property
    def dtype(self) -> np.dtype:
        """Packed little-endian structured dtype of one record."""
        parts = []
        for f in self.fields:
            parts.append(
                (f.name, "<" + f.type) if f.count == 1 else (f.name, "<" + f.type, (f.count,))
            )
        dtype = np.dtype(parts)
        assert dtype.itemsize == self.record_size  # packed: no padding between fields
        return dtype

    @cached_property
    def record_size(self) -> int:
        """Bytes per record."""
        last = self.fields[-1]
        return last.offset + last.size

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

    def _resolve(self, spec: FieldSpec, offset: int) -> Field:
        name, type_, count, unit, description = spec
        if count == "joints":
            count = self.joint_count
        elif count == "chains":
            count = self.chain_count
        if not isinstance(count, int) or count < 1:
            raise ConfigError(f"telemetry fields: {name}: bad count {count!r}")
        return Field(name, type_, count, unit, description, offset)
