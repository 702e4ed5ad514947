"""The parts of ``strider sim walk`` that need no walk: the Torque Limit scale, the wire meter,
the gated stages, the push text, the Table I cells and the sweep's ratios."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from firmware_py.busmaster import BusMasterConfig
from firmware_py.busmaster.layout import chain_layouts
from firmware_py.lipsim.config import Push
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.joint import motor_current_limits_a
from protocol.dxl import build_ping
from protocol.robot import load_robot_description
from sim_bus.dxl import InProcessTransport, build_chains, parse_motors
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.result import push_text
from tools.sim_walk.run import current_limit_scale
from tools.sim_walk.stages import WalkingStageFactory
from tools.sim_walk.sweep import SimSweepCell, at_search_top, ratio_summary
from tools.sim_walk.table1 import WalkOutcome, cell
from tools.sim_walk.wire import MeteredTransport


def test_the_motors_torque_limit_lets_through_every_current_the_joint_loop_commands() -> None:
    description = load_robot_description()
    walking = WalkingConfig()
    scale = current_limit_scale(description, walking)
    joint_loop = motor_current_limits_a(description, walking.joints.current_limit_scale)
    for layout in chain_layouts(description, BusMasterConfig(current_limit_scale=scale)):
        for motor in layout.motors:
            # The register is capped at its maximum (3 x the default on the PRO-R legs).
            assert motor.current_limit_a >= min(joint_loop[motor.joint_index], 29.0) - 0.05
    default = chain_layouts(description, BusMasterConfig())
    hip_roll = next(m for layout in default for m in layout.motors
                    if description.joint_names[m.joint_index] == "left_hip_roll")
    assert hip_roll.current_limit_a < joint_loop[hip_roll.joint_index] / 1.5  # why it matters


def test_the_wire_meter_sums_the_wire_time_of_the_writes_and_starts_again() -> None:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1"), seed=1)
    meter = MeteredTransport(InProcessTransport(chain))
    ping = bytes(build_ping(1))
    meter.write(ping)
    first = meter.inner.last_wire_time_s
    meter.write(ping)
    assert first > 0.0
    assert math.isclose(meter.take(), 2 * first)
    assert meter.take() == 0.0


def test_the_gated_stages_stand_until_the_switch_then_walk_and_refresh_the_plan() -> None:
    description = load_robot_description()
    factory = WalkingStageFactory(WalkingConfig(), 0.05, capacity=8)
    stages = factory(description, None)  # type: ignore[arg-type]
    built = factory.built
    assert built is not None
    state = RobotState.create(len(description.joint_names), 3)
    state.joints.position_rad[:] = description.standing_positions()
    state.sensors.ft_left.force_n[2] = state.sensors.ft_right.force_n[2] = 220.0
    state.estimate.com_position_in_world_m[:] = (0.0, 0.0, 0.70)
    command = JointCommand.create(len(description.joint_names))
    stages.planner.plan(state, state.plan)
    stages.controller.compute(state, command, 0.005)
    assert not built.planner.schedule.started and built.gated_controller.walk_cycles == 0
    built.switch.walking = True
    state.time_ns = 5_000_000
    stages.planner.plan(state, state.plan)
    stages.controller.compute(state, command, 0.005)
    assert built.planner.schedule.started and built.gated_controller.walk_cycles == 1
    assert built.gated_controller.compute_ns[0] > 0
    assert np.all(np.isfinite(command.goal_current_a))
    # The targets were written by the walking planner: its footholds, not the standing plan's.
    assert tuple(state.plan.next_foothold_in_world_m) != (0.0, 0.0)


def test_push_text_is_the_push_spec_syntax() -> None:
    assert push_text(Push(100.0, 0.0, 0.1, step=3, phase=0.5)) == "100@s3:0.5:0/0.1"
    assert push_text(Push(50.0, math.pi, 0.2, start_time_s=2.0)) == "50@2:180/0.2"


def test_a_table_cell_averages_the_survivors_and_counts_the_falls() -> None:
    walks = [WalkOutcome("fixed", 50.0, 0.3, 0, False, 11, 0.05, 0.02, 0.55),
             WalkOutcome("fixed", 50.0, 0.6, 0, False, 11, 0.07, 0.04, 0.57),
             WalkOutcome("fixed", 50.0, 0.6, 1, True, 4, 0.30, 0.20, None)]
    c = cell(50.0, walks)
    assert c.walks == 3 and c.fell == 1
    assert math.isclose(c.rms_cop_error_m, 0.06) and math.isclose(c.pushed_step_s, 0.56)
    assert math.isclose(c.rms_cop_command_error_m, 0.03)
    assert cell(0.0, walks[2:]).rms_cop_error_m is None
    assert cell(0.0, walks[2:]).rms_cop_command_error_m is None


def test_the_sweep_ratio_leaves_out_cells_where_fixed_survives_nothing() -> None:
    cells = (SimSweepCell(0.0, 0.5, 100.0, 150.0, 8), SimSweepCell(90.0, 0.5, 0.0, 50.0, 8),
             SimSweepCell(180.0, 0.5, 50.0, 50.0, 8))
    summary = ratio_summary(cells)
    assert math.isclose(summary["optimized_over_fixed_mean"], 1.25)
    assert math.isclose(summary["optimized_over_fixed_sagittal_mean"], 1.25)


def test_a_limit_at_the_search_top_is_marked_as_a_lower_bound() -> None:
    from tools.commands.sim_sweep import limit_text

    assert at_search_top(SimSweepCell(0.0, 0.5, 400.0, 150.0, 6), 400.0)
    assert at_search_top(SimSweepCell(0.0, 0.5, 100.0, 400.0, 6), 400.0)
    assert not at_search_top(SimSweepCell(0.0, 0.5, 375.0, 150.0, 6), 400.0)
    assert limit_text(400.0, 400.0) == "400+" and limit_text(225.0, 400.0) == "225"
    assert limit_text(-1.0, 400.0) == "-1"


@pytest.mark.parametrize("realistic", [False, True])
def test_the_controller_model_matches_the_plant_rotors(realistic: bool) -> None:
    description = load_robot_description()
    factory = WalkingStageFactory(WalkingConfig(), 0.05, capacity=8, realistic_rotors=realistic)
    factory(description, None)  # type: ignore[arg-type]
    assert factory.built is not None
    model = factory.built.controller.model.model
    # Corrected plant: the firmware's armature model; lumped plant: no armature (the reflected
    # inertia is in the links instead).
    assert bool(np.any(model.armature > 0.0)) is realistic


def test_corrected_rotors_turn_on_the_plant_correction_and_nothing_else() -> None:
    base = SimWalkConfig()
    corrected = base.with_corrected_rotors()
    assert corrected.sim.plant.rotor_momentum_correction
    assert not base.sim.plant.rotor_momentum_correction
    assert dataclasses.replace(corrected.sim.plant, rotor_momentum_correction=False) \
        == base.sim.plant


class CapturedConfigError(Exception):
    """Raised by the fakes below with the config the command built."""


@pytest.mark.parametrize(("argv", "module", "function"), [
    (["sim", "table1", "--rotors", "corrected"], "tools.sim_walk.table1", "make_table1"),
    (["sim", "sweep", "--rotors", "corrected"], "tools.sim_walk.sweep", "run_sweep"),
])
def test_table1_and_sweep_walk_on_the_rotors_asked_for(
        monkeypatch: pytest.MonkeyPatch, argv: list[str], module: str, function: str) -> None:
    import importlib

    from tools import cli

    def capture(config, *args, **kwargs):
        raise CapturedConfigError(config)

    monkeypatch.setattr(importlib.import_module(module), function, capture)
    with pytest.raises(CapturedConfigError) as caught:
        cli.main(argv)
    assert caught.value.args[0].walk.rotors == "corrected"
    with pytest.raises(CapturedConfigError) as caught:
        cli.main(argv[:2])
    assert caught.value.args[0].walk.rotors == "lumped"
