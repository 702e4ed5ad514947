"""``strider record``: every telemetry record of a robot into one MCAP file.

:func:`record` subscribes (:class:`~host.subscriber.TelemetrySubscriber`, a deep queue so a
slow disk never loses records), asks the robot for its schema description, writes each
accepted record as JSON and as raw bytes (:class:`~host.mcap_writer.TelemetryMcapWriter`) and
stops on the first bound reached: a record count, a duration (counted from the first record),
an idle time after the last record, a wait for the first record, or the ``stop`` event.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Protocol

from host import mcap_format as fmt
from host.mcap_writer import TelemetryMcapWriter
from host.steps import NominalGait
from host.stream import StreamStats
from host.subscriber import TelemetrySubscriber
from host.zenoh_session import DEFAULT_ENDPOINT

DESCRIPTION_RETRY_S = 0.5
"""How often the schema description is asked for until the robot answers [s]."""
DESCRIPTION_LATE_ASKS = 2
"""Tries left once records flow (their headers then describe the layout)."""


@dataclass(frozen=True)
class RecordOptions:
    """What to record and when to stop (every ``*_s`` in seconds; None: no such bound)."""

    path: Path
    robot: str = "strider"
    connect: tuple[str, ...] = (DEFAULT_ENDPOINT,)
    listen: tuple[str, ...] = ()
    max_records: int | None = None
    duration_s: float | None = None
    idle_s: float | None = None
    wait_s: float | None = None
    gait: NominalGait | None = None
    capacity: int = 65536
    poll_interval_s: float = 0.005


@dataclass(frozen=True)
class RecordReport:
    """What was recorded. ``lost`` = ``dropped`` (host queue) + ``missing_cycles`` (gaps)."""

    path: str
    records_written: int
    dropped: int
    missing_cycles: int
    lost: int
    refused: int
    restarts: int
    other_layout: int
    file_size_bytes: int
    telemetry_s: float
    bytes_per_minute: float
    time_base: str
    elapsed_s: float
    stopped_by: str
    status: str

    def as_dict(self) -> dict[str, object]:
        """Plain JSON values, keys carrying units."""
        return asdict(self)


class Progress(Protocol):
    """Anything with a ``written`` attribute :func:`record` can keep up to date."""

    written: int


@dataclass
class RecorderProgress:
    """Records written so far, readable from another thread while :func:`record` runs."""

    written: int = 0


def _metadata(options: RecordOptions, where: str) -> dict[str, dict[str, str]]:
    out = {fmt.METADATA_RECORDING: {"robot": options.robot, "source": where}}
    if options.gait is not None:
        out[fmt.METADATA_GAIT] = {
            "single_support_s": repr(options.gait.single_support_s),
            "double_support_s": repr(options.gait.double_support_s),
        }
    return out


class _Loop:
    """One recording: the subscriber, the writer, and when the records came [monotonic s]."""

    def __init__(self, options: RecordOptions, sub: TelemetrySubscriber,
                 writer: TelemetryMcapWriter, progress: Progress) -> None:  # fmt: skip
        self.options, self.sub, self.writer, self.progress = options, sub, writer, progress
        self.start = time.monotonic()
        self.first: float | None = None
        self.last: float | None = None
        self.description: bytes | None = None
        self._asked = -DESCRIPTION_RETRY_S
        self._late_asks = 0

    def ask_description(self) -> bool:
        """Ask the robot for its schema description now and then; True once it answered.

        Once records flow, only two more tries: the records' headers describe them too.
        """
        now = time.monotonic()
        if self.description is not None:
            return True
        if now - self._asked < DESCRIPTION_RETRY_S or self._late_asks >= DESCRIPTION_LATE_ASKS:
            return False
        self._asked = now
        self._late_asks += self.first is not None
        self.description = self.sub.fetch_description(timeout_s=0.25)
        return self.description is not None

    def write_queued(self, limit: int | None) -> int:
        """Write up to ``limit`` queued records (all if None); how many were written."""
        batch = self.sub.poll(limit)
        for schema, data in batch:
            self.writer.write(schema, data, self.description)
            # Hand the GIL over: Zenoh's callback thread needs it to deliver each sample, and
            # a busy writer would otherwise hold it for a whole switch interval (5 ms).
            time.sleep(0)
        self.progress.written = self.writer.written
        if batch:
            self.last = time.monotonic()
            self.first = self.last if self.first is None else self.first
        return len(batch)

    def remaining(self) -> int | None:
        """Records still to write under ``max_records`` (None: no such bound)."""
        if self.options.max_records is None:
            return None
        return self.options.max_records - self.writer.written

    def bound_reached(self) -> str:
        """Which bound stops the recording now ("" if none)."""
        o, now = self.options, time.monotonic()
        if o.max_records is not None and self.writer.written >= o.max_records:
            return "count"
        if self.first is None:
            return "wait" if o.wait_s is not None and now - self.start >= o.wait_s else ""
        if o.duration_s is not None and now - self.first >= o.duration_s:
            return "duration"
        if o.idle_s is not None and self.last is not None and now - self.last >= o.idle_s:
            return "idle"
        return ""


def record(
    options: RecordOptions,
    stop: threading.Event | None = None,
    ready: threading.Event | None = None,
    notify: Callable[[str], None] | None = None,
    progress: Progress | None = None,
) -> RecordReport:
    """Record until a bound or ``stop``; ``ready`` is set once the robot is reached.

    ``notify`` receives each new status line (waiting, receiving, mismatch); ``progress``
    (if given) follows the records written.
    """
    stop = stop or threading.Event()
    ready = ready or threading.Event()
    stopped_by, shown = "", ""
    with TelemetrySubscriber(options.robot, options.connect, options.listen,
                             options.capacity) as sub:  # fmt: skip
        writer = TelemetryMcapWriter(options.path, sub.key, _metadata(options, sub.where))
        loop = _Loop(options, sub, writer, progress or RecorderProgress())
        try:
            while not stopped_by:
                if loop.ask_description():
                    ready.set()
                written = loop.write_queued(loop.remaining())
                if written:
                    ready.set()
                status = sub.status()
                if notify is not None and status != shown:
                    notify(status)
                shown = status
                stopped_by = "stop" if stop.is_set() else loop.bound_reached()
                if not written and not stopped_by:
                    stop.wait(options.poll_interval_s)
            if stopped_by != "count":  # what arrived before the stop is kept
                loop.write_queued(None)
            stats = sub.stats()
        finally:
            size = writer.close({"stopped_by": stopped_by or "error"})
    return _report(options, writer, stats, size, time.monotonic() - loop.start, stopped_by)


def _report(options: RecordOptions, writer: TelemetryMcapWriter, stats: StreamStats, size: int,
            elapsed_s: float, stopped_by: str) -> RecordReport:
    n = writer.written
    telemetry_s = 0.0
    if n > 1 and writer.first_time_ns is not None and writer.last_time_ns is not None:
        span_s = (writer.last_time_ns - writer.first_time_ns) * 1e-9
        telemetry_s = span_s * n / (n - 1)  # n records cover n periods
    return RecordReport(
        path=str(options.path),
        records_written=n,
        dropped=stats.dropped,
        missing_cycles=stats.missing_cycles,
        lost=stats.lost,
        refused=stats.refused,
        restarts=stats.restarts,
        other_layout=writer.other_layout,
        file_size_bytes=size,
        telemetry_s=telemetry_s,
        bytes_per_minute=size / (telemetry_s / 60.0) if telemetry_s > 0 else 0.0,
        time_base=writer.time_base.name.lower() if writer.time_base is not None else "",
        elapsed_s=elapsed_s,
        stopped_by=stopped_by,
        status=stats.status,
    )
