"""The motor inside an emulated device: current, torque, loops, sensors, thermal model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from protocol import tables
from sim_bus.dxl import Device, DeviceConfig, DxlSimError, JointModel, JointModelConfig

QUIET = DeviceConfig(current_noise_a=0.0, voltage_noise_v=0.0)


class PlantJoint:
    """A stand-in for a physics-plant joint: records torques, moves only when told."""

    def __init__(self, position_rad: float = 0.0) -> None:
        self.q, self.w = position_rad, 0.0
        self.torques: list[float] = []

    def apply_torque(self, torque_nm: float) -> None:
        self.torques.append(torque_nm)

    def position(self) -> float:
        return self.q

    def velocity(self) -> float:
        return self.w


def torque_mode(device: Device, goal: int) -> None:
    mem = device.memory
    mem.set("operating_mode", 0)
    mem.set("torque_enable", 1)
    mem.set(device.model.goal_current_name, goal)


def test_joint_model_inertia_friction_and_stiction() -> None:
    cfg = JointModelConfig(rotor_inertia_kgm2=1e-5, gear_ratio=100.0, load_inertia_kgm2=0.1)
    assert cfg.inertia_kgm2 == pytest.approx(0.2)
    joint = JointModel(cfg)
    joint.apply_torque(0.2)  # below the 0.3 N m Coulomb friction
    for _ in range(1000):
        joint.step(1e-3)
    assert (joint.position(), joint.velocity()) == (0.0, 0.0)
    joint.apply_torque(2.3)  # 2 N m net: w(t) = 2/b (1 - exp(-b t / J)), b = 0.5
    for _ in range(1000):
        joint.step(1e-3)
    assert joint.velocity() == pytest.approx(4.0 * (1 - math.exp(-2.5)), rel=2e-3)


def test_torque_mode_current_torque_and_plant_joint() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET)
    plant = PlantJoint(0.25)
    device.attach_joint(plant)
    torque_mode(device, 100)
    device.advance(0.003)
    amps = 100 * 33.0 / 2048
    assert plant.torques == pytest.approx([4.81 * amps] * 3)
    assert plant.q == 0.25  # the plant, not the motor, integrates its joint
    device.motor.refresh()
    assert device.memory.get("present_current") == 100
    assert device.memory.get("present_position") == round(0.25 * 501923 / (2 * math.pi))


def test_current_is_clamped_by_torque_limit_and_scaled_by_efficiency() -> None:
    device = Device("H54-200-S500-R", 1, config=DeviceConfig(gear_efficiency=0.5))
    plant = PlantJoint()
    device.attach_joint(plant)
    device.memory.set("torque_limit", 50)
    torque_mode(device, 600)
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(0.5 * 4.81 * 50 * 33.0 / 2048)


def test_p_series_current_mode_is_in_milliamps() -> None:
    device = Device("PH54-200-S500-R", 1, config=QUIET)
    plant = PlantJoint()
    device.attach_joint(plant)
    torque_mode(device, 1500)
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(4.81 * 1.5)


@pytest.mark.parametrize("model", ["H54-200-S500-R", "PH54-200-S500-R", "H42-20-S300-R"])
def test_position_mode_reaches_the_goal_and_stops_moving(model: str) -> None:
    device = Device(model, 1, config=QUIET)
    resolution = tables.model(model).resolution
    goal = resolution // 8  # 45 degrees
    device.memory.set("torque_enable", 1)
    device.memory.set("goal_position", goal)
    device.advance(0.1)
    device.motor.refresh()
    assert device.memory.get("moving") == 1
    device.advance(2.0)
    device.motor.refresh()
    assert abs(device.memory.get("present_position") - goal) <= resolution // 2000
    assert device.memory.get("moving") == 0


def test_velocity_mode_tracks_goal_velocity() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET)
    device.memory.set("operating_mode", 1)
    device.memory.set("torque_enable", 1)
    device.memory.set("goal_velocity", 4793)  # ~1 rad/s
    device.advance(1.0)
    assert device.joint.velocity() == pytest.approx(4793 * 0.00199234 * 2 * math.pi / 60, rel=0.02)


def test_pro_r_profile_limits_the_speed() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET)
    mem = device.memory
    mem.set("torque_enable", 1)
    mem.set("goal_velocity", 2000)  # ~0.42 rad/s cap
    mem.set("goal_acceleration", 2)
    mem.set("goal_position", 100000)
    peak = 0.0
    for _ in range(300):
        device.advance(0.01)
        peak = max(peak, device.joint.velocity())
    cap = 2000 * device.model.si_scale("goal_velocity")
    assert 0.8 * cap < peak < 1.1 * cap
    device.motor.refresh()
    assert mem.get("moving") == 1


def test_encoder_quantisation_and_homing_offset() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET)
    tick = 2 * math.pi / 501923
    device.joint.reset(1000.4 * tick)
    device.memory.set("homing_offset", -7)
    device.motor.refresh()
    assert device.memory.get("present_position") == 1000 - 7


def test_current_noise_is_seeded_with_the_configured_spread() -> None:
    def samples(seed: int) -> np.ndarray:
        device = Device("PH54-200-S500-R", 1, rng=np.random.default_rng(seed))
        out = []
        for _ in range(2000):
            device.motor.refresh()
            out.append(device.memory.get("present_current"))
        return np.array(out)

    first = samples(5)
    assert np.array_equal(first, samples(5))
    assert first.std() == pytest.approx(16.0, rel=0.1)  # 0.016 A in 1 mA LSBs


def test_heating_latches_overheating_with_an_alert() -> None:
    config = DeviceConfig(thermal_time_constant_s=0.5, current_noise_a=0.0)
    device = Device("H54-200-S500-R", 1, config=config, joint=PlantJoint())
    device.memory.set("temperature_limit", 40)
    torque_mode(device, 577)  # 9.3 A: +50 degC steady
    device.advance(3.0)
    device.motor.refresh()
    assert device.memory.get("present_temperature") > 70
    assert device.hardware_error_status == 0x04  # overheating, outside Shutdown 58
    assert device.ping().error == 0x80
    assert device.torque_on


def test_voltage_sags_with_current() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET, joint=PlantJoint())
    torque_mode(device, 600)
    device.advance(0.002)
    device.motor.refresh()
    volts = 24.0 - 0.05 * 600 * 33.0 / 2048
    assert device.memory.get("present_input_voltage") == round(volts * 10)


def test_pwm_mode_stand_in() -> None:
    device = Device("PH54-200-S500-R", 1, config=QUIET)
    plant = PlantJoint()
    device.attach_joint(plant)
    device.memory.set("operating_mode", 16)
    device.memory.set("torque_enable", 1)
    device.memory.set("goal_pwm", 1004)  # half of PWM Limit 2009
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(4.81 * 22.74 * 1004 / 2009)


def test_whole_control_steps_and_unknown_constants() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET, joint=PlantJoint())
    torque_mode(device, 10)
    device.advance(0.0004)
    assert device.joint.torques == []  # type: ignore[attr-defined]
    device.advance(0.0006)
    assert len(device.joint.torques) == 1  # type: ignore[attr-defined]
    with pytest.raises(DxlSimError, match="L54-50-S500-R"):
        Device("L54-50-S500-R", 1)
    given = Device("L54-50-S500-R", 1, config=DeviceConfig(torque_constant_nm_per_a=3.0))
    assert given.motor.kt == 3.0


def test_device_config_is_validated() -> None:
    with pytest.raises(DxlSimError, match=r"gear_efficiency=1\.5"):
        DeviceConfig(gear_efficiency=1.5)
    with pytest.raises(DxlSimError, match="control_rate_hz=0"):
        DeviceConfig(control_rate_hz=0)
