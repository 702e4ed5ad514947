"""``strider sim walk --publish``: the walk's telemetry on Zenoh while it runs, nothing dropped.

The runtime's own publisher (:mod:`firmware_py.telemetry.publisher`) drops records rather than
wait (``CongestionControl.DROP``): right on the robot, where the loop must never block. In a
lockstep walk nothing waits on wall time, so here every record the glue drains from the ring
is also put on ``strider/<robot>/telemetry`` with ``CongestionControl.BLOCK``, with a
queryable answering the schema description (as the runtime's), after a bounded wait for a
subscriber: ``strider record`` then captures exactly what the walk recorded (same count, same
bytes) and ``strider monitor`` watches it live.
"""

from __future__ import annotations

import time
from types import TracebackType
from typing import TYPE_CHECKING

from host.zenoh_session import describe_endpoints, open_session, schema_key, telemetry_key
from protocol.telemetry.schema import TelemetrySchema

if TYPE_CHECKING:
    import zenoh


class LivePublisher:
    """Publishes raw telemetry records (see the module docstring); a context manager."""

    def __init__(self, schema: TelemetrySchema, listen: tuple[str, ...],
                 connect: tuple[str, ...] = (), robot: str = "strider",
                 wait_subscriber_s: float = 10.0) -> None:
        self.schema = schema
        self.listen, self.connect = listen, connect
        self.key, self.schema_key = telemetry_key(robot), schema_key(robot)
        self.wait_subscriber_s = wait_subscriber_s
        self.published = 0
        self.subscriber_matched = False
        self._session: zenoh.Session | None = None
        self._publisher: zenoh.Publisher | None = None
        self._queryable: zenoh.Queryable | None = None

    @property
    def where(self) -> str:
        return f"{self.key} ({describe_endpoints(self.listen, self.connect)})"

    def __enter__(self) -> LivePublisher:
        import zenoh

        description = self.schema.description_bytes()
        self._session = session = open_session(self.listen, self.connect)
        self._publisher = session.declare_publisher(
            self.key, congestion_control=zenoh.CongestionControl.BLOCK, express=True,
            priority=zenoh.Priority.DATA_LOW,
        )  # fmt: skip
        self._queryable = session.declare_queryable(
            self.schema_key, lambda query: query.reply(self.schema_key, description)
        )
        deadline = time.monotonic() + self.wait_subscriber_s
        while time.monotonic() < deadline:  # bounded: a walk nobody watches still runs
            if self._publisher.matching_status.matching:
                self.subscriber_matched = True
                break
            time.sleep(0.02)
        return self

    def put(self, record: bytes) -> None:
        """Publish one raw record."""
        assert self._publisher is not None, "LivePublisher used outside its with block"
        self._publisher.put(record)
        self.published += 1

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 traceback: TracebackType | None) -> None:
        for entity in (self._queryable, self._publisher):
            if entity is not None:
                entity.undeclare()
        if self._session is not None:
            self._session.close()
        self._session = self._publisher = self._queryable = None
