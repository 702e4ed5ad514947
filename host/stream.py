"""Checks and bookkeeping of a telemetry stream, independent of how the records arrive.

:class:`RecordChecker` reads each record's header (``peek_header``) before anything else: a
record of another schema version is refused with a message naming both versions, one of another
layout with the sizes and counts; a good record comes back with the schema decoding it (built
from the header's joint and chain counts, one per layout). :class:`SequenceTracker` counts the
cycles that never arrived (gaps in ``cycle``) and publisher restarts (``cycle`` going back).
"""

from __future__ import annotations

from dataclasses import dataclass

from protocol.errors import ProtocolError
from protocol.telemetry import SCHEMA_VERSION, TelemetrySchema, check, peek_header


def version_mismatch_message(key: str, published: int, expected: int = SCHEMA_VERSION) -> str:
    """The words for a record of schema version ``published`` on ``key``."""
    return (
        f"telemetry schema version mismatch on {key}: the robot publishes version {published}, "
        f"this host decodes version {expected}"
    )


class RecordChecker:
    """Checks records of one key; keeps one :class:`TelemetrySchema` per layout seen."""

    def __init__(self, key: str) -> None:
        self.key = key
        self._schemas: dict[tuple[int, int], TelemetrySchema] = {}

    def check(self, data: bytes) -> tuple[TelemetrySchema | None, str]:
        """``(schema, "")`` for a good record, ``(None, why)`` for a refused one."""
        try:
            header = peek_header(data)
        except ProtocolError as exc:
            return None, f"telemetry on {self.key}: {exc}"
        if header["schema_version"] != SCHEMA_VERSION:
            return None, version_mismatch_message(self.key, header["schema_version"])
        counts = (header["joint_count"], header["chain_count"])
        schema = self._schemas.get(counts)
        try:
            if schema is None:
                schema = self._schemas[counts] = TelemetrySchema(*counts)
            check(schema, data)
        except ProtocolError as exc:
            return None, f"telemetry on {self.key}: {exc}"
        return schema, ""


@dataclass
class SequenceTracker:
    """Gaps and restarts of the ``cycle`` counter of accepted records, in arrival order."""

    last_cycle: int | None = None
    missing_cycles: int = 0
    restarts: int = 0

    def add(self, cycle: int) -> None:
        """Account for one record of cycle ``cycle``."""
        last = self.last_cycle
        if last is not None:
            if cycle > last + 1:
                self.missing_cycles += cycle - last - 1
            elif cycle <= last:
                self.restarts += 1  # a new run: the publisher restarted its cycle counter
        self.last_cycle = cycle


@dataclass(frozen=True)
class StreamStats:
    """A snapshot of a stream's counters.

    Attributes:
        received: samples that arrived on the key.
        accepted: records that passed the checks and were handed on.
        dropped: records the host's bounded queue dropped (oldest first) before use.
        refused: records refused for another schema version or layout.
        missing_cycles: cycles never received (gaps in ``cycle`` among accepted records).
        restarts: times the ``cycle`` counter went back (publisher restarted).
        rate_hz: accepted records per second over the last second or so (0 if unknown).
        status: one line for the operator: waiting, receiving, or what is wrong.
    """

    received: int = 0
    accepted: int = 0
    dropped: int = 0
    refused: int = 0
    missing_cycles: int = 0
    restarts: int = 0
    rate_hz: float = 0.0
    status: str = ""

    @property
    def lost(self) -> int:
        """Records lost on the way: dropped by the host plus cycles never received."""
        return self.dropped + self.missing_cycles
