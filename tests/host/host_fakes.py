"""Shared helpers of the host tests: free loopback ports, a fake robot, bounded waits, and
the dashboard snapshot (regenerate it after an intended change with
``STRIDER_UPDATE_SNAPSHOTS=1``).

The fake robot is the runtime's real :class:`TelemetryPublisher` fed with synthetic records
(:class:`host.synthetic.SyntheticWalk`), listening on ``tcp/127.0.0.1:<free port>`` with
scouting off. Every wait is bounded in time and count.
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from firmware_py.telemetry.publisher import TelemetryPublisher
from firmware_py.telemetry.ring import DropPolicy, Ring
from host.dashboard import dashboard_text
from host.mcap_writer import TelemetryMcapWriter
from host.recording import load_recording
from host.stream import RecordChecker, StreamStats
from host.synthetic import SyntheticWalk, SyntheticWalkConfig
from protocol.telemetry import TelemetrySchema

SNAPSHOT_CONFIG = SyntheticWalkConfig(missing_joints=(15,), hot_joints=(3,))
"""The walk of the checked-in dashboard snapshot: right_elbow missing, right_knee too hot."""
SNAPSHOT_CYCLE = 460  # 2.3 s: single support of step 3, after the push at 2.0 s


def free_port() -> int:
    """A TCP port free on 127.0.0.1 now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def endpoint(port: int) -> str:
    return f"tcp/127.0.0.1:{port}"


def wait_until(predicate: Callable[[], bool], timeout_s: float = 10.0,
               step_s: float = 0.01) -> bool:  # fmt: skip
    """Poll ``predicate`` until true or ``timeout_s`` passed; its last value."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(step_s)
    return predicate()


def collect(subscriber, into: list[bytes], count: int, timeout_s: float = 10.0) -> bool:
    """Poll ``subscriber`` into ``into`` until it holds ``count`` records (bounded in time)."""

    def enough() -> bool:
        into.extend(data for _, data in subscriber.poll())
        return len(into) >= count

    return wait_until(enough, timeout_s)


class FakeRobot:
    """A real telemetry publisher for robot ``robot`` listening on ``port``."""

    def __init__(self, port: int, robot: str = "strider", schema: TelemetrySchema | None = None,
                 slots: int = 4096) -> None:  # fmt: skip
        self.schema = schema or TelemetrySchema()
        self.ring = Ring(self.schema.record_size, slots, DropPolicy.OLDEST)
        self.publisher = TelemetryPublisher(self.ring, self.schema, robot,
                                            listen=[endpoint(port)])  # fmt: skip
        self.sent: list[bytes] = []

    def __enter__(self) -> FakeRobot:
        self.publisher.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.publisher.stop()

    def push(self, records: Iterable[bytes], pause_s: float = 0.005) -> None:
        """Hand records to the publisher as the 200 Hz control loop does (one per ``pause_s``).

        The runtime's publisher drops on congestion by design, and bursts far above 200 Hz
        were seen to lose records on a loaded machine, so tests publish at the robot's rate.
        """
        for data in records:
            assert self.ring.push(data)
            self.sent.append(data)
            if pause_s:
                time.sleep(pause_s)

    def matched(self) -> bool:
        """True once a subscriber's declaration has reached the publisher."""
        zenoh_publisher = self.publisher._publisher
        return zenoh_publisher is not None and zenoh_publisher.matching_status.matching


def with_version(data: bytes, version: int) -> bytes:
    """``data`` with its header's ``schema_version`` (u2 after the magic) set to ``version``."""
    patched = bytearray(data)
    patched[4:6] = version.to_bytes(2, "little")
    return bytes(patched)


def walk_records(count: int, config: SyntheticWalkConfig | None = None,
                 start: int = 0) -> list[bytes]:  # fmt: skip
    """``count`` records of the synthetic walk."""
    return list(SyntheticWalk(config).records(count, start))


SNAPSHOT = Path(__file__).parent / "snapshots" / "dashboard_walk.txt"
STATS = StreamStats(received=SNAPSHOT_CYCLE + 1, accepted=SNAPSHOT_CYCLE + 1, rate_hz=200.0,
                    status="receiving strider/strider/telemetry from tcp/127.0.0.1:7447")


def snapshot_text(record: dict) -> str:
    """The dashboard of ``record`` with fixed stream stats, as the snapshot has it."""
    return dashboard_text(record, STATS, width=120)


def joint_cells(text: str, name: str) -> list[str]:
    """The cells of joint ``name``'s row: #, joint, id, chain, position, velocity, current..."""
    return next(line.split() for line in text.splitlines() if f" {name} " in line)


def check_snapshot(text: str) -> None:
    """``text`` equals the snapshot (rewritten first with ``STRIDER_UPDATE_SNAPSHOTS=1``)."""
    if os.environ.get("STRIDER_UPDATE_SNAPSHOTS") == "1":
        SNAPSHOT.write_text(text, encoding="utf-8")
    assert text == SNAPSHOT.read_text(encoding="utf-8")


def recorded(tmp_path: Path, count: int) -> list[bytes]:
    """The synthetic walk written by the recorder's MCAP writer, read back."""
    path = tmp_path / "walk.mcap"
    writer = TelemetryMcapWriter(path, "strider/strider/telemetry", {})
    checker = RecordChecker(writer.key)
    for data in walk_records(count, SNAPSHOT_CONFIG):
        schema, _ = checker.check(data)
        writer.write(schema, data)
    writer.close({})
    return load_recording(path).raw
