"""RobotSim lockstep bookkeeping, the harness, the assembly from the description, the config."""

from __future__ import annotations

import pytest
from robot_bus_host import TinyHost

from sim_bus.dxl import InProcessTransport
from sim_bus.robot import RobotSim, RobotSimConfig, RobotSimError

LEGS = (
    "right_hip_yaw",
    "right_hip_roll",
    "right_hip_pitch",
    "right_knee",
    "right_ankle_pitch",
    "right_ankle_roll",
    "left_hip_yaw",
    "left_hip_roll",
    "left_hip_pitch",
    "left_knee",
    "left_ankle_pitch",
    "left_ankle_roll",
)


def pelvis_height_m(sim: RobotSim) -> float:
    return float(sim.plant.base_pose()[0][2])


def test_chains_motors_and_wires_come_from_the_description() -> None:
    config = RobotSimConfig(chain_baud_bps=(("arms", 3_000_000),), return_delay_raw=0)
    with RobotSim(config=config) as sim:
        assert list(sim.chains) == ["right_leg", "left_leg", "arms"]
        assert sim.chains["right_leg"].ids() == [1, 2, 3, 4, 5, 6]
        assert sim.chains["arms"].ids() == list(range(13, 21))
        assert sim.chains["left_leg"].baud_bps == 4_000_000
        assert sim.chains["arms"].baud_bps == 3_000_000
        assert sim.devices["right_elbow"].model.name == "M42-10-S260-R"
        assert sim.devices["left_knee"].return_delay_s == 0.0
        assert all(isinstance(t, InProcessTransport) for t in sim.transports.values())
        assert sim.can_channel.startswith("strider-robot-")


def test_advance_runs_whole_milliseconds_and_carries_the_rest() -> None:
    with RobotSim() as sim:
        sim.advance(2_500_000)
        assert (sim.step_count, sim.plant.step_count) == (2, 2)
        sim.advance(500_000)
        assert sim.time_ns == 3_000_000 and sim.timing.steps == 3
        assert all(t.now_s == pytest.approx(0.003) for t in sim.transports.values())
        with pytest.raises(RobotSimError, match="forward"):
            sim.advance(-1)
    with pytest.raises(RobotSimError, match="closed"):
        sim.advance(1_000_000)


def test_harness_holds_until_every_leg_motor_has_torque() -> None:
    with RobotSim(config=RobotSimConfig.noiseless()) as sim:
        host = TinyHost(sim)
        start = pelvis_height_m(sim)
        for joint in LEGS[:-1]:
            host.enable(joint, mode=0)
        sim.advance(200_000_000)
        assert sim.base_held and pelvis_height_m(sim) == pytest.approx(start, abs=1e-4)
        host.enable(LEGS[-1], mode=0)
        sim.advance(5_000_000)
        assert not sim.base_held
        sim.advance(500_000_000)  # zero goal current: nothing holds the robot up any more
        assert pelvis_height_m(sim) < start - 0.1


def test_without_harness_the_limp_robot_falls() -> None:
    with RobotSim(config=RobotSimConfig(hold_base="never")) as sim:
        start = pelvis_height_m(sim)
        sim.advance(500_000_000)
        assert not sim.base_held and pelvis_height_m(sim) < start - 0.1


def test_bricks_terrain_starts_on_the_first_bricks() -> None:
    with (
        RobotSim(config=RobotSimConfig(terrain="bricks")) as bricks,
        RobotSim(config=RobotSimConfig(terrain="flat")) as flat,
    ):
        assert len(bricks.plant.terrain.bricks) > 1
        top = bricks.plant.terrain.start_support_height_m
        assert pelvis_height_m(bricks) == pytest.approx(pelvis_height_m(flat) + top, abs=1e-6)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"baud_bps": 0}, "baud"),
        ({"terrain": "sand"}, "terrain"),
        ({"hold_base": "sometimes"}, "hold_base"),
        ({"gear_efficiency": 1.5}, "gear_efficiency"),
        ({"current_noise_std_a": -1.0}, "noise"),
    ],
)
def test_bad_config_is_refused(changes: dict[str, object], message: str) -> None:
    with pytest.raises(RobotSimError, match=message):
        RobotSimConfig(**changes)  # type: ignore[arg-type]
