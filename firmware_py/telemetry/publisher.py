"""The telemetry publisher: a thread taking records from the ring and putting them on Zenoh.

The control loop only copies records into the :class:`~firmware_py.telemetry.ring.Ring`; this
thread drains it and publishes each record on ``strider/<robot>/telemetry`` with
``express=True`` (no batching delay), ``CongestionControl.BLOCK`` and ``Priority.DATA_LOW``
(its own pipeline, below anything that might block). Blocking is this thread's alone: the ring
decouples the loop, which never waits on it (a full ring drops by its policy and counts what it
dropped), so a slow subscriber costs counted records in the ring instead of samples dropped
silently on the wire (with ``DROP``, a 10-minute 200 Hz recording lost 12-16 of 120 000 in
Zenoh's transmit queue during bursts); an absent subscriber blocks nothing. A queryable on
``strider/<robot>/telemetry/schema`` answers the schema description record, so a host that
joins late can check the version and decode.

When the ring is empty the thread waits on its stop event for ``poll_interval_s``, so stopping
is prompt and ``stop()`` joins the thread and closes the session.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from types import TracebackType

from firmware_py.telemetry.errors import TelemetryError
from firmware_py.telemetry.ring import Ring
from firmware_py.telemetry.zenoh_config import schema_key, telemetry_key, zenoh_config
from protocol.telemetry.schema import TelemetrySchema


class TelemetryPublisher:
    """Publishes ``ring``'s records for ``robot`` over a loopback Zenoh session.

    Attributes:
        published: records put on Zenoh so far.
        errors: failed puts (the last one's text in ``last_error``).
    """

    def __init__(
        self,
        ring: Ring,
        schema: TelemetrySchema,
        robot: str = "strider",
        listen: Sequence[str] = (),
        connect: Sequence[str] = (),
        poll_interval_s: float = 0.001,
    ) -> None:
        if ring.slot_size != schema.record_size:
            raise TelemetryError(
                f"telemetry ring slots are {ring.slot_size} B, records {schema.record_size} B"
            )
        self.ring = ring
        self.schema = schema
        self.key = telemetry_key(robot)
        self.schema_key = schema_key(robot)
        self._config = zenoh_config(listen, connect)
        self.endpoints = {"listen": list(listen), "connect": list(connect)}
        self._poll_interval_s = poll_interval_s
        self._description = schema.description_bytes()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._session = None
        self._publisher = None
        self._queryable = None
        self.published = 0
        self.errors = 0
        self.last_error = ""

    def start(self) -> None:
        """Open the session, declare the publisher and the schema queryable, start the thread."""
        import zenoh

        if self._thread is not None:
            raise TelemetryError("telemetry publisher already started")
        try:
            self._session = zenoh.open(self._config)
            self._publisher = self._session.declare_publisher(
                self.key,
                congestion_control=zenoh.CongestionControl.BLOCK,
                priority=zenoh.Priority.DATA_LOW,
                express=True,
            )
            self._queryable = self._session.declare_queryable(self.schema_key, self._answer_schema)
        except zenoh.ZError as exc:
            self.stop()
            raise TelemetryError(
                f"telemetry: cannot open zenoh on {self.endpoints} for {self.key}: {exc}"
            ) from exc
        self._stop.clear()
        self._thread = threading.Thread(target=self._run, name="telemetry-publisher", daemon=True)
        self._thread.start()

    def stop(self, timeout_s: float = 5.0) -> None:
        """Publish what is left in the ring, stop and join the thread, close the session."""
        thread = self._thread
        stuck = False
        if thread is not None:
            self._stop.set()
            thread.join(timeout_s)
            stuck = thread.is_alive()
            self._thread = None
        for entity in (self._queryable, self._publisher):
            if entity is not None:
                entity.undeclare()
        self._queryable = self._publisher = None
        if self._session is not None:
            self._session.close()
            self._session = None
        if stuck:
            raise TelemetryError(f"telemetry publisher thread did not stop within {timeout_s} s")

    def __enter__(self) -> TelemetryPublisher:
        self.start()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()

    def _run(self) -> None:
        buffer = bytearray(self.ring.slot_size)
        while not self._stop.is_set():
            if not self._drain(buffer):
                self._stop.wait(self._poll_interval_s)
        self._drain(buffer)

    def _drain(self, buffer: bytearray) -> bool:
        """Publish up to one ring's worth of records; True if there was any."""
        count = 0
        while count < self.ring.slot_count and self.ring.pop_into(buffer):
            count += 1
            try:
                self._publisher.put(bytes(buffer))  # type: ignore[union-attr]
                self.published += 1
            except Exception as exc:  # the thread's boundary: count, keep publishing
                self.errors += 1
                self.last_error = f"{type(exc).__name__}: {exc}"
        return count > 0

    def _answer_schema(self, query: object) -> None:
        query.reply(self.schema_key, self._description)  # type: ignore[attr-defined]
