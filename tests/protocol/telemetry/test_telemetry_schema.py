"""The telemetry schema: layout from counts, in-place encoding, checked decoding, JSON schemas."""

from __future__ import annotations

import json

import numpy as np
import pytest

from protocol.errors import ConfigError
from protocol.telemetry import (
    SCHEMA_VERSION,
    RuntimeState,
    SchemaLayoutError,
    SchemaVersionError,
    TelemetryRecord,
    TelemetrySchema,
    TimeBase,
    check,
    decode,
    decode_array,
    json_schemas,
    peek_header,
    to_json_object,
)
from protocol.telemetry.fields import BODY_FIELDS, HEADER_FIELDS, MAGIC


def filled_record(schema: TelemetrySchema, seed: int = 3) -> tuple[TelemetryRecord, dict]:
    """A record with every body field set to seeded values representable in its type."""
    rng = np.random.default_rng(seed)
    record = TelemetryRecord(schema, TimeBase.MONOTONIC)
    values = {}
    for f in schema.fields[len(HEADER_FIELDS) :]:
        if f.type.startswith("f"):
            value = rng.normal(size=f.count)
        else:
            top = min(np.iinfo(np.dtype(f.type)).max, 2**31)
            value = rng.integers(0, top, size=f.count)
        values[f.name] = value if f.count > 1 else value[0].item()
    values["cycle"] = 123_456_789
    values["time_ns"] = -42  # signed
    record.load(values)
    return record, values


def test_layout_follows_the_counts_and_is_aligned() -> None:
    small = TelemetrySchema(joint_count=2, chain_count=1)
    big = TelemetrySchema(joint_count=20, chain_count=3)
    assert big.field("joint_position_rad").count == 20
    assert big.field("chain_timeouts").count == 3
    assert small.field("joint_missing").count == 2
    for schema in (small, big):
        end = 0
        for f in schema.fields:
            assert f.offset >= end, f.name  # in order, no overlap
            assert f.offset % np.dtype(f.type).itemsize == 0, f.name  # naturally aligned
            end = f.offset + f.size
        assert schema.record_size % 8 == 0 and 0 <= schema.record_size - end < 8
        assert schema.dtype.itemsize == schema.record_size
    assert [f.name for f in big.fields] == [spec[0] for spec in HEADER_FIELDS + BODY_FIELDS]
    assert big.record_size > small.record_size
    record = TelemetryRecord(big)
    assert all(view.flags.aligned and view.flags.c_contiguous for view in record.views.values())


def test_padding_stays_zero() -> None:
    schema = TelemetrySchema()
    record, _ = filled_record(schema)
    used = np.zeros(schema.record_size, dtype=bool)
    for f in schema.fields:
        used[f.offset : f.offset + f.size] = True
    assert not np.frombuffer(record.buffer, dtype=np.uint8)[~used].any()


def test_header_is_stable_and_little_endian() -> None:
    schema = TelemetrySchema()
    record = TelemetryRecord(schema, TimeBase.SIM)
    record.views["cycle"][0] = 0x0102030405060708
    data = bytes(record.buffer)
    assert data[:4] == b"STRT"
    assert int.from_bytes(data[4:6], "little") == SCHEMA_VERSION
    assert int.from_bytes(data[8:12], "little") == schema.record_size
    offset = schema.field("cycle").offset
    assert data[offset : offset + 8] == bytes([8, 7, 6, 5, 4, 3, 2, 1])
    header = peek_header(data)
    assert header["joint_count"] == 20 and header["chain_count"] == 3
    assert header["time_base"] == TimeBase.SIM


@pytest.mark.parametrize("counts", [(20, 3), (12, 2), (1, 1)])
def test_encode_decode_round_trip(counts: tuple[int, int]) -> None:
    schema = TelemetrySchema(*counts)
    record, values = filled_record(schema)
    decoded = decode(schema, bytes(record.buffer))
    for name, value in values.items():
        np.testing.assert_array_equal(decoded[name], value, err_msg=name)
    assert decoded["magic"] == MAGIC and decoded["time_base"] == TimeBase.MONOTONIC
    array = decode_array(schema, record.buffer)
    assert array.dtype == schema.dtype and array["cycle"][0] == 123_456_789


def test_views_write_in_place_without_copies() -> None:
    schema = TelemetrySchema()
    record = TelemetryRecord(schema)
    view = record.views["joint_velocity_rad_s"]
    assert view.base is not None and not view.flags.owndata and view.flags.writeable
    np.copyto(view, np.arange(20.0))
    record.views["runtime_state"][0] = RuntimeState.WALK
    decoded = decode(schema, record.buffer)
    assert decoded["joint_velocity_rad_s"].tolist() == list(range(20))
    assert decoded["runtime_state"] == RuntimeState.WALK


def test_version_mismatch_names_both_versions() -> None:
    schema = TelemetrySchema()
    data = bytearray(TelemetryRecord(schema).buffer)
    data[4:6] = (SCHEMA_VERSION + 6).to_bytes(2, "little")
    with pytest.raises(SchemaVersionError) as exc:
        decode(schema, data)
    text = str(exc.value)
    assert f"version {SCHEMA_VERSION + 6}" in text and f"version {SCHEMA_VERSION}" in text


def test_description_version_mismatch_names_both_versions() -> None:
    description = TelemetrySchema().description()
    description["schema_version"] = 99
    with pytest.raises(SchemaVersionError, match=rf"version 99.*version {SCHEMA_VERSION}"):
        TelemetrySchema.from_description(json.dumps(description).encode())


def test_layout_mismatches_are_refused() -> None:
    twenty = TelemetrySchema(20, 3)
    twelve = TelemetrySchema(12, 2)
    data = bytes(TelemetryRecord(twelve).buffer)
    with pytest.raises(SchemaLayoutError, match="12 joints"):
        check(twenty, data)
    with pytest.raises(SchemaLayoutError, match="magic"):
        check(twelve, b"XXXX" + data[4:])
    with pytest.raises(SchemaLayoutError, match="shorter"):
        check(twelve, data[:10])
    with pytest.raises(SchemaLayoutError, match="received"):
        check(twelve, data + b"\0")


def test_description_rebuilds_the_schema() -> None:
    schema = TelemetrySchema(12, 2)
    description = json.loads(schema.description_bytes())
    assert TelemetrySchema.from_description(description) == schema
    assert description["fields"][0] == {
        "name": "magic", "type": "u4", "count": 1, "offset": 0, "unit": "",
        "description": "the bytes 'STRT'",
    }  # fmt: skip
    assert description["enums"]["runtime_state"]["WALK"] == RuntimeState.WALK
    with pytest.raises(ConfigError, match="not JSON"):
        TelemetrySchema.from_description(b"{nope")


def test_every_field_is_documented_and_named_by_unit() -> None:
    suffix = {"rad": "_rad", "rad/s": "_rad_s", "A": "_a", "m": "_m", "m/s": "_m_s", "N": "_n",
              "N m": "_nm", "ns": "_ns", "s": "_s", "degC": "_degc", "m/s^2": "_m_s2"}  # fmt: skip
    for f in TelemetrySchema().fields:
        assert f.description, f.name
        if f.unit and f.unit != "B":
            assert f.name.endswith(suffix[f.unit]), f.name


def test_bad_counts_and_fields_are_named() -> None:
    with pytest.raises(ConfigError, match="joint_count"):
        TelemetrySchema(joint_count=0)
    with pytest.raises(ConfigError, match="no_such_field"):
        TelemetryRecord(TelemetrySchema()).set("no_such_field", 1)


def test_json_schemas_describe_a_decoded_record() -> None:
    schema = TelemetrySchema(12, 2)
    schemas = json_schemas(schema)
    assert set(schemas) == {"strider.Telemetry", "strider.TelemetrySchema"}
    telemetry = schemas["strider.Telemetry"]
    record, _ = filled_record(schema)
    record.views["joint_current_a"][0] = np.nan
    message = to_json_object(decode(schema, record.buffer))
    json.dumps(message, allow_nan=False)  # plain JSON, NaN written as null
    assert set(message) == set(telemetry["properties"]) == set(telemetry["required"])
    for name, value in message.items():
        prop = telemetry["properties"][name]
        if prop["type"] == "array":
            assert len(value) == prop["minItems"] == prop["maxItems"], name
        elif prop["type"] == "integer":
            assert prop["minimum"] <= value <= prop["maximum"], name
    assert message["joint_current_a"][0] is None
    assert "[rad/s]" in telemetry["properties"]["joint_velocity_rad_s"]["description"]
    description_schema = schemas["strider.TelemetrySchema"]
    assert set(description_schema["required"]) <= set(schema.description())
