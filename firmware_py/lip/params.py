"""Parameters of the LIP walking model: the pendulum and the gait on fixed footholds.

The defaults are the self-consistent set of ``reference/robot.md`` (45 kg, CoM at 0.65 m,
11 steps of 0.15 m, 0.16 m wide, a 0.20 x 0.11 m foot with a +-0.09 x +-0.045 m CoP box,
0.60 s single / 0.15 s double support, single support bounded to [0.35, 1.0] s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from firmware_py.errors import ProblemError


@dataclass(frozen=True, slots=True)
class LipParams:
    """The linear inverted pendulum.

    Attributes:
        mass_kg: total mass [kg] (turns a push force into a CoM acceleration).
        com_height_m: constant CoM height z_c [m].
        gravity_mps2: gravity g [m/s^2] (the paper uses 9.80).
    """

    mass_kg: float = 45.0
    com_height_m: float = 0.65
    gravity_mps2: float = 9.80

    @property
    def omega(self) -> float:
        """Natural frequency ``sqrt(g / z_c)`` [1/s]."""
        return natural_frequency(self.com_height_m, self.gravity_mps2)


@dataclass(frozen=True, slots=True)
class GaitParams:
    """A straight walk on fixed footholds, in the world frame (x forward, y left).

    Attributes:
        step_count: number of steps; the walk ends at rest in double support.
        step_length_m: forward distance from the stance foot to the landing foot [m].
        step_width_m: lateral distance between the feet centres [m].
        foot_size_m: sole length and width (x, y) [m]; also the size of each foothold.
        cop_half_extent_m: half-size (x, y) of the CoP box the controllers may use [m].
        single_support_s: nominal single-support duration [s].
        double_support_s: double-support duration [s] (fixed; not re-timed).
        single_support_min_s / single_support_max_s: bounds of a re-timed single support [s].
        initial_transfer_s: duration of the first double support, in which the DCM leaves the
            rest point between the feet for the first stance foot [s].
        ds_blend_before_switch: fraction of each double support placed before the ideal
            (instantaneous) CoP switch of the Englsberger recursion, in [0, 1].
        first_swing_left: True when step 1 swings the left foot (the right foot is stance).
    """

    step_count: int = 11
    step_length_m: float = 0.15
    step_width_m: float = 0.16
    foot_size_m: tuple[float, float] = (0.20, 0.11)
    cop_half_extent_m: tuple[float, float] = (0.09, 0.045)
    single_support_s: float = 0.60
    double_support_s: float = 0.15
    single_support_min_s: float = 0.35
    single_support_max_s: float = 1.0
    initial_transfer_s: float = 0.60
    ds_blend_before_switch: float = 0.5
    first_swing_left: bool = False

    def validate(self) -> None:
        """Raise :class:`ProblemError` naming the first bad field."""
        if self.step_count < 1:
            raise ProblemError(f"step_count: must be >= 1, got {self.step_count}")
        if not 0.0 < self.single_support_min_s <= self.single_support_s:
            raise ProblemError("single_support_min_s: must be in (0, single_support_s]")
        if self.single_support_max_s < self.single_support_s:
            raise ProblemError("single_support_max_s: must be >= single_support_s")
        if self.double_support_s < 0.0 or self.initial_transfer_s <= 0.0:
            raise ProblemError("double_support_s / initial_transfer_s: must be >= 0 / > 0")
        if not 0.0 <= self.ds_blend_before_switch <= 1.0:
            raise ProblemError("ds_blend_before_switch: must be in [0, 1]")
        for axis in range(2):
            if not 0.0 < self.cop_half_extent_m[axis] <= self.foot_size_m[axis] / 2.0:
                raise ProblemError("cop_half_extent_m: must be positive and inside the foot")


def natural_frequency(com_height_m: float, gravity_mps2: float = 9.80) -> float:
    """``omega_0 = sqrt(g / z_0)`` [1/s] of a LIP of height ``com_height_m`` [m]."""
    if com_height_m <= 0.0:
        raise ProblemError(f"com_height_m: must be > 0, got {com_height_m}")
    return math.sqrt(gravity_mps2 / com_height_m)
