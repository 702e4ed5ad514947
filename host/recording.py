"""Reads a telemetry MCAP recording back: raw records, their schema, the file's metadata.

The raw channel (``message_encoding`` :data:`~host.mcap_format.RAW_ENCODING`) is the source
of truth: its schema is the schema description record and its messages are the records'
bytes as published. :func:`load_recording` gives all of it at once, with the records also as
one numpy structured array (one row per record) for plots; :func:`iter_raw` streams the raw
records for replay.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import McapReader, make_reader

from host import mcap_format as fmt
from host.errors import RecordingError
from protocol.errors import ProtocolError
from protocol.telemetry import TelemetrySchema, check


@dataclass(frozen=True)
class RawChannel:
    """Where the raw records of a file are: topic, the key they were published on, schema."""

    topic: str
    key: str
    schema: TelemetrySchema
    description: bytes


@dataclass
class Recording:
    """A loaded recording: ``raw[i]`` is record ``i``'s bytes, ``records[i]`` its fields."""

    path: Path
    channel: RawChannel
    raw: list[bytes]
    records: np.ndarray
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)

    @property
    def schema(self) -> TelemetrySchema:
        return self.channel.schema

    @property
    def time_s(self) -> np.ndarray:
        """Record time since the first record [s] (in the recording's time base)."""
        if len(self.records) == 0:
            return np.zeros(0)
        time_ns = self.records["time_ns"]
        return (time_ns - time_ns[0]) * 1e-9


def _open(path: Path) -> BinaryIO:
    try:
        return path.open("rb")
    except OSError as exc:
        raise RecordingError(f"{path}: cannot read: {exc.strerror}") from None


def _reader(path: Path, f: BinaryIO) -> McapReader:
    """An MCAP reader of the open file ``f``; :class:`RecordingError` if it is not MCAP."""
    try:
        return make_reader(f)
    except (McapError, struct.error) as exc:
        raise RecordingError(f"{path}: not an MCAP file ({exc})") from None


def _raw_channel(path: Path, reader: McapReader) -> RawChannel:
    try:
        summary = reader.get_summary()
    except McapError as exc:
        raise RecordingError(f"{path}: not a readable MCAP file ({exc})") from None
    if summary is None:
        raise RecordingError(f"{path}: MCAP file without a summary (unfinished recording?)")
    for channel in summary.channels.values():
        if channel.message_encoding != fmt.RAW_ENCODING:
            continue
        schema_record = summary.schemas.get(channel.schema_id)
        if schema_record is None or schema_record.encoding != fmt.DESCRIPTION_ENCODING:
            raise RecordingError(f"{path}: channel {channel.topic} has no schema description")
        try:
            schema = TelemetrySchema.from_description(schema_record.data)
        except ProtocolError as exc:
            raise RecordingError(f"{path}: channel {channel.topic}: {exc}") from None
        key = channel.topic.removesuffix("/raw")
        return RawChannel(channel.topic, key, schema, bytes(schema_record.data))
    encodings = sorted({c.message_encoding for c in summary.channels.values()})
    raise RecordingError(
        f"{path}: no channel with message encoding {fmt.RAW_ENCODING!r} (found {encodings}); "
        "was it written by strider record with this schema version?"
    )


def iter_raw(path: str | Path) -> Iterator[tuple[RawChannel, bytes]]:
    """The raw records of ``path`` in log-time order, each checked against the schema."""
    path = Path(path)
    with _open(path) as f:
        reader = _reader(path, f)
        channel = _raw_channel(path, reader)
        try:
            for _, _, message in reader.iter_messages(topics=[channel.topic]):
                data = bytes(message.data)
                try:
                    check(channel.schema, data)
                except ProtocolError as exc:
                    raise RecordingError(
                        f"{path}: {channel.topic} message {message.sequence}: {exc}"
                    ) from None
                yield channel, data
        except McapError as exc:
            raise RecordingError(f"{path}: damaged MCAP file ({exc})") from None


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    """Every metadata record of ``path``, by name (a later record of one name wins)."""
    path = Path(path)
    with _open(path) as f:
        try:
            return {m.name: dict(m.metadata) for m in _reader(path, f).iter_metadata()}
        except McapError as exc:
            raise RecordingError(f"{path}: damaged MCAP file ({exc})") from None


def load_recording(path: str | Path) -> Recording:
    """All raw records of ``path``, checked, and the metadata."""
    path = Path(path)
    with _open(path) as f:
        channel = _raw_channel(path, _reader(path, f))
    raw = [data for _, data in iter_raw(path)]
    records = np.frombuffer(b"".join(raw), dtype=channel.schema.dtype).copy()
    return Recording(path, channel, raw, records, read_metadata(path))
