"""The feet's targets: a swing ends landing_clearance_m above its brick, then presses down."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_py.lip.reference import PhaseKind
from firmware_py.walking.config import SwingConfig, WalkingConfig
from firmware_py.walking.feet import FeetTargets
from firmware_py.walking.planner import WalkingPlanner


def _swing_heights(clearance_m: float) -> tuple[float, float, float]:
    """The swing sole's target height at the planned touchdown, 25 ms and 200 ms after it
    (no contact), above the support height [m]."""
    swing = SwingConfig(landing_clearance_m=clearance_m)
    planner = WalkingPlanner(WalkingConfig(swing=swing))
    schedule = planner.schedule
    t = 0.0
    while schedule.phase.kind is not PhaseKind.SINGLE:
        schedule.advance(t, (True, True))
        t += 0.005
    feet = FeetTargets(swing, planner.config.gait.cop_half_extent_m)
    feet.support_height_m = 0.05
    feet.latch(np.array([[0.0, -0.08, 0.05], [0.0, 0.08, 0.05]]), (0, 1))
    touchdown = schedule.step_plan.touchdown_time_s
    side = schedule.swing_side
    heights = []
    for now in (touchdown, touchdown + 0.025, touchdown + 0.2):
        feet.update(schedule, now)
        heights.append(float(feet.target_m[side, 2]) - 0.05)
    return heights[0], heights[1], heights[2]


def test_the_swing_ends_the_clearance_above_the_brick_and_presses_down_from_there() -> None:
    end, soon, late = _swing_heights(0.005)
    press = SwingConfig()
    assert end == pytest.approx(0.005, abs=1e-9)
    assert soon == pytest.approx(0.005 - press.press_speed_m_s * 0.025, abs=1e-9)  # 0 mm
    assert late == pytest.approx(0.005 - press.press_m, abs=1e-9)
    assert _swing_heights(0.0)[0] == pytest.approx(0.0, abs=1e-9)
