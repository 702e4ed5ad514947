"""The swing foot: a Cartesian spline through 9 via points, run by a re-timable cubic time law.

Path (paper III.A, "spline interpolation to fit 9 special turning points ... in the Cartesian
space"): a C2 cubic spline ``p(s)``, ``s`` in [0, 1] with uniform knots, through the lift-off
point, an arc whose apex is ``height_m`` above the higher of the two soles, and the touchdown
point, with zero path slope at both ends; the horizontal progress and height of the via
points are :data:`VIA_PROGRESS` and :data:`VIA_HEIGHT`.

Time law (paper eq. 9): ``s(t)`` is two cubic pieces that meet with equal position, velocity and
acceleration at ``junction_fraction`` of the remaining time. Built from the current
``(s, s_dot, s_ddot)`` with ``s = 1, s_dot = 0`` at touchdown, the two pieces have eight
coefficients for eight conditions, so when the planner moves the touchdown (inside the allowed
window) the law is regenerated from the foot's current state with no jump in position,
velocity or acceleration. From rest it starts with zero acceleration too. A much later
touchdown can make that law overshoot (the foot would pass its brick and come back): the
junction is then moved (:data:`JUNCTION_FALLBACKS`) to the first that gives a monotone law, and
if none does the touchdown is brought forward to the latest one that has a monotone law (what
the swing can still do; :meth:`SwingTrajectory.retime` returns it for the plan).

After the planned touchdown, while the contact is not yet confirmed, the target keeps sinking
below the landing point at ``press_speed_m_s``, down to ``press_m``.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_py.walking.config import SwingConfig

VIA_PROGRESS = (0.0, 0.043, 0.1562, 0.3164, 0.5, 0.6836, 0.8438, 0.957, 1.0)
"""Horizontal progress from lift-off to touchdown of the 9 via points [-]: a smoothstep of
the knot, spread over the whole swing (soles and bricks are flat and level, so the foot may
move forward while it rises and descend while it moves). Together with :data:`VIA_HEIGHT` this
halves the swing leg's peak angular accelerations against a lift-move-lower path, and with them
the swing's momentum exchange with the body (the CoP excursion it causes)."""
VIA_HEIGHT = (0.0, 0.3827, 0.7071, 0.9239, 1.0, 0.9239, 0.7071, 0.3827, 0.0)
"""Height of the 9 via points as a fraction of the swing height [-]: ``sin(pi k)``; with the
smoothstep progress the toe is above 0.9 of the apex when it passes over the landing brick's
rear edge (a third of a 0.30 m stride) and the sole is above the brick tops all along."""
SEGMENTS = len(VIA_PROGRESS) - 1
JUNCTION_FALLBACKS = (0.2, 0.35, 0.5, 0.65, 0.8)
RETIME_BISECTIONS = 16
"""Junctions tried, after the configured one, when a re-timed law would not be monotone."""


def two_piece_cubic(
    s0: float, v0: float, a0: float, duration_s: float, junction_fraction: float
) -> tuple[float, float, tuple[float, ...], tuple[float, ...]]:
    """The C2 two-piece cubic from ``(s0, v0, a0)`` to ``s = 1, s_dot = 0`` in ``duration_s``.

    Returns ``(h1, h2, piece1, piece2)``: the piece durations [s] and the coefficients
    ``(c0, c1, c2, c3)`` of ``s = c0 + c1 t + c2 t^2 + c3 t^3`` in each piece's local time.
    The 2 x 2 system for the two cubic coefficients has determinant
    ``3 h1 h2^2 (h1 + h2)^2 > 0``: always solvable.
    """
    h1 = junction_fraction * duration_s
    h2 = duration_s - h1
    p = s0 + v0 * h1 + 0.5 * a0 * h1 * h1
    q = v0 + a0 * h1
    r = a0
    a11 = h1**3 + 3.0 * h1 * h1 * h2 + 3.0 * h1 * h2 * h2
    a12 = h2**3
    a21 = 3.0 * h1 * h1 + 6.0 * h1 * h2
    a22 = 3.0 * h2 * h2
    b1 = 1.0 - p - q * h2 - 0.5 * r * h2 * h2
    b2 = -q - r * h2
    det = a11 * a22 - a12 * a21
    c3 = (b1 * a22 - a12 * b2) / det
    d3 = (a11 * b2 - a21 * b1) / det
    s1 = p + c3 * h1**3
    v1 = q + 3.0 * c3 * h1 * h1
    acc1 = r + 6.0 * c3 * h1
    return h1, h2, (s0, v0, 0.5 * a0, c3), (s1, v1, 0.5 * acc1, d3)


def law_overshoot(h1: float, h2: float, piece1: tuple[float, ...],
                  piece2: tuple[float, ...]) -> float:
    """How far a two-piece law goes backwards or past ``s = 1`` [-] (0 for a monotone law).

    Each piece's velocity is a quadratic: its extremes are at the ends and at the vertex.
    """
    worst = 0.0
    for c, h in ((piece1, h1), (piece2, h2)):
        times = [0.0, h]
        if c[3] != 0.0:
            vertex = -c[2] / (3.0 * c[3])
            if 0.0 < vertex < h:
                times.append(vertex)
        for t in times:
            s, velocity, _ = _cubic(c, t)
            worst = max(worst, -velocity * h, s - 1.0)
    return worst


def _cubic(c: tuple[float, ...], t: float) -> tuple[float, float, float]:
    return (
        c[0] + t * (c[1] + t * (c[2] + t * c[3])),
        c[1] + t * (2.0 * c[2] + 3.0 * t * c[3]),
        2.0 * c[2] + 6.0 * t * c[3],
    )


def clamped_spline_inverse(segments: int) -> np.ndarray:
    """Inverse of the clamped cubic spline's second-derivative system on ``segments`` uniform
    pieces of [0, 1] (zero end slopes): ``M = inverse @ r`` with ``r`` from
    :func:`clamped_spline_rhs`. Constant for the path: computed once."""
    h = 1.0 / segments
    n = segments + 1
    a = np.zeros((n, n))
    a[0, 0], a[0, 1] = 2.0 * h, h
    a[-1, -2], a[-1, -1] = h, 2.0 * h
    for i in range(1, n - 1):
        a[i, i - 1], a[i, i], a[i, i + 1] = h, 4.0 * h, h
    return np.linalg.inv(a)


def clamped_spline_coefficients(points: np.ndarray, inverse: np.ndarray, rhs: np.ndarray,
                                second: np.ndarray, out: np.ndarray) -> np.ndarray:
    """The C2 cubic spline through ``points`` (n x 3) at uniform knots of [0, 1] with zero
    slopes at both ends: per segment ``p(u) = c0 u^3 + c1 u^2 + c2 u + c3``, ``u`` the offset
    from the segment's knot, into ``out`` (4 x n-1 x 3; scipy ``CubicSpline(...,
    bc_type="clamped").c``'s layout). ``rhs`` and ``second`` are n x 3 scratch arrays."""
    n = points.shape[0]
    h = 1.0 / (n - 1)
    k = 6.0 / h
    np.subtract(points[1], points[0], out=rhs[0])
    rhs[0] *= k
    np.subtract(points[n - 2], points[n - 1], out=rhs[n - 1])
    rhs[n - 1] *= k
    for i in range(1, n - 1):
        np.add(points[i + 1], points[i - 1], out=rhs[i])
        rhs[i] -= points[i]
        rhs[i] -= points[i]
        rhs[i] *= k
    np.matmul(inverse, rhs, out=second)
    for i in range(n - 1):
        m0, m1 = second[i], second[i + 1]
        np.subtract(m1, m0, out=out[0, i])
        out[0, i] /= 6.0 * h
        np.multiply(m0, 0.5, out=out[1, i])
        np.subtract(points[i + 1], points[i], out=out[2, i])
        out[2, i] /= h
        for axis in range(3):
            out[2, i, axis] -= h * (2.0 * float(m0[axis]) + float(m1[axis])) / 6.0
        np.copyto(out[3, i], points[i])
    return out


class SwingTrajectory:
    """One swing at a time: :meth:`start` at lift-off, :meth:`retime`, :meth:`evaluate`."""

    def __init__(self, config: SwingConfig) -> None:
        self.config = config
        self.coefficients = np.zeros((4, SEGMENTS, 3))  # scipy's CubicSpline.c layout
        # The path's spline is solved into these at every lift-off (nothing allocated).
        self._inverse = clamped_spline_inverse(SEGMENTS)
        self._points = np.zeros((SEGMENTS + 1, 3))
        self._rhs = np.zeros((SEGMENTS + 1, 3))
        self._second = np.zeros((SEGMENTS + 1, 3))
        self.start_position = np.zeros(3)
        self.end_position = np.zeros(3)
        self.start_time_s = 0.0
        self.end_time_s = 0.0
        self._t0 = 0.0
        self._h1 = 0.0
        self._h2 = 0.0
        self._piece1: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
        self._piece2: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0)

    def start(self, start_time_s: float, end_time_s: float, start_position_m: np.ndarray,
              end_position_m: np.ndarray) -> None:
        """A new swing from ``start_position_m`` (at rest) to ``end_position_m`` [m, world]."""
        np.copyto(self.start_position, start_position_m)
        np.copyto(self.end_position, end_position_m)
        top = max(float(start_position_m[2]), float(end_position_m[2])) + self.config.height_m
        points = self._points
        for i, (progress, height) in enumerate(zip(VIA_PROGRESS, VIA_HEIGHT, strict=True)):
            for axis in (0, 1):
                a, b = float(start_position_m[axis]), float(end_position_m[axis])
                points[i, axis] = a + progress * (b - a)
            base = float(start_position_m[2] if progress < 0.5 else end_position_m[2])
            points[i, 2] = base + height * (top - base)
        clamped_spline_coefficients(points, self._inverse, self._rhs, self._second,
                                    self.coefficients)
        self.start_time_s = start_time_s
        self._law(start_time_s, end_time_s, 0.0, 0.0, 0.0)

    def retime(self, now_s: float, end_time_s: float) -> float:
        """Move the touchdown to ``end_time_s`` [s], continuing from the current state; returns
        the touchdown actually planned.

        A much later touchdown than the foot's current speed allows would need a law that
        passes the brick and comes back; then the touchdown is brought forward to the latest
        one with a monotone law (bisection), and the caller should plan with that.
        """
        if abs(end_time_s - self.end_time_s) < 1e-9 or now_s >= self.end_time_s:
            return self.end_time_s
        s, v, a = self.phase(now_s)
        if s >= 1.0 or end_time_s <= now_s:
            return self.end_time_s
        if not self._law(now_s, end_time_s, s, v, a):
            low, high = now_s, end_time_s
            for _ in range(RETIME_BISECTIONS):
                middle = 0.5 * (low + high)
                low, high = (middle, high) if self._law(now_s, middle, s, v, a) else (low, middle)
            self._law(now_s, low, s, v, a)
        return self.end_time_s

    def _law(self, now_s: float, end_time_s: float, s: float, v: float, a: float) -> bool:
        """The law to ``end_time_s``, the junction moved if needed; True if monotone."""
        self._t0 = now_s
        self.end_time_s = end_time_s
        duration = end_time_s - now_s
        best, best_overshoot = None, math.inf
        for fraction in (self.config.junction_fraction, *JUNCTION_FALLBACKS):
            law = two_piece_cubic(s, v, a, duration, fraction)
            overshoot = law_overshoot(*law)
            if overshoot < best_overshoot:
                best, best_overshoot = law, overshoot
            if overshoot <= 1e-9:
                break
        assert best is not None
        self._h1, self._h2, self._piece1, self._piece2 = best
        return best_overshoot <= 1e-9

    def phase(self, time_s: float) -> tuple[float, float, float]:
        """``(s, s_dot, s_ddot)`` of the time law at ``time_s`` [-, 1/s, 1/s^2]."""
        t = time_s - self._t0
        if t <= 0.0:
            return _cubic(self._piece1, 0.0)
        if t < self._h1:
            return _cubic(self._piece1, t)
        if t < self._h1 + self._h2:
            return _cubic(self._piece2, t - self._h1)
        return 1.0, 0.0, 0.0

    def evaluate(self, time_s: float, position_out: np.ndarray, velocity_out: np.ndarray,
                 acceleration_out: np.ndarray) -> float:
        """Sole target [m], velocity [m/s], acceleration [m/s^2] at ``time_s``; returns ``s``."""
        s, sd, sdd = self.phase(time_s)
        if s >= 1.0 or s <= 0.0:
            s, sd, sdd = min(max(s, 0.0), 1.0), 0.0, 0.0
        segment = min(int(s * SEGMENTS), SEGMENTS - 1)
        u = s - segment / SEGMENTS
        c = self.coefficients
        for k in range(3):
            c0, c1, c2, c3 = c[0, segment, k], c[1, segment, k], c[2, segment, k], c[3, segment, k]
            p = ((c0 * u + c1) * u + c2) * u + c3
            dp = (3.0 * c0 * u + 2.0 * c1) * u + c2
            ddp = 6.0 * c0 * u + 2.0 * c1
            position_out[k] = p
            velocity_out[k] = dp * sd
            acceleration_out[k] = ddp * sd * sd + dp * sdd
        late = time_s - self.end_time_s
        if late > 0.0:
            press = self.config.press_speed_m_s * late
            if press < self.config.press_m:
                position_out[2] -= press
                velocity_out[2] = -self.config.press_speed_m_s
            else:
                position_out[2] -= self.config.press_m
        return s
