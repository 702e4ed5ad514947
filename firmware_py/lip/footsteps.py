"""The footstep plan on fixed footholds: where each foot stands, step by step.

The walk starts at rest with both feet side by side at x = 0 (y = +-width/2). Step ``k``
(1-based) swings one foot and lands it ``step_length_m`` ahead of the stance foot, alternating
sides, so step ``k`` lands at ``x = k * step_length_m``. After the last step the walk ends at
rest in double support on the last two footholds. All soles are aligned with the world x axis.
"""

from __future__ import annotations

from dataclasses import dataclass

from firmware_py.errors import ProblemError
from firmware_py.lip.params import GaitParams

Vec2 = tuple[float, float]
Box2 = tuple[tuple[float, float], tuple[float, float]]


@dataclass(frozen=True, slots=True)
class Foothold:
    """One fixed foothold (a brick the size of the sole).

    Attributes:
        center_in_world: sole centre (x, y) [m]; also the nominal CoP in single support.
        is_left: True for the left foot.
        size_m: sole length and width (x, y) [m].
        cop_half_extent_m: half-size (x, y) of the usable CoP box around the centre [m].
    """

    center_in_world: Vec2
    is_left: bool
    size_m: Vec2
    cop_half_extent_m: Vec2

    @property
    def cop_box_in_world(self) -> Box2:
        """The CoP box ``((xmin, xmax), (ymin, ymax))`` [m]."""
        (cx, cy), (hx, hy) = self.center_in_world, self.cop_half_extent_m
        return ((cx - hx, cx + hx), (cy - hy, cy + hy))

    @property
    def sole_box_in_world(self) -> Box2:
        """The whole sole ``((xmin, xmax), (ymin, ymax))`` [m] (for drawing)."""
        (cx, cy), (lx, ly) = self.center_in_world, self.size_m
        return ((cx - lx / 2.0, cx + lx / 2.0), (cy - ly / 2.0, cy + ly / 2.0))


@dataclass(frozen=True, slots=True)
class FootstepPlan:
    """The feet in the order they are used.

    ``sequence[0]`` is the initial foot that swings first, ``sequence[1]`` the initial stance
    foot of step 1, and ``sequence[k + 1]`` the foothold step ``k`` lands on. Step ``k``
    stands on ``sequence[k]``; the walk ends on ``sequence[-2]`` and ``sequence[-1]``.
    """

    sequence: tuple[Foothold, ...]

    @property
    def step_count(self) -> int:
        """Number of steps in the plan."""
        return len(self.sequence) - 2

    def stance_foot(self, step: int) -> Foothold:
        """The foot stood on during the single support of ``step`` (1-based)."""
        self._check(step)
        return self.sequence[step]

    def landing_foot(self, step: int) -> Foothold:
        """The foothold ``step`` (1-based) lands on."""
        self._check(step)
        return self.sequence[step + 1]

    @property
    def rest_point_in_world(self) -> Vec2:
        """Midpoint of the last two footholds [m], where the DCM comes to rest."""
        a, b = self.sequence[-2].center_in_world, self.sequence[-1].center_in_world
        return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))

    @property
    def start_point_in_world(self) -> Vec2:
        """Midpoint of the initial feet [m], where the walk starts at rest."""
        a, b = self.sequence[0].center_in_world, self.sequence[1].center_in_world
        return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))

    def _check(self, step: int) -> None:
        if not 1 <= step <= self.step_count:
            raise ProblemError(f"step: {step} is not in 1..{self.step_count}")


def make_footstep_plan(gait: GaitParams) -> FootstepPlan:
    """The straight walk of ``gait.step_count`` steps on fixed footholds (see module doc)."""
    gait.validate()
    half_width = gait.step_width_m / 2.0

    def foot(x: float, is_left: bool) -> Foothold:
        y = half_width if is_left else -half_width
        return Foothold((x, y), is_left, gait.foot_size_m, gait.cop_half_extent_m)

    swing_left = gait.first_swing_left
    feet = [foot(0.0, swing_left), foot(0.0, not swing_left)]
    for step in range(1, gait.step_count + 1):
        # The swinging foot is the one that is not stance: the side alternates every step.
        feet.append(foot(step * gait.step_length_m, feet[step - 1].is_left))
    return FootstepPlan(tuple(feet))
