"""Reads a telemetry MCAP recording back: raw records, their schema, the file's metadata.

The raw channel (``message_encoding`` :data:`~host.mcap_format.RAW_ENCODING`) is the source
of truth: its schema is the schema description record and its messages are the records'
bytes as published. :func:`load_recording` gives all of it at once, with the records also as
one numpy structured array (one row per record) for plots; :func:`iter_raw` streams the raw
records for replay. A file its recorder never finished (killed: no summary) is read front to
back up to where it breaks off (:mod:`host.recovery`).
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import McapReader, make_reader
from mcap.records import Channel, Schema
from mcap.summary import Summary

from host import mcap_format as fmt
from host.errors import RecordingError
from host.recovery import Unfinished, read_unfinished
from protocol.errors import ProtocolError
from protocol.telemetry import TelemetrySchema, check


@dataclass(frozen=True)
class RawChannel:
    """Where the raw records of a file are: topic, the key they were published on, schema."""

    topic: str
    key: str
    schema: TelemetrySchema
    description: bytes
    channel_id: int = 0


@dataclass
class Recording:
    """A loaded recording: ``raw[i]`` is record ``i``'s bytes, ``records[i]`` its fields."""

    path: Path
    channel: RawChannel
    raw: list[bytes]
    records: np.ndarray
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    #: None for a finished file; else the operator's line on what an unfinished one held.
    unfinished: str | None = None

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


def _summary(path: Path, reader: McapReader) -> Summary | None:
    """The file's summary, or None for an unfinished file (read as a stream instead)."""
    try:
        return reader.get_summary()
    except (McapError, struct.error):
        return None


def _raw_channel(path: Path, schemas: Mapping[int, Schema],
                 channels: Iterable[Channel]) -> RawChannel:
    """The raw records' channel among ``channels`` and its schema description."""
    channels = list(channels)
    for channel in channels:
        if channel.message_encoding != fmt.RAW_ENCODING:
            continue
        schema_record = schemas.get(channel.schema_id)
        if schema_record is None or schema_record.encoding != fmt.DESCRIPTION_ENCODING:
            raise RecordingError(f"{path}: channel {channel.topic} has no schema description")
        try:
            schema = TelemetrySchema.from_description(schema_record.data)
        except ProtocolError as exc:
            raise RecordingError(f"{path}: channel {channel.topic}: {exc}") from None
        key = channel.topic.removesuffix("/raw")
        return RawChannel(channel.topic, key, schema, bytes(schema_record.data), channel.id)
    encodings = sorted({c.message_encoding for c in channels})
    raise RecordingError(
        f"{path}: no channel with message encoding {fmt.RAW_ENCODING!r} (found {encodings}); "
        "was it written by strider record with this schema version?"
    )


def _checked(path: Path, channel: RawChannel, data: bytes, sequence: int) -> bytes:
    try:
        check(channel.schema, data)
    except ProtocolError as exc:
        raise RecordingError(f"{path}: {channel.topic} message {sequence}: {exc}") from None
    return data


def _unfinished(path: Path) -> tuple[RawChannel, list[bytes], Unfinished]:
    """The raw records an unfinished file holds up to where it breaks off."""
    with _open(path) as f:
        found = read_unfinished(path, f, lambda c: c.message_encoding == fmt.RAW_ENCODING)
    if not found.channels:
        raise RecordingError(f"{path}: not a readable MCAP file: no channel before it breaks "
                             f"off ({found.reason})")
    channel = _raw_channel(path, found.schemas, found.channels.values())
    raw = [_checked(path, channel, bytes(m.data), m.sequence)
           for m in found.messages_of(channel.channel_id)]
    return channel, raw, found


def iter_raw(path: str | Path) -> Iterator[tuple[RawChannel, bytes]]:
    """The raw records of ``path`` in log-time order, each checked against the schema (an
    unfinished file's up to where it breaks off, in the order written)."""
    path = Path(path)
    with _open(path) as f:
        reader = _reader(path, f)
        summary = _summary(path, reader)
        if summary is None:
            channel, raw, _ = _unfinished(path)
            for data in raw:
                yield channel, data
            return
        channel = _raw_channel(path, summary.schemas, summary.channels.values())
        try:
            for _, _, message in reader.iter_messages(topics=[channel.topic]):
                yield channel, _checked(path, channel, bytes(message.data), message.sequence)
        except McapError as exc:
            raise RecordingError(f"{path}: damaged MCAP file ({exc})") from None


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    """Every metadata record of ``path``, by name (a later record of one name wins)."""
    path = Path(path)
    with _open(path) as f:
        reader = _reader(path, f)
        if _summary(path, reader) is None:
            f.seek(0)
            return read_unfinished(path, f, lambda channel: False).metadata
        try:
            return {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        except McapError as exc:
            raise RecordingError(f"{path}: damaged MCAP file ({exc})") from None


def load_recording(path: str | Path) -> Recording:
    """All raw records of ``path``, checked, and the metadata. An unfinished file (no
    summary: its recorder was killed) gives what it holds up to where it breaks off, with
    :attr:`Recording.unfinished` saying so."""
    path = Path(path)
    with _open(path) as f:
        summary = _summary(path, _reader(path, f))
    if summary is None:
        channel, raw, found = _unfinished(path)
        metadata, unfinished = found.metadata, found.note(len(raw))
    else:
        channel = _raw_channel(path, summary.schemas, summary.channels.values())
        raw = [data for _, data in iter_raw(path)]
        metadata, unfinished = read_metadata(path), None
    records = np.frombuffer(b"".join(raw), dtype=channel.schema.dtype).copy()
    return Recording(path, channel, raw, records, metadata, unfinished)
