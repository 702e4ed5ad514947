"""The controllers' steady cycles do not allocate memory that survives them.

Method (runtime.md): warm up, ``gc.collect(); gc.freeze(); gc.disable()``, then the growth of
``sys.getallocatedblocks()`` over N and over 10*N cycles must not scale with N. The state is a
still robot standing in the standing posture (the controllers do not care that it does not
move); the walk is measured in its settle (double support) and inside one long single support,
with the clock advanced 0.1 ms per cycle so no phase changes (events allocate, a few per step).
At 200 Hz every cycle also allocates small Python objects that it frees (the LIP maths work on
tuples, pinocchio returns new arrays): none survives the cycle.
"""

from __future__ import annotations

import gc
import sys

import numpy as np
import pytest

from firmware_py.lip.params import GaitParams
from firmware_py.lip.reference import PhaseKind
from firmware_py.lipsim.config import Timing
from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking import StandingController, WalkingConfig, WalkingController, WalkingPlanner

N = 200
WARMUP = 6000
ATTEMPTS = 3


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def still_robot(model: RobotModel) -> RobotState:
    state = RobotState.create()
    state.joints.position_rad[:] = model.description.standing_positions()
    est = state.estimate
    est.com_position_in_world_m[:] = (0.0, 0.0, 0.70)
    for ft in (state.sensors.ft_left, state.sensors.ft_right):
        ft.force_n[2] = 216.0
    est.cop_left_in_world_m[:] = (0.0, 0.08)
    est.cop_right_in_world_m[:] = (0.0, -0.08)
    return state


def growth(step, cycles: int) -> int:
    before = sys.getallocatedblocks()
    for _ in range(cycles):
        step()
    return sys.getallocatedblocks() - before


def measure(step) -> tuple[int, int]:
    """Growth over N and over 10 N cycles, after a warm-up with the collector off.

    Python's free lists and numpy's and pinocchio's small caches fill up over the first few
    thousand cycles once the collector is off (about 2000 blocks in the first 4000 cycles,
    then flat): the warm-up runs past that.

    The block count is the whole process's: another thread of the test session (one left by an
    earlier test) can allocate inside a window, more so on a loaded machine. A loop that keeps
    what it allocates grows in every window, so the best of up to :data:`ATTEMPTS` is judged.
    """
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        for _ in range(WARMUP):
            step()
        best = (0, 10 * N)
        for _ in range(ATTEMPTS):
            small, large = growth(step, N), growth(step, 10 * N)
            if large - small < best[1] - best[0]:
                best = (small, large)
            if large - small < N // 4:
                break
        return best
    finally:
        gc.enable()
        gc.unfreeze()


def assert_flat(small: int, large: int) -> None:
    # A loop that kept one block per cycle would grow by N and 10 N.
    assert large - small < N // 4, (small, large)


def test_standing_controller_does_not_allocate(model: RobotModel) -> None:
    state, command = still_robot(model), JointCommand.create(20)
    controller = StandingController(model=model)

    def step() -> None:
        controller.compute(state, command, 0.005)

    assert_flat(*measure(step))


@pytest.mark.parametrize("where", ["settle", "single"])
def test_walking_controller_does_not_allocate(model: RobotModel, where: str) -> None:
    gait = GaitParams(single_support_s=1.0, single_support_max_s=1.0)
    config = WalkingConfig(gait=gait, timing=Timing.FIXED,
                           settle_s=1e3 if where == "settle" else 0.0)
    planner = WalkingPlanner(config)
    controller = WalkingController(planner, model)
    state, command = still_robot(model), JointCommand.create(20)
    clock = [0]

    def step() -> None:
        clock[0] += 100_000  # 0.1 ms: thousands of cycles inside one phase
        state.time_ns = clock[0]
        controller.compute(state, command, 0.005)

    if where == "single":
        while planner.schedule.phase.kind is not PhaseKind.SINGLE:
            clock[0] += 5_000_000
            state.time_ns = clock[0]
            controller.compute(state, command, 0.005)
    small, large = measure(step)
    assert planner.schedule.phase.kind is (PhaseKind.SINGLE if where == "single"
                                           else PhaseKind.TRANSFER)
    assert np.all(np.isfinite(command.goal_current_a))
    assert_flat(small, large)
