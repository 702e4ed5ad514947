"""``strider bench record``: does ``strider record`` keep up with 200 Hz telemetry?

A child process plays the robot: the runtime's own
:class:`~firmware_py.telemetry.publisher.TelemetryPublisher` publishes a synthetic walk
(:class:`~host.synthetic.SyntheticWalk`) on a loopback port of its own. This process plays the
desk: the host recorder (:func:`host.recorder.record`) records it into an MCAP file.

- paced: the runtime's publisher, one record every 5 ms against absolute deadlines,
  ``minutes`` of real time;
- fast: the same number of records as fast as the recorder keeps up: the robot stays at most
  ``window`` records ahead of what the recorder has written (a shared counter). The runtime's
  publisher (``CongestionControl.DROP``, express, made for 200 Hz) was measured here to drop
  records on the wire when a backlog goes out back to back (bursts of 16 every 2 ms: ~1 %
  lost; a paced run whose publisher stalled for 165 ms lost that backlog of 33), which would
  measure the transport, not the recorder; so this mode publishes with
  ``CongestionControl.BLOCK`` (as ``strider replay`` does), same key and schema queryable.

Reported: records published and written, records lost (published but never in the file; the
goal is 0) with the host queue's drops and the cycles never received, file size and size per
minute of 200 Hz telemetry, the recorder's throughput and its ratio to 200 Hz.
"""

from __future__ import annotations

import multiprocessing
import socket
import tempfile
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

RATE_HZ = 200
PERIOD_NS = 5_000_000
CHILD_TIMEOUT_S = 60.0


@dataclass(frozen=True)
class RecordBenchResult:
    """Figures of one run (keys carry their units)."""

    mode: str
    records_published: int
    records_written: int
    records_lost: int
    dropped: int
    missing_cycles: int
    publisher_errors: int
    ring_dropped: int
    telemetry_minutes: float
    file_size_bytes: int
    file_mb_per_minute: float
    elapsed_s: float
    recorder_records_per_s: float
    realtime_factor: float
    record_size_bytes: int

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def free_loopback_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class _SharedProgress:
    """The recorder's ``written`` count, mirrored into a counter the robot process reads."""

    def __init__(self, value) -> None:
        self._value = value

    @property
    def written(self) -> int:
        return int(self._value.value)

    @written.setter
    def written(self, count: int) -> None:
        self._value.value = count


def _publish_paced(walk, endpoint: str, count: int, listening, go) -> tuple[int, int, int]:
    """The runtime's own publisher, one record every 5 ms: (published, errors, ring drops)."""
    from firmware_py.telemetry.publisher import TelemetryPublisher
    from firmware_py.telemetry.ring import DropPolicy, Ring

    ring = Ring(walk.schema.record_size, 1024, DropPolicy.OLDEST)
    publisher = TelemetryPublisher(ring, walk.schema, "bench", listen=[endpoint])
    publisher.start()
    try:
        listening.set()
        go.wait(CHILD_TIMEOUT_S)
        start_ns = time.monotonic_ns()
        for cycle, data in enumerate(walk.records(count)):
            delay_ns = start_ns + cycle * PERIOD_NS - time.monotonic_ns()
            if delay_ns > 0:
                time.sleep(delay_ns * 1e-9)
            ring.push(data)
    finally:
        publisher.stop()
    return publisher.published, publisher.errors, ring.dropped


def _publish_fast(walk, endpoint: str, count: int, window: int, written, listening,
                  go) -> tuple[int, int, int]:  # fmt: skip
    """A blocking publisher, at most ``window`` records ahead of the file: (published, 0, 0)."""
    import zenoh

    from host.zenoh_session import open_session, schema_key, telemetry_key

    description = walk.schema.description_bytes()
    session = open_session(listen=[endpoint])
    published = 0
    try:
        publisher = session.declare_publisher(
            telemetry_key("bench"), congestion_control=zenoh.CongestionControl.BLOCK,
            priority=zenoh.Priority.DATA_LOW, express=True,
        )  # fmt: skip
        key = schema_key("bench")
        queryable = session.declare_queryable(key, lambda q: q.reply(key, description))
        listening.set()
        go.wait(CHILD_TIMEOUT_S)
        for cycle, data in enumerate(walk.records(count)):
            while cycle - written.value >= window:
                time.sleep(0.0002)
            publisher.put(data)
            published += 1
        queryable.undeclare()
        publisher.undeclare()
    finally:
        session.close()
    return published, 0, 0


def robot_process(endpoint: str, count: int, fast: bool, window: int, written, listening,
                  go, results) -> None:  # fmt: skip
    """The child: publish ``count`` synthetic records once ``go`` is set; put its counters."""
    from host.synthetic import SyntheticWalk, SyntheticWalkConfig

    walk = SyntheticWalk(SyntheticWalkConfig(period_ns=PERIOD_NS))
    counters = (0, 0, 0)
    try:
        if fast:
            counters = _publish_fast(walk, endpoint, count, window, written, listening, go)
        else:
            counters = _publish_paced(walk, endpoint, count, listening, go)
    finally:
        results.put(counters)


def bench_record(minutes: float = 0.2, fast: bool = False, keep: Path | None = None,
                 window: int = 256, port: int | None = None) -> RecordBenchResult:  # fmt: skip
    """Publish ``minutes`` of 200 Hz telemetry from a child process and record it here."""
    from host.recorder import RecordOptions, record
    from protocol.telemetry import TelemetrySchema
    from tools.errors import CliError

    count = max(2, round(minutes * 60 * RATE_HZ))
    endpoint = f"tcp/127.0.0.1:{port or free_loopback_port()}"
    context = multiprocessing.get_context("spawn")
    written, listening, go = context.Value("q", 0, lock=False), context.Event(), context.Event()
    results = context.Queue()
    child = context.Process(target=robot_process, name="bench-robot", daemon=True,
                            args=(endpoint, count, fast, window, written, listening, go, results))
    with tempfile.TemporaryDirectory(prefix="strider-bench-record-") as tmp:
        path = keep if keep is not None else Path(tmp) / "bench.mcap"
        options = RecordOptions(path, robot="bench", connect=(endpoint,), max_records=count,
                                idle_s=5.0, wait_s=CHILD_TIMEOUT_S)  # fmt: skip
        ready, out = threading.Event(), {}

        def run_recorder() -> None:
            try:
                out["report"] = record(options, ready=ready, progress=_SharedProgress(written))
            except Exception as exc:  # handed to the caller's thread below
                out["error"] = exc
                ready.set()

        recorder = threading.Thread(target=run_recorder, name="bench-recorder")
        child.start()
        try:
            if not listening.wait(CHILD_TIMEOUT_S):
                raise CliError(f"bench record: the robot process never listened on {endpoint}")
            recorder.start()
            if not ready.wait(CHILD_TIMEOUT_S) or "error" in out:
                raise out.get("error") or CliError(f"bench record: nothing reached {endpoint}")
            start = time.monotonic()
            go.set()
            recorder.join()  # bounded: count reached, or 5 s without a record
            elapsed_s = time.monotonic() - start
            published, errors, ring_dropped = results.get(timeout=CHILD_TIMEOUT_S)
        finally:
            go.set()
            child.join(CHILD_TIMEOUT_S)
            if child.is_alive():
                child.terminate()
                child.join()
        if "error" in out:
            raise out["error"]
        report = out["report"]
    written_count = report.records_written
    rate = written_count / elapsed_s if elapsed_s > 0 else 0.0
    return RecordBenchResult(
        mode="fast" if fast else "paced",
        records_published=published,
        records_written=written_count,
        records_lost=max(0, published - written_count),
        dropped=report.dropped,
        missing_cycles=report.missing_cycles,
        publisher_errors=errors,
        ring_dropped=ring_dropped,
        telemetry_minutes=report.telemetry_s / 60.0,
        file_size_bytes=report.file_size_bytes,
        file_mb_per_minute=report.bytes_per_minute / 1e6,
        elapsed_s=elapsed_s,
        recorder_records_per_s=rate,
        realtime_factor=rate / RATE_HZ,
        record_size_bytes=TelemetrySchema().record_size,
    )
