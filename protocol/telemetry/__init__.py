"""The versioned telemetry schema: layout as data, in-place encoding, checked decoding.

``TelemetrySchema(joint_count, chain_count)`` resolves the layout; ``TelemetryRecord`` is the
preallocated record the runtime writes in place; ``decode`` / ``check`` are for hosts;
``json_schemas`` exports one JSON schema per message type.
"""

from protocol.telemetry.codec import TelemetryRecord, check, decode, decode_array, peek_header
from protocol.telemetry.codes import (
    NO_BIT,
    NO_MOTOR,
    CommandMode,
    RuntimeState,
    SafetyAction,
    SafetyEvent,
    SupportPhase,
    TimeBase,
)
from protocol.telemetry.json_schema import json_schemas, to_json_object
from protocol.telemetry.schema import (
    SCHEMA_VERSION,
    Field,
    SchemaLayoutError,
    SchemaVersionError,
    TelemetrySchema,
)

__all__ = [
    "NO_BIT",
    "NO_MOTOR",
    "SCHEMA_VERSION",
    "CommandMode",
    "Field",
    "RuntimeState",
    "SafetyAction",
    "SafetyEvent",
    "SchemaLayoutError",
    "SchemaVersionError",
    "SupportPhase",
    "TelemetryRecord",
    "TelemetrySchema",
    "TimeBase",
    "check",
    "decode",
    "decode_array",
    "json_schemas",
    "peek_header",
    "to_json_object",
]
