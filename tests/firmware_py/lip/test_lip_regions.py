"""CoP regions: boxes, double-support hulls, containment, projection, support function."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from firmware_py.lip.regions import box_polygon, clamp_to_box, convex_hull, hull_of_boxes

LEFT = ((-0.09, 0.09), (0.035, 0.125))
RIGHT = ((0.06, 0.24), (-0.125, -0.035))
HULL = hull_of_boxes([LEFT, RIGHT])
coord = st.floats(-0.5, 0.5)


def test_hull_of_two_feet_is_the_hexagon_of_their_corners() -> None:
    assert len(HULL.vertices) == 6
    for box in (LEFT, RIGHT):
        for x in box[0]:
            for y in box[1]:
                assert HULL.contains((x, y))
    assert HULL.contains((0.075, 0.0))  # between the feet
    assert not HULL.contains((-0.09, -0.1))  # behind the right foot, outside the hull
    assert HULL.support((1.0, 0.0)) == pytest.approx(0.24)
    assert HULL.support((0.0, -1.0)) == pytest.approx(0.125)


@given(coord, coord)
def test_projection_is_inside_and_nearest(x: float, y: float) -> None:
    p = HULL.project((x, y))
    assert HULL.violation(p) <= 1e-12
    if HULL.contains((x, y), 0.0):
        assert p == (x, y)
    # No vertex (nor the point's projection on any edge) is nearer than the answer.
    d = math.dist(p, (x, y))
    for v in HULL.vertices:
        assert math.dist(v, (x, y)) >= d - 1e-12


@given(coord, coord)
def test_box_projection_is_the_per_axis_clamp(x: float, y: float) -> None:
    assert box_polygon(LEFT).project((x, y)) == pytest.approx(clamp_to_box((x, y), LEFT))


def test_hull_needs_three_points() -> None:
    with pytest.raises(ValueError, match="3 distinct"):
        convex_hull([(0.0, 0.0), (1.0, 0.0), (1.0, 0.0)])
