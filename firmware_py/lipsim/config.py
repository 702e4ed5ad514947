"""Configuration of a LIP walk and its pushes (frozen dataclasses with SI defaults)."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

from firmware_py.errors import ProblemError
from firmware_py.lip.params import GaitParams, LipParams

Vec2 = tuple[float, float]


class Timing(enum.StrEnum):
    """How the walker chooses the touchdown time."""

    FIXED = "fixed"  # nominal single support, eq. 5 tracking (the paper's baseline)
    OPTIMIZED = "optimized"  # the paper's step-timing + CoP optimisation every update


class SolverName(enum.StrEnum):
    """Which eq. 7 solver the optimized walker calls."""

    ANALYTIC = "analytic"  # the paper's simplified line-fit solution
    EXACT = "exact"  # the reference optimum


@dataclass(frozen=True, slots=True)
class Push:
    """A horizontal force on the CoM, held for ``duration_s``.

    The onset is either ``start_time_s`` from the start of the walk, or the single support of
    ``step`` (1-based) at ``phase`` in [0, 1] of the *nominal* single-support duration after
    that single support actually began (so a re-timed earlier step does not move it).

    Attributes:
        force_n: magnitude [N].
        direction_rad: direction in the world frame, 0 = +x (forward), pi/2 = +y (left).
        duration_s: how long the force is held [s].
    """

    force_n: float
    direction_rad: float
    duration_s: float = 0.1
    start_time_s: float | None = None
    step: int | None = None
    phase: float | None = None

    @property
    def force_in_world_n(self) -> Vec2:
        """The force vector (x, y) [N]."""
        return (
            self.force_n * math.cos(self.direction_rad),
            self.force_n * math.sin(self.direction_rad),
        )

    @property
    def impulse_ns(self) -> float:
        """``force * duration`` [N s]."""
        return self.force_n * self.duration_s

    def validate(self) -> None:
        """Raise :class:`ProblemError` naming the first bad field."""
        if not (math.isfinite(self.force_n) and self.force_n >= 0.0):
            raise ProblemError(f"push force_n: must be finite and >= 0, got {self.force_n}")
        if not (math.isfinite(self.duration_s) and self.duration_s > 0.0):
            raise ProblemError(f"push duration_s: must be > 0, got {self.duration_s}")
        by_time = self.start_time_s is not None
        by_step = self.step is not None or self.phase is not None
        if by_time == by_step:
            raise ProblemError("push onset: give either start_time_s or step and phase")
        if by_step and (self.step is None or self.phase is None):
            raise ProblemError("push onset: step and phase go together")
        if by_step and not 0.0 <= float(self.phase) <= 1.0:
            raise ProblemError(f"push phase: must be in [0, 1], got {self.phase}")
        if by_step and int(self.step) < 1:
            raise ProblemError(f"push step: must be >= 1, got {self.step}")
        if by_time and self.start_time_s < 0.0:
            raise ProblemError(f"push start_time_s: must be >= 0, got {self.start_time_s}")


def default_dcm_tolerance(lip: LipParams, gait: GaitParams) -> Vec2:
    """The end-of-step DCM error the next step can still absorb with nominal timing [m].

    With a fixed single support ``T`` a DCM error ``e`` at its start is removed by a CoP shift
    ``e / (1 - e^{-omega T})``; the CoP box bounds the shift, so ``e <= h (1 - e^{-omega T})``
    per axis with ``h`` the box half-size. Allowing the optimiser (eq. 7's ``Delta x, Delta y``)
    exactly this much keeps every accepted end-of-step DCM recoverable by the next step.
    """
    shrink = 1.0 - math.exp(-lip.omega * gait.single_support_s)
    return (gait.cop_half_extent_m[0] * shrink, gait.cop_half_extent_m[1] * shrink)


@dataclass(frozen=True, slots=True)
class WalkConfig:
    """One LIP walk.

    Attributes:
        lip, gait: the pendulum and the footstep plan parameters.
        timing: fixed (eq. 5) or optimized (eq. 7 every update).
        solver: which eq. 7 solver the optimized walker uses.
        control_period_s: CoP loop period [s] (200 Hz).
        update_period_s: DCM/timing update period [s] (10 Hz), on the global clock.
        weights: eq. 7's ``(a1, a2)`` [1/m^2].
        dcm_tolerance_m: eq. 7's ``(Delta x, Delta y)`` [m]; None = :func:`default_dcm_tolerance`.
        dcm_noise_m: standard deviation of white noise on the measured DCM, per axis [m].
        seed: seed of the noise generator.
        settle_s: time simulated at rest after the last step [s].
        push_detection_m: the optimized walker also re-solves at once (not only every
            ``update_period_s``) when the measured DCM differs from its one-cycle prediction by
            more than this, per axis [m] (the paper's push detection, "a step jump" of the
            estimated state; 1 mm in 5 ms is a force of about 35 N); ``inf`` disables it. With
            DCM noise, five standard deviations of the noise on that difference are added
            (:attr:`detection_threshold_m`), so noise alone rarely triggers it.
    """

    lip: LipParams = field(default_factory=LipParams)
    gait: GaitParams = field(default_factory=GaitParams)
    timing: Timing = Timing.FIXED
    solver: SolverName = SolverName.ANALYTIC
    control_period_s: float = 0.005
    update_period_s: float = 0.1
    weights: tuple[float, float] = (1.0, 1.0)
    dcm_tolerance_m: Vec2 | None = None
    dcm_noise_m: float = 0.0
    seed: int = 0
    settle_s: float = 1.0
    push_detection_m: float = 1e-3

    @property
    def detection_threshold_m(self) -> float:
        """Push-detection threshold [m]: ``push_detection_m`` + 5 sigma of the innovation.

        The innovation ``xi_meas(n+1) - (g xi_meas(n) + (1 - g) u)`` carries the noise of two
        measurements, ``sigma sqrt(1 + g^2)`` with ``g = e^{omega dt}``.
        """
        g = math.exp(self.lip.omega * self.control_period_s)
        return self.push_detection_m + 5.0 * self.dcm_noise_m * math.sqrt(1.0 + g * g)

    @property
    def tolerance_m(self) -> Vec2:
        """The eq. 7 DCM tolerance actually used [m]."""
        if self.dcm_tolerance_m is not None:
            return self.dcm_tolerance_m
        return default_dcm_tolerance(self.lip, self.gait)
