"""The host's telemetry subscriber: it never slows the robot down.

The Zenoh callback only copies the payload into a bounded ``deque`` (when full, the oldest
record is dropped and counted) and returns; everything else happens in the consumer's thread
when it calls :meth:`TelemetrySubscriber.poll` or :meth:`~TelemetrySubscriber.latest`: each
record's header is checked (:class:`~host.stream.RecordChecker`), refused records are counted
and named in :attr:`~host.stream.StreamStats.status`, gaps and restarts of the cycle counter
are counted. The session connects with background retries (:mod:`host.zenoh_session`), so it
may start before the robot and survives the robot's publisher restarting.
"""

from __future__ import annotations

import collections
import time
from collections.abc import Sequence
from types import TracebackType

from host.errors import SessionError
from host.stream import RecordChecker, SequenceTracker, StreamStats
from host.zenoh_session import (
    DEFAULT_ENDPOINT,
    describe_endpoints,
    open_session,
    schema_key,
    telemetry_key,
)
from protocol.telemetry import TelemetrySchema, peek_header

STALE_AFTER_S = 1.0
"""Without a record for this long, the status says the host is waiting again [s]."""


class TelemetrySubscriber:
    """Subscribes to ``strider/<robot>/telemetry``; ``capacity`` records are kept at most."""

    def __init__(
        self,
        robot: str = "strider",
        connect: Sequence[str] = (DEFAULT_ENDPOINT,),
        listen: Sequence[str] = (),
        capacity: int = 4096,
    ) -> None:
        if capacity < 1:
            raise SessionError(f"telemetry subscriber: capacity {capacity} must be >= 1")
        self.key = telemetry_key(robot)
        self.schema_key = schema_key(robot)
        self.connect, self.listen = tuple(connect), tuple(listen)
        self.where = describe_endpoints(self.listen, self.connect)
        self.capacity = capacity
        self._queue: collections.deque[bytes] = collections.deque(maxlen=capacity)
        self._received = 0  # written by the callback thread only
        self._dropped = 0  # written by the callback thread only
        self._last_arrival_s = 0.0
        self._checker = RecordChecker(self.key)
        self._sequence = SequenceTracker()
        self._accepted = 0
        self._refused = 0
        self._problem = ""  # why the newest checked record was refused ("" if it was accepted)
        self._rate_mark = (time.monotonic(), 0)
        self._rate_hz = 0.0
        self._session = None
        self._subscriber = None

    def start(self) -> TelemetrySubscriber:
        """Open the session and declare the subscriber (returns ``self``)."""
        self._session = open_session(self.listen, self.connect)
        self._subscriber = self._session.declare_subscriber(self.key, self._on_sample)
        return self

    def close(self) -> None:
        """Undeclare and close; safe to call twice."""
        if self._subscriber is not None:
            self._subscriber.undeclare()
            self._subscriber = None
        if self._session is not None:
            self._session.close()
            self._session = None

    def __enter__(self) -> TelemetrySubscriber:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def _on_sample(self, sample: object) -> None:
        # Zenoh's thread: copy and return. A full deque drops its oldest entry on append.
        data = sample.payload.to_bytes()  # type: ignore[attr-defined]
        if len(self._queue) == self.capacity:
            self._dropped += 1
        self._queue.append(data)
        self._received += 1
        self._last_arrival_s = time.monotonic()

    def poll(self, limit: int | None = None) -> list[tuple[TelemetrySchema, bytes]]:
        """Take up to ``limit`` queued records (all if None); the accepted ones, oldest first."""
        out = []
        taken = 0
        while self._queue and (limit is None or taken < limit):
            data = self._queue.popleft()
            taken += 1
            schema = self._accept(data)
            if schema is not None:
                out.append((schema, data))
        self._update_rate()
        return out

    def latest(self) -> tuple[TelemetrySchema, bytes] | None:
        """Take every queued record, keep only the newest accepted one (drop, do not queue)."""
        newest = None
        while self._queue:
            data = self._queue.popleft()
            schema = self._accept(data)
            if schema is not None:
                newest = (schema, data)
        self._update_rate()
        return newest

    def _accept(self, data: bytes) -> TelemetrySchema | None:
        schema, problem = self._checker.check(data)
        self._problem = problem
        if schema is None:
            self._refused += 1
            return None
        self._accepted += 1
        self._sequence.add(peek_header(data)["cycle"])
        return schema

    def _update_rate(self) -> None:
        now = time.monotonic()
        mark_s, mark_count = self._rate_mark
        if now - mark_s >= 1.0:
            self._rate_hz = (self._accepted - mark_count) / (now - mark_s)
            self._rate_mark = (now, self._accepted)

    def status(self) -> str:
        """One line: waiting (politely), receiving, or which schema versions disagree."""
        if self._problem:
            return self._problem
        waiting = f"waiting for telemetry on {self.key} at {self.where} ..."
        if self._received == 0:
            return waiting
        age_s = time.monotonic() - self._last_arrival_s
        if age_s > STALE_AFTER_S:
            return f"no telemetry for {age_s:.0f} s; {waiting}"
        return f"receiving {self.key} from {self.where}"

    def stats(self) -> StreamStats:
        """The counters now (see :class:`~host.stream.StreamStats`)."""
        return StreamStats(
            received=self._received,
            accepted=self._accepted,
            dropped=self._dropped,
            refused=self._refused,
            missing_cycles=self._sequence.missing_cycles,
            restarts=self._sequence.restarts,
            rate_hz=self._rate_hz,
            status=self.status(),
        )

    def fetch_description(self, timeout_s: float = 0.5) -> bytes | None:
        """The schema description the publisher answers on its queryable, None if none did."""
        if self._session is None:
            raise SessionError("telemetry subscriber: fetch_description before start")
        for reply in self._session.get(self.schema_key, timeout=timeout_s):
            if reply.ok is not None:
                return reply.ok.payload.to_bytes()
        return None
