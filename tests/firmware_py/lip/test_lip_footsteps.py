"""The footstep plan on fixed footholds."""

from __future__ import annotations

import pytest

from firmware_py.errors import ProblemError
from firmware_py.lip.footsteps import make_footstep_plan
from firmware_py.lip.params import GaitParams


def test_eleven_steps_of_15_cm_alternating_on_a_16_cm_width() -> None:
    plan = make_footstep_plan(GaitParams())
    assert plan.step_count == 11
    assert plan.sequence[0].center_in_world == pytest.approx((0.0, -0.08))  # right swings first
    assert plan.sequence[1].center_in_world == pytest.approx((0.0, 0.08))
    for step in range(1, 12):
        stance, landing = plan.stance_foot(step), plan.landing_foot(step)
        assert landing.center_in_world[0] - stance.center_in_world[0] == pytest.approx(0.15)
        assert abs(landing.center_in_world[1] - stance.center_in_world[1]) == pytest.approx(0.16)
        assert landing.is_left != stance.is_left
    assert plan.landing_foot(11).center_in_world[0] == pytest.approx(1.65)
    assert plan.rest_point_in_world == pytest.approx((1.575, 0.0))
    assert plan.start_point_in_world == pytest.approx((0.0, 0.0))


def test_foot_and_cop_boxes() -> None:
    foot = make_footstep_plan(GaitParams()).stance_foot(3)
    (x0, x1), (y0, y1) = foot.cop_box_in_world
    assert (x1 - x0, y1 - y0) == pytest.approx((0.18, 0.09))
    (a0, a1), (b0, b1) = foot.sole_box_in_world
    assert (a1 - a0, b1 - b0) == pytest.approx((0.20, 0.11))
    assert foot.center_in_world == pytest.approx((0.30, 0.08))


def test_first_swing_side_and_step_count_are_parameters() -> None:
    plan = make_footstep_plan(GaitParams(step_count=3, first_swing_left=True))
    assert plan.step_count == 3
    assert plan.stance_foot(1).is_left is False
    with pytest.raises(ProblemError, match="step: 4"):
        plan.stance_foot(4)


@pytest.mark.parametrize(
    ("field", "value"),
    [("step_count", 0), ("single_support_min_s", 0.7), ("single_support_max_s", 0.5),
     ("cop_half_extent_m", (0.2, 0.045)), ("ds_blend_before_switch", 1.5)],
)
def test_bad_gait_parameters_are_named(field: str, value: object) -> None:
    with pytest.raises(ProblemError, match=field):
        make_footstep_plan(GaitParams(**{field: value}))
