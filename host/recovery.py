"""The records of an unfinished MCAP recording: read front to back up to where it breaks off.

A recorder that is killed (SIGKILL, a power cut, a full disk) leaves a file without its
summary and footer, and its last chunk cut short or missing. The seeking reader needs the
summary; :func:`read_unfinished` reads the file as a stream instead, record by record (the
chunks decompressed as they come), and keeps every schema, channel, message and metadata
record up to the first one that is not whole. What was written before the break is never lost:
at worst the last chunk (:data:`host.mcap_writer.CHUNK_SIZE` bytes of records) is.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

from mcap.exceptions import McapError
from mcap.records import Channel, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

#: What a stream read raises where a file breaks off: a record or chunk cut short, zeros past
#: the end of what was written, a chunk whose compressed data ends early.
_BREAK_ERRORS: tuple[type[BaseException], ...] = (
    McapError, struct.error, EOFError, ValueError, zlib.error
)
try:  # the ZSTD chunks' decompressor, when installed (mcap's ZSTD support needs it)
    import zstandard

    _BREAK_ERRORS += (zstandard.ZstdError,)
except ImportError:  # pragma: no cover - mcap without ZSTD support
    pass

#: No record of a telemetry recording comes near this; zeros past the end read as a huge one.
RECORD_SIZE_LIMIT = 1 << 28


@dataclass
class Unfinished:
    """What a front-to-back read of ``path`` found before it broke off (``reason``)."""

    path: Path
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    messages: list[Message] = field(default_factory=list)
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    complete: bool = False
    reason: str = ""

    def messages_of(self, channel_id: int) -> list[Message]:
        """The messages of one channel, in the order they were written."""
        return [m for m in self.messages if m.channel_id == channel_id]

    def note(self, records: int) -> str:
        """One line for the operator: what was kept of the unfinished file."""
        return (f"{self.path}: unfinished recording (no summary: the recorder did not stop "
                f"cleanly); {records} records read up to where it breaks off ({self.reason})")


def read_unfinished(path: Path, f: BinaryIO,
                    keep: Callable[[Channel], bool] = lambda channel: True) -> Unfinished:
    """Every whole record of the open file ``f`` from its start (see the module docstring);
    the messages only of the channels ``keep`` accepts (a channel record comes before its
    messages), so that a long recording's other channels are not held in memory."""
    found = Unfinished(path)
    kept: set[int] = set()
    reader = StreamReader(f, record_size_limit=RECORD_SIZE_LIMIT)
    try:
        for record in reader.records:
            if isinstance(record, Message):
                if record.channel_id in kept:
                    found.messages.append(record)
            elif isinstance(record, Schema):
                found.schemas[record.id] = record
            elif isinstance(record, Channel):
                found.channels[record.id] = record
                if keep(record):
                    kept.add(record.id)
            elif isinstance(record, Metadata):
                found.metadata[record.name] = dict(record.metadata)
            elif isinstance(record, Footer):
                found.complete = True
    except _BREAK_ERRORS as exc:
        found.reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    if not found.complete and not found.reason:
        found.reason = "the file ends without a footer"
    return found
