"""Velocities and accelerations of a reference signal by finite differences, allocation-free.

The joint references come from the closed-form IK every cycle and the pelvis reference from the
CoM placement; their rates are what the PD (velocity reference) and the inverse dynamics
(acceleration reference) need. ``v_n = (x_n - x_{n-1}) / dt`` (one-period backward difference)
and ``a_n`` the difference of ``v`` through a first-order low-pass of time constant ``tau``
(the IK is exact, but re-timings and the CoM anchoring make small steps in the references),
clipped to ``acceleration_limit`` per entry.
The first update after :meth:`ReferenceDifferentiator.reset` gives zero rates.
"""

from __future__ import annotations

import math

import numpy as np


class ReferenceDifferentiator:
    """Backward differences of an ``n``-vector reference, with a low-passed second difference."""

    def __init__(self, size: int, filter_time_s: float, acceleration_limit: float = np.inf
                 ) -> None:
        self.filter_time_s = filter_time_s
        self.acceleration_limit = acceleration_limit
        self.velocity = np.zeros(size)
        self.acceleration = np.zeros(size)
        self._previous = np.zeros(size)
        self._previous_velocity = np.zeros(size)
        self._scratch = np.zeros(size)
        self._primed = False

    def reset(self, position: np.ndarray) -> None:
        """Start from ``position`` at rest."""
        np.copyto(self._previous, position)
        self.velocity.fill(0.0)
        self.acceleration.fill(0.0)
        self._primed = True

    def update(self, position: np.ndarray, dt_s: float) -> None:
        """One period later the reference is ``position``: refresh velocity and acceleration."""
        if not self._primed:
            self.reset(position)
            return
        vel, acc, tmp = self.velocity, self.acceleration, self._scratch
        np.copyto(self._previous_velocity, vel)
        np.subtract(position, self._previous, out=vel)
        vel /= dt_s
        np.copyto(self._previous, position)
        alpha = 1.0 - math.exp(-dt_s / self.filter_time_s) if self.filter_time_s > 0 else 1.0
        np.subtract(vel, self._previous_velocity, out=tmp)
        tmp /= dt_s
        tmp -= acc
        tmp *= alpha
        acc += tmp
        np.clip(acc, -self.acceleration_limit, self.acceleration_limit, out=acc)

    def restart_velocity(self, position: np.ndarray) -> None:
        """The reference jumps here on purpose (a foot latched at contact): keep the velocity
        and acceleration, move the origin of the next difference to ``position``."""
        np.copyto(self._previous, position)
