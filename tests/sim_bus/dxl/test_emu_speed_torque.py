"""The emulated motor's speed-torque line (``DeviceConfig.speed_torque_limit``)."""

from __future__ import annotations

import pytest
from test_emu_motor_model import QUIET, PlantJoint, torque_mode

from protocol import tables
from sim_bus.dxl import Device, DeviceConfig, DxlSimError

LIMITED = DeviceConfig(current_noise_a=0.0, voltage_noise_v=0.0, speed_torque_limit=True)
LINE = tables.model("H54-200-S500-R").speed_torque
KT = 4.81
W0 = LINE.no_load_speed_rad_s  # 33.1 rpm: 3.466 rad/s
AMPS_PER_LSB = 33.0 / 2048


def limited_device(velocity_rad_s: float, goal: int) -> tuple[Device, PlantJoint]:
    device = Device("H54-200-S500-R", 1, config=LIMITED)
    plant = PlantJoint()
    plant.w = velocity_rad_s
    device.attach_joint(plant)
    device.memory.set("torque_limit", 1860)
    torque_mode(device, goal)
    return device, plant


def test_at_rest_the_current_limit_binds_not_the_line() -> None:
    device, plant = limited_device(0.0, 1000)
    device.advance(0.002)
    assert plant.torques == pytest.approx([KT * 1000 * AMPS_PER_LSB] * 2)


def test_near_no_load_speed_the_torque_toward_the_motion_falls_to_the_line() -> None:
    w = 3.2  # rad/s, under the 3.466 rad/s no-load speed
    device, plant = limited_device(w, 1000)
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(LINE.gradient_nm_s_per_rad * (W0 - w), rel=1e-3)
    device.motor.refresh()  # Present Current reports what flowed, not the goal
    assert device.memory.get("present_current") == round(plant.torques[-1] / KT / AMPS_PER_LSB)


def test_braking_keeps_its_current_and_past_no_load_speed_only_braking_is_left() -> None:
    device, plant = limited_device(3.0, -1000)  # against the motion: the back-EMF helps
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(KT * -1000 * AMPS_PER_LSB)
    device, plant = limited_device(4.0, 0)  # over-speed: the motor brakes even at zero goal
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(LINE.gradient_nm_s_per_rad * (W0 - 4.0),
                                              rel=1e-3)


def test_a_held_current_is_bounded_again_once_the_joint_speeds_up() -> None:
    device, plant = limited_device(0.0, 300)
    device.advance(0.010)  # constant current at rest: held steps
    assert device.motor.thermal.held_dt_s  # holding
    plant.w = 3.3  # the line leaves 3.6 A of the 4.8 A held
    device.advance(0.001)  # one lockstep step: the device's own held fast path
    assert plant.torques[-1] == pytest.approx(LINE.gradient_nm_s_per_rad * (W0 - 3.3),
                                              rel=1e-3)


def test_without_the_limit_the_motor_gives_its_current_at_any_speed() -> None:
    device = Device("H54-200-S500-R", 1, config=QUIET)
    assert not device.motor.speed_limited
    assert Device("H54-200-S500-R", 2, config=LIMITED).motor.speed_limited
    plant = PlantJoint()
    plant.w = 6.0
    device.attach_joint(plant)
    torque_mode(device, 500)
    device.advance(0.001)
    assert plant.torques[-1] == pytest.approx(KT * 500 * AMPS_PER_LSB)


def test_a_model_without_a_line_cannot_be_emulated_with_the_limit() -> None:
    config = DeviceConfig(torque_constant_nm_per_a=3.0, speed_torque_limit=True)
    with pytest.raises(DxlSimError, match="L54-50-S500-R: speed_torque_limit is on"):
        Device("L54-50-S500-R", 1, config=config)
