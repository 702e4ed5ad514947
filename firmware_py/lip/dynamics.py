"""LIP and DCM dynamics in closed form (paper eq. 1-4), per axis and decoupled in x/y.

With the CoP ``u`` and an external horizontal force ``f`` on the CoM held constant::

    x_ddot = omega^2 (x - u) + f / m
    x_dot  = omega (xi - x)                    (eq. 3, the stable part)
    xi_dot = omega (xi - u) + f / (m omega)    (eq. 3, the divergent part, plus the push)

A constant force acts like a CoP shifted by ``-f / (m omega^2)``: the *effective* CoP
``v = u - f / (m omega^2)`` makes both equations the force-free ones, which is what gives the
exact discretisation below. Positions in metres, times in seconds, forces in newtons.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

Vec2 = tuple[float, float]


@dataclass(frozen=True, slots=True)
class LipState:
    """The pendulum's horizontal state in the world frame.

    Attributes:
        com_in_world: CoM position (x, y) [m].
        dcm_in_world: DCM ``xi = x + x_dot / omega`` (x, y) [m].
    """

    com_in_world: Vec2
    dcm_in_world: Vec2

    def com_velocity_in_world(self, omega: float) -> Vec2:
        """CoM velocity ``omega (xi - x)`` [m/s]."""
        return (
            omega * (self.dcm_in_world[0] - self.com_in_world[0]),
            omega * (self.dcm_in_world[1] - self.com_in_world[1]),
        )


def dcm_from_com(com: Vec2, com_velocity: Vec2, omega: float) -> Vec2:
    """``xi = x + x_dot / omega`` [m] (eq. 3)."""
    return (com[0] + com_velocity[0] / omega, com[1] + com_velocity[1] / omega)


def propagate_dcm(dcm: Vec2, cop: Vec2, duration_s: float, omega: float) -> Vec2:
    """DCM after ``duration_s`` under a constant CoP (eq. 4): ``(xi - u) e^{omega T} + u`` [m]."""
    grow = math.exp(omega * duration_s)
    return (
        (dcm[0] - cop[0]) * grow + cop[0],
        (dcm[1] - cop[1]) * grow + cop[1],
    )


def effective_cop(cop: Vec2, force_n: Vec2, mass_kg: float, omega: float) -> Vec2:
    """The force-free equivalent CoP ``u - f / (m omega^2)`` of a CoP and a push [m]."""
    scale = 1.0 / (mass_kg * omega * omega)
    return (cop[0] - force_n[0] * scale, cop[1] - force_n[1] * scale)


def step_lip(
    state: LipState,
    cop: Vec2,
    force_n: Vec2,
    dt: float,
    omega: float,
    mass_kg: float,
) -> LipState:
    """Advance the LIP by ``dt`` [s] with the CoP and the push force held constant (exact).

    The solution is ``x(s) = v + a e^{omega s} + b e^{-omega s}`` with ``v`` the effective CoP,
    ``a = (xi0 - v) / 2`` and ``b = x0 - v - a``; then ``xi(s) = v + 2 a e^{omega s}``.
    """
    v = effective_cop(cop, force_n, mass_kg, omega)
    grow = math.exp(omega * dt)
    decay = 1.0 / grow
    com = [0.0, 0.0]
    dcm = [0.0, 0.0]
    for k in range(2):
        a = 0.5 * (state.dcm_in_world[k] - v[k])
        b = state.com_in_world[k] - v[k] - a
        com[k] = v[k] + a * grow + b * decay
        dcm[k] = v[k] + 2.0 * a * grow
    return LipState((com[0], com[1]), (dcm[0], dcm[1]))


def dcm_impulse_shift(impulse_ns: float, mass_kg: float, omega: float) -> float:
    """DCM jump ``J / (m omega)`` [m] of an instantaneous impulse ``J`` [N s]."""
    return impulse_ns / (mass_kg * omega)
