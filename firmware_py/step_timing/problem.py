"""The step-timing + CoP problem and its solution, as plain dataclasses of floats.

Notation (world or stance-foot frame, metres, seconds): the measured DCM ``xi`` at the current
instant, the CoP ``u`` held constant for the rest of the step, ``sigma = exp(omega * tau)`` with
``tau`` the remaining single-support time, and the end-of-step DCM
``xi_T = sigma * xi + (1 - sigma) * u`` (eq. 4). The problem (eq. 7) is::

    minimise   a1 * |u - u0|^2 + a2 * |xi_T - xi_T*|^2
    subject to u in cop_bounds, tau in remaining_time_bounds,
               |xi_T - xi_T*| <= dcm_tolerance per axis.

Fields are tuples of floats rather than arrays: the analytic solver must run in a few
microseconds of CPython, where every numpy call costs about a microsecond.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from firmware_py.errors import ProblemError

Vec2 = tuple[float, float]
Box2 = tuple[tuple[float, float], tuple[float, float]]

# Largest omega * t_max accepted: sigma = e^{omega tau} stays far from overflow (e^709), and no
# real step lasts 50 LIP time constants.
MAX_OMEGA_TAU = 50.0


class SolutionStatus(enum.StrEnum):
    """How a solution relates to the problem's constraints."""

    OPTIMAL = "optimal"  # no bound active: the unconstrained optimum
    CLAMPED = "clamped"  # feasible, with at least one bound active
    INFEASIBLE = "infeasible"  # no feasible point: the minimum-violation answer


@dataclass(frozen=True, slots=True)
class StepTimingProblem:
    """One instance of eq. 7.

    Attributes:
        dcm: measured DCM ``xi`` [m].
        cop_nominal: the planned CoP ``u0`` [m].
        cop_bounds: the CoP box ``((xmin, xmax), (ymin, ymax))`` [m].
        dcm_target: the planned end-of-step DCM ``xi_T*`` [m].
        dcm_tolerance: allowed ``|xi_T - xi_T*|`` per axis [m] (``inf`` for none).
        omega: LIP natural frequency ``sqrt(g / z_c)`` [1/s].
        remaining_time_bounds: ``(t_min, t_max)`` of the remaining single-support time [s].
        weights: ``(a1, a2)``, the CoP and the DCM-target weights [1/m^2].
        remaining_time_nominal: the planned remaining single-support time [s]; only the
            fixed-timing solver (eq. 5) needs it, the optimisers ignore it.
    """

    dcm: Vec2
    cop_nominal: Vec2
    cop_bounds: Box2
    dcm_target: Vec2
    dcm_tolerance: Vec2
    omega: float
    remaining_time_bounds: tuple[float, float]
    weights: tuple[float, float] = (1.0, 1.0)
    remaining_time_nominal: float | None = None

    def validate(self) -> None:
        """Raise :class:`ProblemError` naming the first bad field."""
        _check_vec("dcm", self.dcm)
        _check_vec("cop_nominal", self.cop_nominal)
        _check_vec("dcm_target", self.dcm_target)
        _check_vec("dcm_tolerance", self.dcm_tolerance, allow_inf=True)
        if any(t < 0.0 for t in self.dcm_tolerance):
            raise ProblemError("dcm_tolerance: must be >= 0")
        if len(self.cop_bounds) != 2:
            raise ProblemError("cop_bounds: expected [[xmin, xmax], [ymin, ymax]]")
        for axis, pair in zip("xy", self.cop_bounds, strict=True):
            _check_vec(f"cop_bounds[{axis}]", pair)
            if pair[0] > pair[1]:
                raise ProblemError(f"cop_bounds[{axis}]: min {pair[0]} > max {pair[1]}")
        if not (math.isfinite(self.omega) and self.omega > 0.0):
            raise ProblemError(f"omega: must be a finite positive number, got {self.omega}")
        _check_vec("remaining_time_bounds", self.remaining_time_bounds)
        t_min, t_max = self.remaining_time_bounds
        if t_min < 0.0:
            raise ProblemError(f"remaining_time_bounds: t_min {t_min} < 0")
        if t_min > t_max:
            raise ProblemError(f"remaining_time_bounds: t_min {t_min} > t_max {t_max}")
        if self.omega * t_max > MAX_OMEGA_TAU:
            raise ProblemError(
                f"remaining_time_bounds: omega * t_max = {self.omega * t_max:.4g} exceeds "
                f"{MAX_OMEGA_TAU} (the DCM would grow by more than e^{MAX_OMEGA_TAU:g})"
            )
        _check_vec("weights", self.weights)
        if self.weights[0] < 0.0 or self.weights[1] < 0.0 or sum(self.weights) <= 0.0:
            raise ProblemError("weights: must be >= 0 and not both 0")
        nominal = self.remaining_time_nominal
        if nominal is not None and (
            isinstance(nominal, bool)
            or not isinstance(nominal, (int, float))
            or not math.isfinite(nominal)
            or nominal < 0.0
        ):
            raise ProblemError(
                f"remaining_time_nominal: must be a finite number >= 0, got {nominal!r}"
            )


@dataclass(frozen=True, slots=True)
class StepTimingSolution:
    """The answer to a :class:`StepTimingProblem`.

    Attributes:
        cop: the CoP ``u`` to hold for the rest of the step [m].
        remaining_time: the remaining single-support time ``tau`` [s].
        dcm_end: the end-of-step DCM ``xi_T`` this (u, tau) produces [m].
        cost: ``a1 |u - u0|^2 + a2 |xi_T - xi_T*|^2`` [weighted m^2].
        status: optimal, clamped or infeasible.
    """

    cop: Vec2
    remaining_time: float
    dcm_end: Vec2
    cost: float
    status: SolutionStatus


def dcm_at_end(problem: StepTimingProblem, cop: Vec2, remaining_time: float) -> Vec2:
    """``xi_T = sigma xi + (1 - sigma) u`` with ``sigma = exp(omega tau)`` (eq. 4) [m]."""
    sigma = math.exp(problem.omega * remaining_time)
    return (
        sigma * problem.dcm[0] + (1.0 - sigma) * cop[0],
        sigma * problem.dcm[1] + (1.0 - sigma) * cop[1],
    )


def sigma_bounds(problem: StepTimingProblem) -> tuple[float, float]:
    """``(exp(omega t_min), exp(omega t_max))``, the bounds of ``sigma`` [-]."""
    t_min, t_max = problem.remaining_time_bounds
    return math.exp(problem.omega * t_min), math.exp(problem.omega * t_max)


def remaining_time_of(problem: StepTimingProblem, sigma: float) -> float:
    """``tau = ln(sigma) / omega`` [s], for ``sigma >= 1``."""
    return math.log(sigma) / problem.omega


def cost_of(problem: StepTimingProblem, cop: Vec2, dcm_end: Vec2) -> float:
    """The eq. 7 objective for a candidate (u, xi_T)."""
    a1, a2 = problem.weights
    du_x = cop[0] - problem.cop_nominal[0]
    du_y = cop[1] - problem.cop_nominal[1]
    dx_x = dcm_end[0] - problem.dcm_target[0]
    dx_y = dcm_end[1] - problem.dcm_target[1]
    return a1 * (du_x * du_x + du_y * du_y) + a2 * (dx_x * dx_x + dx_y * dx_y)


def _check_vec(name: str, value: object, *, allow_inf: bool = False) -> None:
    if not isinstance(value, tuple) or len(value) != 2:
        raise ProblemError(f"{name}: expected a pair of numbers, got {value!r}")
    for v in value:
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise ProblemError(f"{name}: expected numbers, got {v!r}")
        if math.isnan(v) or (math.isinf(v) and not allow_inf):
            raise ProblemError(f"{name}: must be finite, got {v!r}")
