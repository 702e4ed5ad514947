"""Random post-push step-timing problems for the robot of ``robot.md`` (tests and benchmarks).

The gait: CoP at the stance-foot centre (the origin of the stance-foot frame), next foothold
``(step_length, -+step_width)`` (right of a left stance foot, left of a right one), single
support ``single_support_s`` long, switch to the next foot at its end. The end-of-step DCM target
is the periodic-gait one (walking.md §1.2, §5): ``xi_T* = next foothold + (b_x, +-b_y)`` with
``b_x = L / (e^{omega T} - 1)`` and ``b_y = W / (1 + e^{omega T})`` towards the stance side.
At a time ``t`` into single support the nominal DCM is
``xi(t) = u0 + (xi_T* - u0) e^{-omega (T - t)}``; a push of force ``F`` held ``push_duration_s``
in a horizontal direction adds ``F dt / (m omega)`` to it.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from firmware_py.step_timing.problem import StepTimingProblem, Vec2


@dataclass(frozen=True, slots=True)
class PushCaseConfig:
    """Robot and gait parameters of the random cases (SI; defaults from ``robot.md``)."""

    mass_kg: float = 45.0
    com_height_m: float = 0.65
    gravity_m_s2: float = 9.8
    cop_half_length_m: float = 0.09
    cop_half_width_m: float = 0.045
    step_length_m: float = 0.15
    step_width_m: float = 0.16
    single_support_s: float = 0.6
    single_support_min_s: float = 0.35
    single_support_max_s: float = 1.0
    push_force_max_n: float = 150.0
    push_duration_s: float = 0.1
    weights: tuple[float, float] = (1.0, 1.0)

    @property
    def omega(self) -> float:
        """LIP natural frequency ``sqrt(g / z_c)`` [1/s]."""
        return math.sqrt(self.gravity_m_s2 / self.com_height_m)

    @property
    def dcm_tolerance(self) -> Vec2:
        """The end-of-step DCM error the next step can still absorb at nominal timing [m].

        ``half-box * (1 - e^{-omega T})`` per axis (walking.md §3, the fixed-timing capacity).
        """
        k = 1.0 - math.exp(-self.omega * self.single_support_s)
        return (self.cop_half_length_m * k, self.cop_half_width_m * k)


def nominal_target(config: PushCaseConfig, left_stance: bool) -> Vec2:
    """The periodic-gait end-of-step DCM ``xi_T*`` in the stance-foot frame [m]."""
    growth = math.exp(config.omega * config.single_support_s)
    side = 1.0 if left_stance else -1.0
    b_x = config.step_length_m / (growth - 1.0)
    b_y = config.step_width_m / (1.0 + growth)
    return (config.step_length_m + b_x, side * (b_y - config.step_width_m))


def push_problem(
    config: PushCaseConfig,
    left_stance: bool,
    time_in_step_s: float,
    push_force_n: float,
    push_angle_rad: float,
) -> StepTimingProblem:
    """The problem right after a push at ``time_in_step_s`` into single support."""
    omega = config.omega
    target = nominal_target(config, left_stance)
    remaining = config.single_support_s - time_in_step_s
    decay = math.exp(-omega * remaining)
    jump = push_force_n * config.push_duration_s / (config.mass_kg * omega)
    dcm = (
        target[0] * decay + jump * math.cos(push_angle_rad),
        target[1] * decay + jump * math.sin(push_angle_rad),
    )
    return StepTimingProblem(
        dcm=dcm,
        cop_nominal=(0.0, 0.0),
        cop_bounds=(
            (-config.cop_half_length_m, config.cop_half_length_m),
            (-config.cop_half_width_m, config.cop_half_width_m),
        ),
        dcm_target=target,
        dcm_tolerance=config.dcm_tolerance,
        omega=omega,
        remaining_time_bounds=(
            max(config.single_support_min_s - time_in_step_s, 0.0),
            config.single_support_max_s - time_in_step_s,
        ),
        weights=config.weights,
        remaining_time_nominal=remaining,
    )


def random_push_problems(
    n: int, seed: int = 0, config: PushCaseConfig | None = None
) -> list[StepTimingProblem]:
    """``n`` seeded random post-push states: stance side, time in single support, push force
    in ``[0, push_force_max_n]`` and direction all uniform."""
    config = config or PushCaseConfig()
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        left = rng.random() < 0.5
        t = rng.uniform(0.0, config.single_support_s)
        force = rng.uniform(0.0, config.push_force_max_n)
        angle = rng.uniform(-math.pi, math.pi)
        out.append(push_problem(config, left, t, force, angle))
    return out
