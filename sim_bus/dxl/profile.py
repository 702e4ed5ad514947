"""The motion profile of the emulated position modes: a trapezoid toward Goal Position.

A pure function, called once per control step: the reference position moves toward the goal
with at most ``velocity_max`` and changes speed by at most ``acceleration_max * dt``, braking
so that it stops at the goal (``v <= sqrt(2 a d)``). An infinite velocity *and* acceleration
means no profile: the reference jumps to the goal (the loop's velocity cap still applies).
PRO-R runs the profile only when Goal Acceleration and Goal Velocity are both non-zero; the
P series with Profile Velocity / Profile Acceleration, 0 meaning unlimited (dynamixel.md 3.1).
"""

from __future__ import annotations

import math


def profile_step(
    ref_rad: float,
    ref_rad_s: float,
    goal_rad: float,
    velocity_max_rad_s: float,
    acceleration_max_rad_s2: float,
    dt_s: float,
) -> tuple[float, float, bool]:
    """Next ``(reference [rad], reference velocity [rad/s], still moving)``."""
    if math.isinf(velocity_max_rad_s) and math.isinf(acceleration_max_rad_s2):
        return goal_rad, 0.0, False
    distance = goal_rad - ref_rad
    if distance == 0.0 and ref_rad_s == 0.0:
        return goal_rad, 0.0, False
    braking = math.sqrt(2.0 * acceleration_max_rad_s2 * abs(distance))
    target = math.copysign(min(velocity_max_rad_s, braking), distance)
    change = acceleration_max_rad_s2 * dt_s
    velocity = ref_rad_s + max(-change, min(change, target - ref_rad_s))
    if math.isinf(velocity):
        return goal_rad, 0.0, False
    step = velocity * dt_s
    if abs(step) >= abs(distance) and step * distance >= 0.0:
        return goal_rad, 0.0, False
    return ref_rad + step, velocity, True
