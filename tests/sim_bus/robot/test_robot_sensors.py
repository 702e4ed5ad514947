"""Sensors: after advance, the IMU and both F/T frames on sim.can_channel decode to the plant's
truth within the frame resolution (noise off)."""

from __future__ import annotations

import can
import numpy as np

from protocol.can import LAYOUT_BY_ID, Sensor, decode
from sim_bus.robot import RobotSim, RobotSimConfig


def drain(bus: can.BusABC) -> dict[int, tuple[float, ...]]:
    """The last decoded values of every frame waiting on ``bus``, by arbitration ID."""
    out = {}
    while (message := bus.recv(0.0)) is not None:
        out[message.arbitration_id] = decode(message.arbitration_id, message.data).values
    return out


def half_lsb(arbitration_id: int) -> np.ndarray:
    return np.array([f.lsb for f in LAYOUT_BY_ID[arbitration_id].fields]) / 2 + 1e-9


def within_resolution(values: tuple[float, ...], truth: np.ndarray, arbitration_id: int) -> bool:
    """Every decoded value within half an LSB of the truth (rounding to the frame's grid)."""
    return bool(np.all(np.abs(np.subtract(values, truth)) <= half_lsb(arbitration_id)))


def test_frames_decode_to_the_plant_truth() -> None:
    config = RobotSimConfig.noiseless(hold_base="never")
    with (
        RobotSim(config=config, seed=2) as sim,
        can.Bus(interface="virtual", channel=sim.can_channel) as bus,
    ):
        sim.advance(300_000_000)  # the robot falls: every signal is far from zero
        drain(bus)
        sim.advance(2_000_000)  # one 500 Hz sample of every frame, of the state now
        frames = drain(bus)
        assert sorted(frames) == sorted(LAYOUT_BY_ID)
        imu = sim.plant.imu()
        assert within_resolution(frames[0x100], imu.angular_velocity_in_imu_rad_s, 0x100)
        assert within_resolution(frames[0x101], imu.specific_force_in_imu_m_s2, 0x101)
        x, y, z, w = imu.quaternion_imu_to_world_xyzw
        truth_wxyz = np.array([w, x, y, z])
        sign = np.sign(np.dot(frames[0x102], truth_wxyz))
        assert np.max(np.abs(sign * np.asarray(frames[0x102]) - truth_wxyz)) < 1e-4
        assert np.linalg.norm(imu.angular_velocity_in_imu_rad_s) > 0.01
        for side, force_id in (("left", 0x110), ("right", 0x120)):
            force, torque = sim.plant.ft_wrench(side)
            assert within_resolution(frames[force_id], force, force_id)
            assert within_resolution(frames[force_id + 1], torque, force_id + 1)
            assert np.linalg.norm(force) > 1.0, side


def test_every_sensor_sends_at_its_rate_from_the_start() -> None:
    """Held at the spawn pose, torque off: 5 samples in 10 ms at 500 Hz; a level IMU reads +g."""
    with (
        RobotSim(config=RobotSimConfig.noiseless(), seed=0) as sim,
        can.Bus(interface="virtual", channel=sim.can_channel) as bus,
    ):
        sim.advance(10_000_000)
        frames = drain(bus)
        assert frames[0x101][2] > 9.7
        assert sim.sensors.imu.frames_sent == 3 * 5
        assert {LAYOUT_BY_ID[i].sensor for i in frames} == set(Sensor)
