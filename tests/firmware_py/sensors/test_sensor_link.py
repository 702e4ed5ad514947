"""Sensor frames end to end: emulated nodes -> bus -> firmware reader, decoded exactly as sent.

Two buses: python-can ``virtual`` in-process, and ``slcan`` on the far side of a pty served by
the simulator's SLCAN server (a thread here; a separate process in real-time runs). Noise is on,
seeded: what the reader decodes must equal, bit for bit, what the nodes encoded.
"""

from __future__ import annotations

import time
from collections.abc import Iterator

import can
import numpy as np
import pytest

from firmware_py.sensors import CanBusConfig, CanSensorReader, parse_bus_spec
from protocol.can import LAYOUTS, decode
from sim_bus.sensors import SensorSuite, SensorSuiteConfig, SlcanPtyServer, new_virtual_channel

DEADLINE_S = 5.0
CYCLES = 40


class SwayingRobot:
    """Fake truth that changes every sample: IMU rates, a yawing orientation, shifting weight."""

    def __init__(self) -> None:
        self.samples = 0

    def angular_velocity_in_imu_rad_s(self) -> np.ndarray:
        self.samples += 1
        return np.array([0.01, -0.02, 0.03]) * self.samples

    def specific_force_in_imu_m_s2(self) -> tuple[float, float, float]:
        return (0.1 * np.sin(self.samples), 0.05, 9.81)

    def orientation_imu_in_world_wxyz(self) -> tuple[float, float, float, float]:
        yaw = 0.05 * self.samples
        return (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2))


class Foot:
    def __init__(self, robot: SwayingRobot, share: float) -> None:
        self.robot, self.share = robot, share

    def force_in_sensor_n(self) -> tuple[float, float, float]:
        swing = 0.5 + 0.5 * np.sin(0.1 * self.robot.samples)
        return (5.0, -3.0, 441.0 * abs(self.share - swing))

    def torque_in_sensor_nm(self) -> tuple[float, float, float]:
        return (0.02 * self.robot.samples, -1.5, 0.25)


class Tap:
    """Every frame the nodes put on the bus, in order."""

    def __init__(self) -> None:
        self.frames: list[tuple[int, bytes]] = []

    def __call__(self, arbitration_id: int, payload: bytes) -> None:
        self.frames.append((arbitration_id, payload))

    def last(self, arbitration_id: int) -> bytes:
        return next(p for aid, p in reversed(self.frames) if aid == arbitration_id)


def _suite(bus: can.BusABC, tap: Tap) -> SensorSuite:
    robot = SwayingRobot()
    return SensorSuite(
        robot, Foot(robot, 0.0), Foot(robot, 1.0), bus, SensorSuiteConfig(seed=1234), tap
    )


def _run_and_compare(suite: SensorSuite, reader: CanSensorReader, tap: Tap) -> None:
    """Each 5 ms cycle: 5 physics ticks, then drain until every sent frame has arrived."""
    state = reader.state
    tick = 0
    for cycle in range(CYCLES):
        for _ in range(5):
            suite.tick(tick)
            tick += 1
        end = time.monotonic() + DEADLINE_S
        reader.update(cycle)
        while state.frames_received.sum() < len(tap.frames) and time.monotonic() < end:
            time.sleep(0.0005)
            reader.update(cycle)
        assert state.frames_received.sum() == len(tap.frames), f"cycle {cycle}: frames missing"
        for layout in LAYOUTS:
            sent = decode(layout.arbitration_id, tap.last(layout.arbitration_id)).values
            assert tuple(state.target(layout)) == sent, f"cycle {cycle}: {layout.name}"
        assert not state.stale.any()
    for layout in LAYOUTS:  # and what was sent is the noisy truth, quantised
        sent_si = suite.nodes[layout.sensor].values(layout.arbitration_id)
        got, atol = state.target(layout), layout.fields[0].lsb
        if got.shape == (4,):  # q and -q are one rotation; the frame sends the canonical one
            got, atol = got * np.sign(got @ sent_si), 1e-4
        assert np.allclose(got, sent_si, rtol=0, atol=atol)
    per_id = [sum(aid == layout.arbitration_id for aid, _ in tap.frames) for layout in LAYOUTS]
    assert state.frames_received.tolist() == per_id == [100] * len(LAYOUTS)
    for counts in (state.crc_errors, state.invalid_frames, state.counter_jumps):
        assert not counts.any()
    assert state.counter_repeats.sum() == 0 and state.foreign_frames[0] == 0


@pytest.fixture
def server() -> Iterator[SlcanPtyServer]:
    with SlcanPtyServer(poll_interval_s=0.02) as srv:
        yield srv


def test_sensors_decode_across_a_pty_with_python_can_slcan(server: SlcanPtyServer) -> None:
    with CanSensorReader.open(CanBusConfig("slcan", server.tty_path)) as reader:
        assert server.wait_open(DEADLINE_S) and server.bitrate_bps == 1_000_000
        tap = Tap()
        _run_and_compare(_suite(server, tap), reader, tap)
    assert server.frames_overrun == 0 and server.frames_sent == len(tap.frames)


def test_slcan_frames_arrive_byte_for_byte_in_order(server: SlcanPtyServer) -> None:
    bus = can.Bus(interface="slcan", channel=server.tty_path, sleep_after_open=0, timeout=0)
    try:
        assert server.wait_open(DEADLINE_S)
        tap = Tap()
        suite = _suite(server, tap)
        for tick in range(20):
            suite.tick(tick)
        received: list[tuple[int, bytes]] = []
        end = time.monotonic() + DEADLINE_S
        while len(received) < len(tap.frames) and time.monotonic() < end:
            message = bus.recv(0.01)
            if message is not None:
                assert not message.is_extended_id and message.dlc == 8
                received.append((message.arbitration_id, bytes(message.data)))
        assert received == tap.frames and len(received) == 70
    finally:
        bus.shutdown()


def test_sensors_decode_on_the_virtual_bus() -> None:
    channel = new_virtual_channel("test-link")
    sim_side = can.Bus(interface="virtual", channel=channel)
    try:
        with CanSensorReader.open(parse_bus_spec(f"virtual:{channel}")) as reader:
            tap = Tap()
            _run_and_compare(_suite(sim_side, tap), reader, tap)
    finally:
        sim_side.shutdown()
