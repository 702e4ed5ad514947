"""``strider replay``: publish a recording's raw records again, as the robot did.

The records go out on the key they were recorded from (``strider/<robot>/telemetry``, or
another robot name if asked) with a queryable answering the recorded schema description, so
``strider monitor`` and ``strider record`` cannot tell a replay from the robot. Records are
paced by their ``time_ns`` divided by ``speed``, against absolute deadlines (a late record is
sent at once, and the schedule is not shifted). Unlike the robot, the replay uses
``CongestionControl.BLOCK``: nothing is dropped, and nothing real-time waits on it.
"""

from __future__ import annotations

import itertools
import math
import threading
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from host.errors import HostError
from host.recording import iter_raw
from host.zenoh_session import (
    DEFAULT_ENDPOINT,
    describe_endpoints,
    open_session,
    schema_key,
    telemetry_key,
)
from protocol.telemetry import peek_header

if TYPE_CHECKING:
    import zenoh


@dataclass(frozen=True)
class ReplayOptions:
    """What to replay, where, how fast (``speed`` x real time), how long to wait [s]."""

    path: Path
    speed: float = 1.0
    listen: tuple[str, ...] = (DEFAULT_ENDPOINT,)
    connect: tuple[str, ...] = ()
    robot: str | None = None
    wait_subscriber_s: float = 10.0
    max_records: int | None = None


@dataclass(frozen=True)
class ReplayReport:
    """What was replayed: records sent, the recording's span and the wall time taken [s]."""

    records_published: int
    recording_s: float
    elapsed_s: float
    key: str
    subscriber_matched: bool

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def _wait_matched(publisher: zenoh.Publisher, timeout_s: float, stop: threading.Event) -> bool:
    """Wait (bounded) until a subscriber matches ``publisher``."""
    deadline = time.monotonic() + timeout_s
    while not stop.is_set():
        if publisher.matching_status.matching:
            return True
        if time.monotonic() >= deadline:
            return False
        stop.wait(0.02)
    return False


def replay(
    options: ReplayOptions,
    stop: threading.Event | None = None,
    notify: Callable[[str], None] | None = None,
) -> ReplayReport:
    """Publish the recording once, paced; returns when done, at ``max_records`` or ``stop``."""
    import zenoh

    if not (math.isfinite(options.speed) and options.speed > 0.0):
        raise HostError(f"replay: --speed must be a positive number, got {options.speed}")
    stop = stop or threading.Event()
    records = iter_raw(options.path)
    first = next(records, None)
    if first is None:
        raise HostError(f"{options.path}: no telemetry records to replay")
    channel, _ = first
    key = telemetry_key(options.robot) if options.robot else channel.key
    query_key = schema_key(options.robot) if options.robot else key + "/schema"
    session = open_session(options.listen, options.connect)
    sent, first_ns, last_ns, matched = 0, None, None, False
    start = time.monotonic()
    try:
        publisher = session.declare_publisher(
            key, congestion_control=zenoh.CongestionControl.BLOCK, express=True,
            priority=zenoh.Priority.DATA_LOW,
        )  # fmt: skip
        queryable = session.declare_queryable(
            query_key, lambda query: query.reply(query_key, channel.description)
        )
        where = describe_endpoints(options.listen, options.connect)
        if notify is not None:
            notify(f"replaying {options.path} on {key} ({where}), waiting for a subscriber ...")
        matched = _wait_matched(publisher, options.wait_subscriber_s, stop)
        start = time.monotonic()
        for _, data in itertools.chain([first], records):
            if stop.is_set() or (options.max_records is not None and sent >= options.max_records):
                break
            time_ns = peek_header(data)["time_ns"]
            first_ns = time_ns if first_ns is None else first_ns
            due = start + (time_ns - first_ns) * 1e-9 / options.speed
            delay = due - time.monotonic()
            if delay > 0 and stop.wait(delay):
                break
            publisher.put(data)
            sent += 1
            last_ns = time_ns
        queryable.undeclare()
        publisher.undeclare()
    finally:
        records.close()
        session.close()
    span_s = (last_ns - first_ns) * 1e-9 if sent else 0.0
    return ReplayReport(sent, span_s, time.monotonic() - start, key, matched)
