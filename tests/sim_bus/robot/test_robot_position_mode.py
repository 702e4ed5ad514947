"""Position mode: the device's own loop drives the plant joint to Goal Position (base held)."""

from __future__ import annotations

import pytest
from robot_bus_host import TinyHost

from protocol import tables
from sim_bus.robot import RobotSim, RobotSimConfig


@pytest.mark.parametrize(("joint", "target_rad"), [("left_knee", 0.9), ("right_hip_pitch", -0.6)])
def test_goal_position_is_reached_by_the_device_loop(joint: str, target_rad: float) -> None:
    with RobotSim(config=RobotSimConfig(hold_base="always"), seed=5) as sim:
        host = TinyHost(sim)
        motor = sim.description.joint(joint).motor
        assert motor is not None
        tick_rad = tables.rad_per_tick(tables.model(motor.model.name).resolution)
        goal_ticks = round(motor.direction * target_rad / tick_rad) + motor.zero_offset_ticks
        host.enable(joint, mode=3)
        assert host.write(joint, "goal_position", goal_ticks) == 0
        sim.advance(5_000_000)
        assert sim.plant.joint(joint).torque_command() != 0.0
        for _ in range(300):  # 1.5 s
            sim.advance(5_000_000)
        assert sim.plant.joint(joint).position() == pytest.approx(target_rad, abs=2e-3)
        assert abs(host.read(joint, "present_position") - goal_ticks) < 2e-3 / tick_rad
        assert abs(sim.plant.joint(joint).velocity()) < 0.01
        assert sim.base_held  # the other leg motors still have torque off
