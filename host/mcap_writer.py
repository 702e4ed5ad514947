"""Writes telemetry records into an MCAP file (layout in :mod:`host.mcap_format`), ZSTD.

The channels are registered with the first record, once its layout is known (the schema
description the robot answered if it agrees with the record, the description rebuilt from the
record's header otherwise). Every record is then written twice, as JSON and as its raw bytes.
Records of another layout than the first (a robot restarted with other counts) are skipped and
counted, never mixed into one channel.
"""

from __future__ import annotations

import json
from pathlib import Path

from mcap.writer import CompressionType, Writer

from host import mcap_format as fmt
from host.errors import RecordingError
from host.json_records import RecordJsonEncoder
from protocol.errors import ProtocolError
from protocol.telemetry import TelemetrySchema, TimeBase, json_schemas, peek_header
from protocol.telemetry.json_schema import SCHEMA_MESSAGE, TELEMETRY_MESSAGE

#: Records are written out a chunk at a time: a recorder killed mid-run loses at most this
#: much of its last records (256 KiB: about 1 s of 200 Hz telemetry; :mod:`host.recovery`).
CHUNK_SIZE = 256 * 1024


class TelemetryMcapWriter:
    """One MCAP file of ``key``'s records. ``metadata`` is written with the first record."""

    def __init__(self, path: str | Path, key: str, metadata: dict[str, dict[str, str]]) -> None:
        self.path = Path(path)
        self.key = key
        self._metadata = metadata
        try:
            self._file = self.path.open("wb")
        except OSError as exc:
            raise RecordingError(f"{self.path}: cannot write: {exc.strerror}") from None
        self._writer = Writer(self._file, compression=CompressionType.ZSTD, chunk_size=CHUNK_SIZE)
        self._writer.start(profile=fmt.PROFILE, library=fmt.LIBRARY)
        self.schema: TelemetrySchema | None = None
        self.time_base: TimeBase | None = None
        self._encoder: RecordJsonEncoder | None = None
        self._json_channel = self._raw_channel = 0
        self.written = 0
        self.other_layout = 0
        self.mixed_time_base = 0
        self.first_time_ns: int | None = None
        self.last_time_ns: int | None = None
        self._closed = False

    def _begin(
        self, schema: TelemetrySchema, header: dict[str, int], described: bytes | None
    ) -> None:
        """Register schemas and channels, write the description message and the metadata."""
        description = schema.description_bytes()
        if described is not None:
            try:
                if TelemetrySchema.from_description(described) == schema:
                    description = described
            except ProtocolError:
                pass  # the robot's answer does not describe these records: use the header's
        schemas = json_schemas(schema)
        w = self._writer
        json_schema = w.register_schema(
            TELEMETRY_MESSAGE, "jsonschema", json.dumps(schemas[TELEMETRY_MESSAGE]).encode()
        )
        description_schema = w.register_schema(
            SCHEMA_MESSAGE, "jsonschema", json.dumps(schemas[SCHEMA_MESSAGE]).encode()
        )
        raw_schema = w.register_schema(fmt.RAW_SCHEMA_NAME, fmt.DESCRIPTION_ENCODING, description)
        self._json_channel = w.register_channel(fmt.json_topic(self.key), "json", json_schema)
        self._raw_channel = w.register_channel(
            fmt.raw_topic(self.key), fmt.RAW_ENCODING, raw_schema
        )
        description_channel = w.register_channel(
            fmt.description_topic(self.key), "json", description_schema
        )
        start_ns = max(header["time_ns"], 0)
        w.add_message(description_channel, start_ns, description, start_ns, 0)
        self.schema = schema
        self.time_base = TimeBase(header["time_base"])
        self._encoder = RecordJsonEncoder(schema)
        recording = dict(self._metadata.get(fmt.METADATA_RECORDING, {}))
        recording.update(
            key=self.key,
            time_base=self.time_base.name.lower(),
            log_time="the record's time_ns: "
            + ("sim time since the start of the run" if self.time_base is TimeBase.SIM
               else "CLOCK_MONOTONIC of the robot computer"),
            schema_version=str(schema.version),
            joint_count=str(schema.joint_count),
            chain_count=str(schema.chain_count),
            record_size_bytes=str(schema.record_size),
        )  # fmt: skip
        w.add_metadata(fmt.METADATA_RECORDING, recording)
        for name, data in self._metadata.items():
            if name != fmt.METADATA_RECORDING:
                w.add_metadata(name, data)

    def write(
        self, schema: TelemetrySchema, data: bytes, description: bytes | None = None
    ) -> bool:
        """Write one checked record; False if skipped (layout other than the first)."""
        header = peek_header(data)
        if self.schema is None:
            self._begin(schema, header, description)
        elif schema != self.schema:
            self.other_layout += 1
            return False
        time_ns = header["time_ns"]
        if time_ns < 0:
            raise RecordingError(
                f"{self.path}: record of cycle {header['cycle']} has time_ns {time_ns} < 0"
            )
        if header["time_base"] != self.time_base:
            self.mixed_time_base += 1
        sequence = header["cycle"] & 0xFFFFFFFF
        w = self._writer
        w.add_message(self._json_channel, time_ns, self._encoder.encode(data), time_ns, sequence)
        w.add_message(self._raw_channel, time_ns, data, time_ns, sequence)
        if self.first_time_ns is None:
            self.first_time_ns = time_ns
        self.last_time_ns = time_ns
        self.written += 1
        return True

    def close(self, summary: dict[str, str]) -> int:
        """Add the summary metadata, finish the file; its size in bytes. Safe to call twice."""
        if not self._closed:
            self._closed = True
            summary = dict(summary)
            summary.update(
                records_written=str(self.written),
                records_other_layout=str(self.other_layout),
                records_other_time_base=str(self.mixed_time_base),
            )
            try:
                self._writer.add_metadata(fmt.METADATA_SUMMARY, summary)
                self._writer.finish()
            finally:
                self._file.close()
        return self.path.stat().st_size
