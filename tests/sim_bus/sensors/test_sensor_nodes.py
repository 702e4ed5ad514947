"""Emulated sensor nodes: decimation, quantised truth, seeded noise and bias, counters, taps."""

from __future__ import annotations

from collections.abc import Iterator

import can
import numpy as np
import pytest

from protocol.can import (
    FT_LEFT_FORCE,
    IMU_ANGULAR_VELOCITY,
    IMU_ORIENTATION,
    IMU_SPECIFIC_FORCE,
    LAYOUTS,
    Sensor,
    decode,
)
from sim_bus.sensors import (
    ConstantWrench,
    FtNode,
    FtNoise,
    ImuNode,
    ImuNoise,
    NodeTiming,
    SensorSimError,
    SensorSuite,
    SensorSuiteConfig,
    StillImu,
    new_virtual_channel,
)


class SpinningImu:
    """A fake truth: fixed rates, a quarter turn about z."""

    def angular_velocity_in_imu_rad_s(self) -> tuple[float, float, float]:
        return (0.5, -1.25, 3.0)

    def specific_force_in_imu_m_s2(self) -> tuple[float, float, float]:
        return (0.1, 0.2, 9.81)

    def orientation_imu_in_world_wxyz(self) -> np.ndarray:
        return np.array([np.cos(np.pi / 8), 0.0, 0.0, np.sin(np.pi / 8)])


class Recorder:
    """A frame tap that keeps (ID, payload) in order."""

    def __init__(self) -> None:
        self.frames: list[tuple[int, bytes]] = []

    def __call__(self, arbitration_id: int, payload: bytes) -> None:
        self.frames.append((arbitration_id, payload))


@pytest.fixture
def sink() -> Iterator[can.BusABC]:
    """A virtual bus nobody listens to (the tap sees what is sent)."""
    bus = can.Bus(interface="virtual", channel=new_virtual_channel("test-sink"))
    yield bus
    bus.shutdown()


@pytest.fixture
def buses() -> Iterator[tuple[can.BusABC, can.BusABC]]:
    channel = new_virtual_channel("test-nodes")
    sender = can.Bus(interface="virtual", channel=channel)
    receiver = can.Bus(interface="virtual", channel=channel)
    yield sender, receiver
    sender.shutdown()
    receiver.shutdown()


def _received(bus: can.BusABC) -> list[can.Message]:
    messages = []
    for _ in range(100_000):
        message = bus.recv(0)
        if message is None:
            break
        messages.append(message)
    return messages


def test_imu_sends_its_three_frames_every_second_tick(buses: tuple[can.BusABC, ...]) -> None:
    sender, receiver = buses
    node = ImuNode(StillImu(), sender, noise=ImuNoise.off())
    sent_ticks = [tick for tick in range(10) if node.tick(tick)]
    assert sent_ticks == [0, 2, 4, 6, 8]
    ids = [message.arbitration_id for message in _received(receiver)]
    assert ids == [0x100, 0x101, 0x102] * 5
    assert node.frames_sent == 15


def test_rate_and_phase_are_configurable(sink: can.BusABC) -> None:
    timing = NodeTiming(rate_hz=200.0, phase_ticks=3)
    node = FtNode(Sensor.FT_RIGHT, ConstantWrench(), sink, timing=timing)
    assert [tick for tick in range(20) if node.tick(tick)] == [3, 8, 13, 18]


@pytest.mark.parametrize("rate_hz", [300.0, 0.0, 2000.0])
def test_a_rate_must_divide_the_physics_tick(rate_hz: float) -> None:
    with pytest.raises(SensorSimError, match="does not divide"):
        NodeTiming(rate_hz).decimation()


def test_noiseless_frames_carry_the_quantised_truth(sink: can.BusABC) -> None:
    tap = Recorder()
    ImuNode(SpinningImu(), sink, noise=ImuNoise.off(), tap=tap).tick(0)
    wrench = ConstantWrench((1.0, -2.0, 300.0), (3.0, 4.0, -0.5))
    FtNode(Sensor.FT_LEFT, wrench, sink, noise=FtNoise.off(), tap=tap).tick(0)
    decoded = {aid: decode(aid, payload).values for aid, payload in tap.frames}
    assert decoded[IMU_ANGULAR_VELOCITY.arbitration_id] == pytest.approx((0.5, -1.25, 3.0))
    assert decoded[IMU_SPECIFIC_FORCE.arbitration_id] == pytest.approx((0.1, 0.2, 9.81))
    expected_q = (np.cos(np.pi / 8), 0.0, 0.0, np.sin(np.pi / 8))
    assert decoded[IMU_ORIENTATION.arbitration_id] == pytest.approx(expected_q, abs=3e-5)
    assert decoded[FT_LEFT_FORCE.arbitration_id] == pytest.approx((1.0, -2.0, 300.0))
    assert decoded[0x111] == pytest.approx((3.0, 4.0, -0.5))


def _suite_frames(bus: can.BusABC, seed: int, ticks: int = 40) -> list[tuple[int, bytes]]:
    tap = Recorder()
    suite = SensorSuite(
        SpinningImu(), ConstantWrench(), ConstantWrench(), bus, SensorSuiteConfig(seed=seed), tap
    )
    for tick in range(ticks):
        suite.tick(tick)
    return tap.frames


def test_same_seed_same_frames_other_seed_other_frames(sink: can.BusABC) -> None:
    assert _suite_frames(sink, 7) == _suite_frames(sink, 7)
    assert _suite_frames(sink, 7) != _suite_frames(sink, 8)


def test_noise_has_the_configured_spread_around_a_constant_bias(sink: can.BusABC) -> None:
    noise = ImuNoise(0.01, 0.05, 0.0, 0.0, 0.0, 0.0)
    node = ImuNode(StillImu(), sink, noise=noise, seed=11, timing=NodeTiming(1000.0))
    samples = np.empty((4000, 3))
    for tick in range(len(samples)):
        node.tick(tick)
        samples[tick] = node.values(IMU_ANGULAR_VELOCITY.arbitration_id)
    bias = node.angular_velocity_bias_rad_s
    assert np.all(np.abs(bias) > 1e-4)  # drawn from the seed, not zero
    assert samples.mean(axis=0) == pytest.approx(bias, abs=4 * 0.01 / np.sqrt(4000))
    assert samples.std(axis=0) == pytest.approx(np.full(3, 0.01), rel=0.1)
    assert node.values(IMU_SPECIFIC_FORCE.arbitration_id) == pytest.approx((0.0, 0.0, 9.80665))


def test_orientation_noise_keeps_a_unit_quaternion_near_the_truth(sink: can.BusABC) -> None:
    noise = ImuNoise(0.0, 0.0, 0.0, 0.0, 0.002, 0.005)
    node = ImuNode(SpinningImu(), sink, noise=noise, seed=5)
    node.tick(0)
    q = node.values(IMU_ORIENTATION.arbitration_id)
    truth = SpinningImu().orientation_imu_in_world_wxyz()
    assert float(q @ q) == pytest.approx(1.0)
    angle = 2.0 * np.arccos(min(1.0, abs(float(q @ truth))))
    assert 0.0 < angle < 0.05


def test_each_frame_id_counts_and_wraps_at_sixteen(sink: can.BusABC) -> None:
    tap = Recorder()
    node = FtNode(Sensor.FT_LEFT, ConstantWrench(), sink, tap=tap, timing=NodeTiming(1000.0))
    for tick in range(20):
        node.tick(tick)
    force_counters = [decode(aid, p).counter for aid, p in tap.frames if aid == 0x110]
    assert force_counters == [i % 16 for i in range(20)]


def test_out_of_range_truth_is_sent_saturated(sink: can.BusABC) -> None:
    tap = Recorder()
    wrench = ConstantWrench((0.0, 0.0, 5000.0), (0.0, 0.0, 0.0))
    node = FtNode(Sensor.FT_RIGHT, wrench, sink, noise=FtNoise.off(), tap=tap)
    node.tick(0)
    assert node.saturated_frames == 1
    force = decode(*tap.frames[0])
    assert force.saturated and force.values[2] == pytest.approx(3276.7)


def test_ft_node_must_be_a_force_torque_sensor(sink: can.BusABC) -> None:
    with pytest.raises(SensorSimError, match="not a force/torque sensor"):
        FtNode(Sensor.IMU, ConstantWrench(), sink)


def test_unknown_frame_id_of_a_node_is_named(sink: can.BusABC) -> None:
    node = ImuNode(StillImu(), sink)
    with pytest.raises(SensorSimError, match="0x110"):
        node.values(0x110)


def test_suite_sends_all_seven_frames_per_sample(sink: can.BusABC) -> None:
    tap = Recorder()
    suite = SensorSuite(StillImu(), ConstantWrench(), ConstantWrench(), sink, tap=tap)
    assert suite.tick(0) == 7 and suite.tick(1) == 0
    assert [aid for aid, _ in tap.frames] == [layout.arbitration_id for layout in LAYOUTS]


def test_virtual_channels_are_unique() -> None:
    assert new_virtual_channel() != new_virtual_channel()
