"""The recorder's JSON messages equal protocol's to_json_object of the decoded record."""

from __future__ import annotations

import json
import math

import pytest
from host_fakes import walk_records

from host.json_records import RecordJsonEncoder, layout_struct
from protocol.errors import ProtocolError
from protocol.telemetry import (
    TelemetryRecord,
    TelemetrySchema,
    decode,
    json_schemas,
    to_json_object,
)
from protocol.telemetry.json_schema import TELEMETRY_MESSAGE


@pytest.mark.parametrize("counts", [(20, 3), (6, 1), (13, 5)])
def test_layout_struct_covers_the_record(counts: tuple[int, int]) -> None:
    schema = TelemetrySchema(*counts)
    assert layout_struct(schema).size == schema.record_size


def test_encoding_equals_to_json_object_including_non_finite_values() -> None:
    schema = TelemetrySchema()
    encoder = RecordJsonEncoder(schema)
    record = TelemetryRecord(schema)
    record.views["joint_position_rad"][3] = math.nan
    record.views["dcm_in_world_m"][1] = math.inf
    record.views["plan_remaining_step_time_s"][0] = -math.inf
    for data in [bytes(record.buffer), *walk_records(50)]:
        expected = to_json_object(decode(schema, data))
        assert encoder.values(data) == expected
        assert json.loads(encoder.encode(data)) == expected
    values = encoder.values(bytes(record.buffer))
    assert values["joint_position_rad"][3] is None and values["dcm_in_world_m"][1] is None


def test_messages_have_exactly_the_json_schema_fields() -> None:
    schema = TelemetrySchema()
    message = json.loads(RecordJsonEncoder(schema).encode(walk_records(1)[0]))
    json_schema = json_schemas(schema)[TELEMETRY_MESSAGE]
    assert set(message) == set(json_schema["properties"]) == set(json_schema["required"])
    for name, spec in json_schema["properties"].items():
        if spec.get("type") == "array":
            assert len(message[name]) == spec["minItems"] == spec["maxItems"]


def test_a_record_of_another_layout_is_refused() -> None:
    encoder = RecordJsonEncoder(TelemetrySchema())
    with pytest.raises(ProtocolError, match="layout mismatch"):
        encoder.encode(bytes(TelemetryRecord(TelemetrySchema(6, 1)).buffer))
