"""The whole-stack must-shows of the paper's experiment (slow): 11 steps of 0.15 m on the bricks
through the buses, the CAN sensors, the runtime and the state estimator, every step landing on
its brick (sole centre within 2 cm of the brick's), no fall, in both timing modes, and no
landing that throws the robot off its feet for more than a cycle per step on average; a 100 N
push forward at mid single support of step 3 survived with optimized timing by a shorter step,
a backward pull by a longer one.

On seeds 0-4 (the walk's default configuration, `tools.sim_walk.config`: the emulated motors on
their speed-torque line, a 4 cm swing apex), December 2026: both timing modes walk all 11 steps
on every seed, every landing within 17.7 mm of its brick, 0-6 unloaded cycles a walk. These
tests run seed 0.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from firmware_py.lipsim.config import Push, Timing
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.run import run_sim_walk

LANDING_TOLERANCE_M = 0.02
#: Cycles of the walk with the feet carrying under a third of the weight: one per landing.
MAX_UNLOADED_CYCLES = 11


def walk(timing: Timing, *pushes: Push):
    config = dataclasses.replace(SimWalkConfig().with_timing(timing), pushes=pushes,
                                 telemetry=False)
    return run_sim_walk(config).result


@pytest.mark.slow
@pytest.mark.parametrize("timing", [Timing.FIXED, Timing.OPTIMIZED])
def test_eleven_steps_on_the_bricks_through_the_whole_stack(timing: Timing) -> None:
    r = walk(timing)
    assert not r.fell, r.fall_reason
    assert r.steps_taken == 11 and len(r.landing_errors_m) == 11
    assert r.max_landing_error_m < LANDING_TOLERANCE_M
    assert r.unloaded_cycles <= MAX_UNLOADED_CYCLES
    assert r.motor_speed_torque_limit  # on motors that keep to their speed-torque line


@pytest.mark.slow
def test_a_forward_push_at_step_3_shortens_that_step_a_backward_pull_lengthens_it() -> None:
    plain = walk(Timing.OPTIMIZED)
    pushed = walk(Timing.OPTIMIZED, Push(100.0, 0.0, 0.1, step=3, phase=0.5))
    pulled = walk(Timing.OPTIMIZED, Push(100.0, math.pi, 0.1, step=3, phase=0.5))
    for r in (plain, pushed, pulled):
        assert r.survived, r.fall_reason
    assert pushed.step_durations_s[2] < plain.step_durations_s[2] - 0.02
    assert pulled.step_durations_s[2] > plain.step_durations_s[2] + 0.02
    assert pushed.push_detection_latencies_s[0] is not None
