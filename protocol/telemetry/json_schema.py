"""JSON-schema export of the telemetry message types, and records as plain JSON values.

Two message types: ``strider.Telemetry`` (one decoded record, a JSON object of numbers and
arrays of numbers) and ``strider.TelemetrySchema`` (the schema description record). A host
recorder registers these schemas (MCAP ``jsonschema`` encoding) and writes messages made by
:func:`to_json_object`.
"""

from __future__ import annotations

import math

import numpy as np

from protocol.telemetry.codec import Value
from protocol.telemetry.schema import TelemetrySchema

TELEMETRY_MESSAGE = "strider.Telemetry"
SCHEMA_MESSAGE = "strider.TelemetrySchema"


def _number_schema(type_: str) -> dict[str, object]:
    if type_.startswith("f"):
        # NaN and inf are written as null: JSON has no such numbers.
        return {"type": ["number", "null"]}
    bits = int(type_[1:]) * 8
    if type_.startswith("u"):
        return {"type": "integer", "minimum": 0, "maximum": 2**bits - 1}
    return {"type": "integer", "minimum": -(2 ** (bits - 1)), "maximum": 2 ** (bits - 1) - 1}


def telemetry_json_schema(schema: TelemetrySchema) -> dict[str, object]:
    """JSON schema of one decoded record (``strider.Telemetry``), units in the descriptions."""
    properties: dict[str, object] = {}
    for f in schema.fields:
        item = _number_schema(f.type)
        text = f"{f.description} [{f.unit}]" if f.unit else f.description
        if f.count == 1:
            properties[f.name] = {**item, "description": text}
        else:
            properties[f.name] = {
                "type": "array",
                "items": item,
                "minItems": f.count,
                "maxItems": f.count,
                "description": text,
            }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": TELEMETRY_MESSAGE,
        "description": f"Strider telemetry record, schema version {schema.version}, "
        f"{schema.joint_count} joints, {schema.chain_count} chains",
        "type": "object",
        "properties": properties,
        "required": [f.name for f in schema.fields],
        "additionalProperties": False,
    }


def description_json_schema() -> dict[str, object]:
    """JSON schema of the schema description record (``strider.TelemetrySchema``)."""
    field = {
        "type": "object",
        "properties": {
            "name": {"type": "string"},
            "type": {"type": "string"},
            "count": {"type": "integer", "minimum": 1},
            "offset": {"type": "integer"},
            "unit": {"type": "string"},
            "description": {"type": "string"},
        },
        "required": ["name", "type", "count", "offset", "unit", "description"],
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": SCHEMA_MESSAGE,
        "type": "object",
        "properties": {
            "schema": {"const": "strider.telemetry"},
            "schema_version": {"type": "integer"},
            "byte_order": {"const": "little"},
            "joint_count": {"type": "integer"},
            "chain_count": {"type": "integer"},
            "record_size": {"type": "integer"},
            "magic": {"type": "integer"},
            "fields": {"type": "array", "items": field},
            "enums": {"type": "object"},
        },
        "required": [
            "schema",
            "schema_version",
            "joint_count",
            "chain_count",
            "record_size",
            "fields",
        ],
    }


def json_schemas(schema: TelemetrySchema) -> dict[str, dict[str, object]]:
    """Message type name -> its JSON schema."""
    return {
        TELEMETRY_MESSAGE: telemetry_json_schema(schema),
        SCHEMA_MESSAGE: description_json_schema(),
    }


def to_json_object(decoded: dict[str, Value]) -> dict[str, object]:
    """A decoded record as plain JSON values (lists, ints, floats; non-finite floats as None)."""
    out: dict[str, object] = {}
    for name, value in decoded.items():
        if isinstance(value, np.ndarray):
            out[name] = [_finite_or_none(v) for v in value.tolist()]
        else:
            out[name] = _finite_or_none(value)
    return out


def _finite_or_none(value: int | float) -> int | float | None:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
