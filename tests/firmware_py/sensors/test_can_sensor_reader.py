"""The firmware's CAN sensor reader on a virtual bus fed by the emulated sensor nodes."""

from __future__ import annotations

import gc
import struct
import sys
from collections.abc import Iterator
from types import SimpleNamespace

import can
import numpy as np
import pytest

from firmware_py.sensors import NEVER, CanSensorReader, ReaderConfig
from protocol.can import LAYOUTS, Sensor, decode, encode, frame_crc
from sim_bus.sensors import (
    ConstantWrench,
    SensorSuite,
    SensorSuiteConfig,
    StillImu,
    new_virtual_channel,
)

TICKS_PER_CYCLE = 5  # 1 kHz physics, 200 Hz control


class Link:
    """Sensor nodes on one virtual bus, the reader on another bus of the same channel."""

    def __init__(
        self, config: ReaderConfig | None = None, left: ConstantWrench | None = None
    ) -> None:
        channel = new_virtual_channel("test-reader")
        self.sim_bus = can.Bus(interface="virtual", channel=channel)
        self.reader = CanSensorReader(can.Bus(interface="virtual", channel=channel), config)
        self.sent: dict[int, bytes] = {}
        self.suite = SensorSuite(
            StillImu(),
            left or ConstantWrench(),
            ConstantWrench((1.0, 2.0, 300.0), (0.5, -0.5, 0.1)),
            self.sim_bus,
            SensorSuiteConfig(seed=21),
            tap=self.sent.__setitem__,
        )
        self.tick = 0

    def cycles(self, count: int, first: int, sensors: bool = True) -> None:
        for cycle in range(first, first + count):
            if sensors:
                for _ in range(TICKS_PER_CYCLE):
                    self.suite.tick(self.tick)
                    self.tick += 1
            self.reader.update(cycle)

    def close(self) -> None:
        self.reader.bus.shutdown()
        self.sim_bus.shutdown()


@pytest.fixture
def link() -> Iterator[Link]:
    made = Link()
    yield made
    made.close()


def test_frames_are_drained_into_state_exactly_as_sent(link: Link) -> None:
    link.cycles(3, first=0)
    state = link.reader.state
    assert state.frames_received.tolist() == [8] * len(LAYOUTS)  # 500 Hz x 15 ms = 7.5 -> 8
    targets = [state.target(layout) for layout in LAYOUTS]
    for layout, target in zip(LAYOUTS, targets, strict=True):
        assert (
            tuple(target) == decode(layout.arbitration_id, link.sent[layout.arbitration_id]).values
        )
    assert state.force_in_sensor_n[1] == pytest.approx((1.0, 2.0, 300.0), abs=3.0)
    assert state.specific_force_in_imu_m_s2[2] == pytest.approx(9.80665, abs=0.3)
    assert not state.stale.any() and not state.sensor_stale.any()
    assert state.cycles_since_good.tolist() == [0] * len(LAYOUTS)
    for counts in (state.crc_errors, state.counter_jumps, state.invalid_frames):
        assert not counts.any()


def test_before_any_frame_everything_is_stale(link: Link) -> None:
    link.reader.update(0)
    state = link.reader.state
    assert state.stale.all() and state.sensor_stale.all()
    assert (state.last_good_cycle == NEVER).all()


def test_stale_after_the_configured_cycles_without_frames(link: Link) -> None:
    link.cycles(5, first=0)
    state = link.reader.state
    ages = []
    for cycle in range(5, 9):
        link.reader.update(cycle)
        ages.append((int(state.cycles_since_good[0]), bool(state.stale[0])))
    # Last good frames at cycle 4; stale_after_cycles = 2: stale from the third empty cycle.
    assert ages == [(1, False), (2, False), (3, True), (4, True)]
    assert state.sensor_stale.all()
    link.cycles(1, first=9)
    assert not state.stale.any()


def test_a_corrupted_frame_is_counted_as_crc_error_and_ignored(link: Link) -> None:
    link.cycles(1, first=0)
    before = link.reader.state.angular_velocity_in_imu_rad_s.copy()
    link.suite.faults[Sensor.IMU].corrupt_next(1, arbitration_id=0x100)
    link.suite.tick(6)  # one sample (an even tick), its gyro frame corrupted
    link.reader.update(1)
    state = link.reader.state
    assert state.crc_errors.tolist() == [1, 0, 0, 0, 0, 0, 0]
    assert np.array_equal(state.angular_velocity_in_imu_rad_s, before)
    assert state.last_good_cycle[0] == 0 and state.last_good_cycle[1] == 1


def test_lost_frames_show_as_a_counter_jump(link: Link) -> None:
    link.cycles(2, first=0)
    link.suite.faults[Sensor.FT_LEFT].drop_next(3, arbitration_id=0x110)
    link.cycles(4, first=2)
    state = link.reader.state
    assert state.counter_jumps.tolist() == [0, 0, 0, 1, 0, 0, 0]
    assert state.frames_lost.tolist() == [0, 0, 0, 3, 0, 0, 0]


def test_a_frozen_counter_is_discarded_and_goes_stale(link: Link) -> None:
    link.cycles(2, first=0)
    link.suite.faults[Sensor.FT_RIGHT].freeze_counter(arbitration_id=0x121)
    link.cycles(4, first=2)
    state = link.reader.state
    assert state.counter_repeats[6] > 0 and state.counter_repeats[:6].sum() == 0
    assert state.stale.tolist() == [False] * 6 + [True]
    assert state.sensor_stale.tolist() == [False, False, True]
    assert state.counter_jumps[6] == 0


def test_malformed_and_foreign_frames_are_counted(link: Link) -> None:
    reader, bus = link.reader, link.sim_bus
    head = struct.pack("<hhhB", 0, 0, 0, 0x80)  # reserved status bit set, CRC right
    payload = head + bytes([frame_crc(0x101, head)])
    bus.send(can.Message(arbitration_id=0x101, data=payload, is_extended_id=False))
    bus.send(can.Message(arbitration_id=0x555, data=bytes(8), is_extended_id=False))
    bus.send(can.Message(arbitration_id=0x100, data=bytes(8), is_extended_id=True))
    assert reader.update(0) == 3
    state = reader.state
    assert state.invalid_frames.tolist() == [0, 1, 0, 0, 0, 0, 0]
    assert state.frames_received.tolist() == [0, 1, 0, 0, 0, 0, 0]
    assert state.foreign_frames[0] == 2
    assert state.stale.all()  # nothing good arrived


def test_saturated_frames_are_flagged() -> None:
    link = Link(left=ConstantWrench((0.0, 0.0, 9000.0)))
    try:
        link.cycles(1, first=0)
        state = link.reader.state
        assert state.saturated.tolist() == [False, False, False, True, False, False, False]
        assert state.saturated_frames[3] == 3
        assert state.force_in_sensor_n[0][2] == pytest.approx(3276.7)
    finally:
        link.close()


def test_one_drain_handles_at_most_its_budget() -> None:
    link = Link(ReaderConfig(max_frames_per_cycle=4))
    try:
        link.suite.tick(0)  # 7 frames
        assert link.reader.update(0) == 4
        assert link.reader.update(1) == 3
        assert link.reader.update(2) == 0
    finally:
        link.close()


def _robot() -> SimpleNamespace:
    def ft() -> SimpleNamespace:
        return SimpleNamespace(force_n=np.zeros(3), torque_nm=np.zeros(3), last_update_cycle=-1)

    imu = SimpleNamespace(
        gyro_rad_s=np.zeros(3),
        accel_m_s2=np.zeros(3),
        quaternion_wxyz=np.zeros(4),
        last_update_cycle=-1,
    )
    return SimpleNamespace(sensors=SimpleNamespace(imu=imu, ft_left=ft(), ft_right=ft()))


def test_drain_fills_the_runtime_sensor_state(link: Link) -> None:
    robot = _robot()
    link.reader.drain(robot, 0)
    assert robot.sensors.imu.last_update_cycle == -1  # nothing yet
    link.cycles(1, first=0)
    link.suite.faults[Sensor.FT_LEFT].drop_next(100, arbitration_id=0x111)
    for _ in range(TICKS_PER_CYCLE):
        link.suite.tick(link.tick)
        link.tick += 1
    link.reader.drain(robot, 1)
    state, sensors = link.reader.state, robot.sensors
    assert np.array_equal(sensors.imu.gyro_rad_s, state.angular_velocity_in_imu_rad_s)
    assert np.array_equal(sensors.imu.quaternion_wxyz, state.orientation_imu_in_world_wxyz)
    assert np.array_equal(sensors.ft_right.force_n, state.force_in_sensor_n[1])
    assert np.array_equal(sensors.ft_left.torque_nm, state.torque_in_sensor_nm[0])
    assert sensors.imu.last_update_cycle == 1 and sensors.ft_right.last_update_cycle == 1
    assert sensors.ft_left.last_update_cycle == 0  # its torque frame stopped after cycle 0


def _one_sample_per_cycle(bus: can.BusABC) -> list[list[can.Message]]:
    """Pre-encoded frames of 16 samples (counters 0..15), one sample to send per cycle."""
    samples = []
    for counter in range(16):
        frames = []
        for layout in LAYOUTS:
            values = (0.25, -0.5, 0.75, 0.5)[: 4 if layout.stream == 2 else 3]
            payload = bytearray(encode(layout, values, counter)[0])
            frames.append(
                can.Message(
                    arbitration_id=layout.arbitration_id, data=payload, is_extended_id=False
                )
            )
        samples.append(frames)
    return samples


def test_received_messages_are_the_only_allocation_and_they_are_freed(link: Link) -> None:
    samples = _one_sample_per_cycle(link.sim_bus)
    robot = _robot()
    send, drain = link.sim_bus.send, link.reader.drain

    def cycles(first: int, count: int) -> None:
        for cycle in range(first, first + count):
            for message in samples[cycle % 16]:
                send(message)
            drain(robot, cycle)

    cycles(0, 300)  # warm-up
    gc.collect()
    gc.freeze()
    cycles(300, 100)  # refill the interpreter's free lists that collect() emptied
    start = sys.getallocatedblocks()
    cycles(400, 1_000)
    growth_1k = sys.getallocatedblocks() - start
    start = sys.getallocatedblocks()
    cycles(1_400, 10_000)
    growth_10k = sys.getallocatedblocks() - start
    gc.unfreeze()
    state = link.reader.state
    assert state.frames_received.tolist() == [11_400] * len(LAYOUTS)
    assert not (state.counter_jumps.any() or state.counter_repeats.any() or state.stale.any())
    # 70 000 frames in the 10 000 cycles: any per-frame or per-cycle leak would show.
    assert growth_10k < 500 and growth_10k <= growth_1k + 100, (growth_1k, growth_10k)


def test_python_can_allocates_a_few_blocks_per_message(link: Link) -> None:
    """What the allocation test allows: the virtual bus copies each sent Message (deepcopy)."""
    link.cycles(10, first=0)
    held: list[can.Message | None] = [None] * 700
    gc.collect()
    start = sys.getallocatedblocks()
    for tick in range(0, 200, 2):  # 100 samples of 7 frames
        link.suite.tick(tick)
    for index in range(700):
        held[index] = link.reader.bus.recv(0)
    per_message = (sys.getallocatedblocks() - start) / 700
    assert all(message is not None for message in held)
    assert 1.0 <= per_message <= 8.0, per_message


def _vector_frame(layout_index: int, values: tuple[float, float, float], counter: int) -> bytes:
    return encode(LAYOUTS[layout_index], values, counter)[0]


def test_several_frames_of_a_stream_in_one_drain_leave_the_last_good_one(link: Link) -> None:
    """Values, last good cycle and saturation are the newest good frame's; every frame is
    counted (received, saturated) in between, and a bad newest frame does not count."""
    gyro = LAYOUTS[0]
    frames = [
        _vector_frame(0, (0.1, 0.2, 0.3), 1),
        _vector_frame(0, (40.0, 0.0, 0.0), 2),  # saturated (+-32.767 rad/s)
        _vector_frame(0, (-0.5, 0.25, 1.0), 3),
    ]
    corrupt = bytearray(_vector_frame(0, (9.0, 9.0, 9.0), 4))
    corrupt[0] ^= 0x01
    for data in (*frames, bytes(corrupt)):
        link.sim_bus.send(can.Message(arbitration_id=gyro.arbitration_id, data=data,
                                      is_extended_id=False))  # fmt: skip
    assert link.reader.update(5) == 4
    state = link.reader.state
    assert state.angular_velocity_in_imu_rad_s.tolist() == list(
        decode(gyro.arbitration_id, frames[2]).values
    )
    assert state.frames_received[0] == 4 and state.crc_errors[0] == 1
    assert state.saturated_frames[0] == 1 and not state.saturated[0]
    assert state.last_good_cycle[0] == 5 and state.last_counter[0] == 3


def test_drain_copies_into_arrays_of_another_kind_too(link: Link) -> None:
    """The byte copies need float64 arrays of the state's shapes; others get np.copyto's."""
    robot, other = _robot(), _robot()
    other.sensors.imu.gyro_rad_s = np.zeros(3, dtype=np.float32)
    link.cycles(2, first=0)
    link.reader.drain(robot, 2)
    link.reader.drain(other, 2)
    assert link.reader._views is False  # the second robot could not take byte copies
    state = link.reader.state
    assert robot.sensors.imu.gyro_rad_s.tolist() == state.angular_velocity_in_imu_rad_s.tolist()
    assert np.allclose(other.sensors.imu.gyro_rad_s, state.angular_velocity_in_imu_rad_s)
    assert other.sensors.ft_right.torque_nm.tolist() == state.torque_in_sensor_nm[1].tolist()
