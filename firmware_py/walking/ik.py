"""Closed-form inverse kinematics of Strider's 6-DOF legs (hip yaw-roll-pitch, knee, ankle
pitch-roll), from the pelvis pose and the sole pose.

The leg geometry comes from the robot description's ``[legs.SIDE]``: the hip point where the
three hip axes meet (``hip_in_pelvis_m``), the knee ``thigh_length_m`` below it, the ankle point
where the two ankle axes meet ``shank_length_m`` below the knee, and the sole centre
``ankle_height_m`` below the ankle (zero configuration, all joints 0). Axes: yaw z, roll x,
pitch y, in the frame of the link above each joint, all frames parallel to the pelvis at q = 0.

Method (Kajita et al., "Introduction to Humanoid Robotics", 2.5): the hip point seen from the
ankle in sole axes, ``r = R_sole^T (p_hip - p_ankle)``, gives the knee by the law of cosines, the
ankle roll and pitch by two ``atan2``; the hip rotation ``R_pelvis^T R_sole Rx(-roll) Ry(-pitch -
knee)`` is then split into ``Rz(yaw) Rx(roll) Ry(pitch)``.

Unreachable targets never give NaN: the hip-ankle distance is clamped into
``[min_reach, max_reach]`` (the knee stays between ``knee_min_rad`` and the fold limit), the
result says it was clamped, and the sole then lands as close to the target as the leg reaches
along the hip-ankle line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from protocol.robot import Leg


@dataclass(frozen=True, slots=True)
class LegGeometry:
    """What the closed form needs of one leg [m].

    Attributes:
        hip_in_pelvis_m: the hip point in the pelvis frame.
        thigh_length_m: hip point to knee axis.
        shank_length_m: knee axis to ankle point.
        ankle_height_m: ankle point to sole centre.
        knee_min_rad: the least knee bend the IK returns (clamps full extension, the singular
            pose where the knee direction is lost) [rad].
    """

    hip_in_pelvis_m: tuple[float, float, float]
    thigh_length_m: float
    shank_length_m: float
    ankle_height_m: float
    knee_min_rad: float = 0.02

    @classmethod
    def from_leg(cls, leg: Leg, knee_min_rad: float = 0.02) -> LegGeometry:
        """The geometry of a description's ``[legs.SIDE]``."""
        return cls(leg.hip_in_pelvis_m, leg.thigh_length_m, leg.shank_length_m,
                   leg.ankle_height_m, knee_min_rad)

    @property
    def max_reach_m(self) -> float:
        """Hip-to-ankle distance at ``knee_min_rad`` [m]."""
        return _reach(self.thigh_length_m, self.shank_length_m, self.knee_min_rad)

    @property
    def min_reach_m(self) -> float:
        """Hip-to-ankle distance with the knee folded to 2.4 rad (its limit) [m]."""
        return _reach(self.thigh_length_m, self.shank_length_m, 2.4)


def _reach(a: float, b: float, knee_rad: float) -> float:
    return math.sqrt(a * a + b * b + 2.0 * a * b * math.cos(knee_rad))


class LegIk:
    """Preallocated scratch for :func:`leg_ik` of one leg (no allocation per call)."""

    def __init__(self, geometry: LegGeometry) -> None:
        self.geometry = geometry
        self._hip_in_pelvis = np.array(geometry.hip_in_pelvis_m, dtype=float)
        self._hip = np.zeros(3)
        self._ankle = np.zeros(3)
        self._delta = np.zeros(3)
        self._r = np.zeros(3)
        self._rotation = np.zeros((3, 3))
        self._tmp = np.zeros((3, 3))

    def solve(
        self,
        pelvis_position_in_world_m: np.ndarray,
        rotation_pelvis_to_world: np.ndarray,
        sole_position_in_world_m: np.ndarray,
        rotation_sole_to_world: np.ndarray,
        out_q_rad: np.ndarray,
    ) -> bool:
        """Write hip yaw, roll, pitch, knee, ankle pitch, roll [rad] into ``out_q_rad`` (6).

        Returns True when the target was out of reach and the hip-ankle distance was clamped.
        """
        g = self.geometry
        a, b = g.thigh_length_m, g.shank_length_m
        np.matmul(rotation_pelvis_to_world, self._hip_in_pelvis, out=self._hip)
        self._hip += pelvis_position_in_world_m
        # Ankle point: ankle_height above the sole centre along the sole's z axis.
        np.multiply(rotation_sole_to_world[:, 2], g.ankle_height_m, out=self._ankle)
        self._ankle += sole_position_in_world_m
        np.subtract(self._hip, self._ankle, out=self._delta)
        np.matmul(self._delta, rotation_sole_to_world, out=self._r)  # R_sole^T (hip - ankle)
        rx, ry, rz = float(self._r[0]), float(self._r[1]), float(self._r[2])
        distance = math.sqrt(rx * rx + ry * ry + rz * rz)
        lo, hi = g.min_reach_m, g.max_reach_m
        clamped = not lo <= distance <= hi
        if clamped:
            if distance < 1e-12:
                rx, ry, rz, distance = 0.0, 0.0, 1.0, 1.0
            scale = min(max(distance, lo), hi) / distance
            rx, ry, rz = rx * scale, ry * scale, rz * scale
            distance = min(max(distance, lo), hi)
        cos_knee = (distance * distance - a * a - b * b) / (2.0 * a * b)
        knee = math.acos(min(max(cos_knee, -1.0), 1.0))
        # Angle at the ankle between the shank and the ankle-hip line.
        alpha = math.asin(min(max(a * math.sin(math.pi - knee) / distance, -1.0), 1.0))
        ankle_roll = math.atan2(ry, rz)
        if ankle_roll > 0.5 * math.pi:
            ankle_roll -= math.pi
        elif ankle_roll < -0.5 * math.pi:
            ankle_roll += math.pi
        ankle_pitch = -math.atan2(rx, math.copysign(math.sqrt(ry * ry + rz * rz), rz)) - alpha
        # Hip rotation: R_pelvis^T R_sole Rx(-ankle_roll) Ry(-(ankle_pitch + knee)).
        np.matmul(rotation_pelvis_to_world.T, rotation_sole_to_world, out=self._rotation)
        _right_multiply_rx(self._rotation, -ankle_roll, self._tmp)
        _right_multiply_ry(self._tmp, -(ankle_pitch + knee), self._rotation)
        m = self._rotation
        hip_yaw = math.atan2(-m[0, 1], m[1, 1])
        cy, sy = math.cos(hip_yaw), math.sin(hip_yaw)
        hip_roll = math.atan2(m[2, 1], -m[0, 1] * sy + m[1, 1] * cy)
        hip_pitch = math.atan2(-m[2, 0], m[2, 2])
        out_q_rad[0] = hip_yaw
        out_q_rad[1] = hip_roll
        out_q_rad[2] = hip_pitch
        out_q_rad[3] = knee
        out_q_rad[4] = ankle_pitch
        out_q_rad[5] = ankle_roll
        return clamped


def _right_multiply_rx(m: np.ndarray, angle: float, out: np.ndarray) -> None:
    """``out = m Rx(angle)`` for 3x3 ``m``."""
    c, s = math.cos(angle), math.sin(angle)
    for i in range(3):
        y, z = m[i, 1], m[i, 2]
        out[i, 0] = m[i, 0]
        out[i, 1] = c * y + s * z
        out[i, 2] = -s * y + c * z


def _right_multiply_ry(m: np.ndarray, angle: float, out: np.ndarray) -> None:
    """``out = m Ry(angle)`` for 3x3 ``m``."""
    c, s = math.cos(angle), math.sin(angle)
    for i in range(3):
        x, z = m[i, 0], m[i, 2]
        out[i, 0] = c * x - s * z
        out[i, 1] = m[i, 1]
        out[i, 2] = s * x + c * z
