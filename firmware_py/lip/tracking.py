"""The fixed-timing DCM tracking controller (paper eq. 5), its CoP clamped to the support.

Eq. 5 is the constant CoP that brings the DCM from ``xi(t0)`` to ``xi(t0 + dT)`` in ``dT``::

    u = xi(t0) / k + (1 - 1/k) xi(t0 + dT),   k = (e^{omega dT} - 1) / e^{omega dT}

that is ``u = (sigma xi - xi_T) / (sigma - 1)`` with ``sigma = e^{omega dT}``. Recomputed every
control cycle with the remaining time, it is a deadbeat DCM controller whose gain
``sigma / (sigma - 1)`` grows as the phase ends; the support polygon then clamps it, which is
what limits the push the fixed-timing walker can take. Written against a moving reference
(``xi_ref``, ``u_ref``) it is ``u = u_ref + sigma / (sigma - 1) (xi - xi_ref)``, which is the
same law when ``u_ref`` is constant (single support) and the form used in double support.
"""

from __future__ import annotations

import math

from firmware_py.lip.regions import ConvexPolygon

Vec2 = tuple[float, float]

# Floor of the remaining time [s]: below it eq. 5's gain 1/(1 - e^{-omega dT}) is unbounded.
MIN_HORIZON_S = 1e-3


def eq5_cop(dcm: Vec2, dcm_target: Vec2, remaining_time_s: float, omega: float) -> Vec2:
    """Eq. 5, unclamped: the constant CoP taking ``dcm`` to ``dcm_target`` in the time left [m]."""
    sigma = math.exp(omega * max(remaining_time_s, MIN_HORIZON_S))
    inv = 1.0 / (sigma - 1.0)
    return (
        (sigma * dcm[0] - dcm_target[0]) * inv,
        (sigma * dcm[1] - dcm_target[1]) * inv,
    )


def error_feedback_cop(
    dcm: Vec2, dcm_reference: Vec2, cop_reference: Vec2, remaining_time_s: float, omega: float
) -> Vec2:
    """Eq. 5 about a moving reference: ``u_ref + sigma / (sigma - 1) (xi - xi_ref)`` [m]."""
    sigma = math.exp(omega * max(remaining_time_s, MIN_HORIZON_S))
    gain = sigma / (sigma - 1.0)
    return (
        cop_reference[0] + gain * (dcm[0] - dcm_reference[0]),
        cop_reference[1] + gain * (dcm[1] - dcm_reference[1]),
    )


def clamped_eq5_cop(
    dcm: Vec2,
    dcm_target: Vec2,
    remaining_time_s: float,
    omega: float,
    cop_region: ConvexPolygon,
) -> Vec2:
    """Eq. 5 projected onto the CoP region (the per-axis clamp when the region is a box) [m]."""
    return cop_region.project(eq5_cop(dcm, dcm_target, remaining_time_s, omega))
