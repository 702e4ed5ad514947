"""The swing foot: the 9-point path, the two-piece cubic time law and its re-timing."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from firmware_py.walking.config import SwingConfig
from firmware_py.walking.swing import (
    SEGMENTS,
    VIA_HEIGHT,
    VIA_PROGRESS,
    SwingTrajectory,
    clamped_spline_coefficients,
    clamped_spline_inverse,
    two_piece_cubic,
)

START = np.array([0.0, -0.08, 0.05])
END = np.array([0.30, -0.08, 0.05])


def sample(swing: SwingTrajectory, times: np.ndarray) -> tuple[np.ndarray, ...]:
    p, v, a = np.zeros(3), np.zeros(3), np.zeros(3)
    rows = []
    for t in times:
        swing.evaluate(float(t), p, v, a)
        rows.append(np.concatenate([p, v, a]))
    out = np.array(rows)
    return out[:, 0:3], out[:, 3:6], out[:, 6:9]


def test_nine_via_points_are_on_the_path_and_the_ends_are_at_rest() -> None:
    config = SwingConfig(height_m=0.07)
    swing = SwingTrajectory(config)
    swing.start(1.0, 1.6, START, END)
    assert len(VIA_PROGRESS) == len(VIA_HEIGHT) == SEGMENTS + 1 == 9
    # At the knots the spline passes through the via points.
    for i, (progress, height) in enumerate(zip(VIA_PROGRESS, VIA_HEIGHT, strict=True)):
        c = swing.coefficients[:, min(i, SEGMENTS - 1)]
        u = 0.0 if i < SEGMENTS else 1.0 / SEGMENTS
        point = ((c[0] * u + c[1]) * u + c[2]) * u + c[3]
        assert point[0] == pytest.approx(START[0] + progress * (END[0] - START[0]), abs=1e-12)
        assert point[2] == pytest.approx(0.05 + height * 0.07, abs=1e-12)
    p, v, _ = sample(swing, np.array([1.0, 1.6]))
    assert np.allclose(p[0], START) and np.allclose(p[1], END, atol=1e-12)
    assert np.allclose(v, 0.0, atol=1e-12)


def test_the_sole_clears_the_brick_tops_and_the_apex_is_the_swing_height() -> None:
    swing = SwingTrajectory(SwingConfig(height_m=0.06))
    swing.start(0.0, 0.6, START, END)
    p, _, _ = sample(swing, np.linspace(0.0, 0.6, 601))
    assert p[:, 2].max() == pytest.approx(0.11, abs=2e-3)
    inside = (p[:, 0] > 0.001) & (p[:, 0] < 0.299)
    assert np.all(p[inside, 2] > 0.05)
    # Over the landing brick's rear edge (toe past x = 0.10) the sole is well above it.
    over_next = p[:, 0] >= 0.10
    first = np.argmax(over_next)
    assert p[first, 2] > 0.05 + 0.8 * 0.06
    # Horizontal progress never runs backwards more than the spline's small overshoot.
    assert p[:, 0].min() > -0.002 and p[:, 0].max() < 0.302


@pytest.mark.parametrize("s0,v0,a0,duration", [(0.0, 0.0, 0.0, 0.6), (0.3, 2.0, 5.0, 0.2),
                                               (0.7, 1.0, -8.0, 0.5), (0.1, 0.5, 30.0, 0.15)])
def test_two_piece_cubic_meets_its_eight_conditions(s0, v0, a0, duration) -> None:
    h1, h2, p1, p2 = two_piece_cubic(s0, v0, a0, duration, 0.2)
    assert h1 + h2 == pytest.approx(duration)
    assert (p1[0], p1[1], 2.0 * p1[2]) == pytest.approx((s0, v0, a0))

    def at(c, t):
        return (c[0] + c[1] * t + c[2] * t * t + c[3] * t**3, c[1] + 2 * c[2] * t
                + 3 * c[3] * t * t, 2 * c[2] + 6 * c[3] * t)

    assert at(p1, h1) == pytest.approx(at(p2, 0.0), abs=1e-9)
    end = at(p2, h2)
    assert end[0] == pytest.approx(1.0, abs=1e-9) and end[1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("new_end_s", [0.42, 0.55, 0.75, 0.95])
def test_retiming_keeps_position_velocity_and_acceleration_continuous(new_end_s: float) -> None:
    swing = SwingTrajectory(SwingConfig())
    swing.start(0.0, 0.6, START, END)
    now = 0.27
    before = sample(swing, np.array([now]))
    law_before = swing.phase(now)
    planned = swing.retime(now, new_end_s)
    after = sample(swing, np.array([now]))
    law_after = swing.phase(now)
    assert law_after == pytest.approx(law_before, abs=1e-9)
    for b, a in zip(before, after, strict=True):
        assert np.allclose(b, a, atol=1e-9)
    # Continuous across the switch: the change of acceleration shrinks with the interval
    # (bounded jerk), where a jump would stay the same.
    wide = sample(swing, np.array([now - 1e-4, now + 1e-4]))[2]
    narrow = sample(swing, np.array([now - 1e-7, now + 1e-7]))[2]
    assert np.max(np.abs(narrow[1] - narrow[0])) < 0.01 * np.max(np.abs(wide[1] - wide[0])) + 1e-9
    assert planned == swing.end_time_s <= new_end_s
    p, v, _ = sample(swing, np.array([planned]))
    assert np.allclose(p[0], END, atol=1e-9) and np.allclose(v[0], 0.0, atol=1e-9)
    # The law is monotone: the foot never passes its brick to come back.
    progress = [swing.phase(float(t))[0] for t in np.linspace(now, planned, 400)]
    assert np.all(np.diff(progress) >= -1e-12) and max(progress) <= 1.0 + 1e-12


def test_a_touchdown_later_than_the_moving_foot_allows_is_brought_forward() -> None:
    swing = SwingTrajectory(SwingConfig())
    swing.start(0.0, 0.6, START, END)
    _, v, _ = swing.phase(0.35)
    assert v > 2.0  # mid-swing, moving fast
    planned = swing.retime(0.35, 0.95)
    assert 0.6 < planned < 0.95  # later than before, but not as late as asked
    # Asking for a touchdown it can make is granted exactly.
    swing.start(0.0, 0.6, START, END)
    assert swing.retime(0.2, 0.75) == 0.75


def test_retiming_after_the_end_or_to_the_same_time_changes_nothing() -> None:
    swing = SwingTrajectory(SwingConfig())
    swing.start(0.0, 0.6, START, END)
    law = swing.phase(0.3)
    swing.retime(0.3, 0.6)
    assert swing.phase(0.3) == law
    swing.retime(0.7, 0.5)
    assert swing.end_time_s == 0.6


def test_late_touchdown_presses_the_target_down_to_the_limit() -> None:
    config = SwingConfig(press_m=0.02, press_speed_m_s=0.2)
    swing = SwingTrajectory(config)
    swing.start(0.0, 0.6, START, END)
    p, v, _ = sample(swing, np.array([0.65, 0.8]))
    assert p[0, 2] == pytest.approx(0.05 - 0.01) and v[0, 2] == pytest.approx(-0.2)
    assert p[1, 2] == pytest.approx(0.03) and v[1, 2] == 0.0
    assert np.allclose(p[:, 0:2], END[0:2])


def test_the_preallocated_clamped_spline_is_scipys() -> None:
    """The path's spline, solved into preallocated arrays at every lift-off, equals scipy's
    CubicSpline(bc_type="clamped") coefficients (which it replaced: scipy allocated, and
    grew its type caches, at every step)."""
    rng = np.random.default_rng(5)
    inverse = clamped_spline_inverse(8)
    for _ in range(5):
        points = rng.normal(size=(9, 3))
        out = np.zeros((4, 8, 3))
        clamped_spline_coefficients(points, inverse, np.zeros((9, 3)), np.zeros((9, 3)), out)
        reference = CubicSpline(np.linspace(0.0, 1.0, 9), points, bc_type="clamped").c
        assert np.allclose(out, reference, rtol=0.0, atol=1e-11)
