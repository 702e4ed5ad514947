"""LIP/DCM closed forms (eq. 1-4) against numerical integration and each other."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from firmware_py.errors import ProblemError
from firmware_py.lip.dynamics import (
    LipState,
    dcm_from_com,
    dcm_impulse_shift,
    effective_cop,
    propagate_dcm,
    step_lip,
)
from firmware_py.lip.params import LipParams, natural_frequency

OMEGA = LipParams().omega
MASS = LipParams().mass_kg
coord = st.floats(-1.0, 1.0)


def test_natural_frequency_of_the_robot_md_parameters() -> None:
    assert abs(OMEGA - 3.8829) < 1e-4
    assert natural_frequency(0.65, 9.80) == OMEGA
    with pytest.raises(ProblemError, match="com_height_m"):
        natural_frequency(0.0)


@settings(max_examples=30, deadline=None)
@given(coord, coord, coord, coord, coord, coord, st.floats(-200, 200), st.floats(0.001, 0.6))
def test_step_lip_matches_numerical_integration_with_a_push(
    x: float, y: float, vx: float, vy: float, ux: float, uy: float, fx: float, dt: float
) -> None:
    state = LipState((x, y), dcm_from_com((x, y), (vx, vy), OMEGA))

    def rhs(_: float, s: np.ndarray) -> list[float]:
        return [s[2], s[3], OMEGA**2 * (s[0] - ux) + fx / MASS, OMEGA**2 * (s[1] - uy)]

    sol = solve_ivp(rhs, (0.0, dt), [x, y, vx, vy], rtol=1e-11, atol=1e-12)
    end = step_lip(state, (ux, uy), (fx, 0.0), dt, OMEGA, MASS)
    com_ref = sol.y[:2, -1]
    dcm_ref = dcm_from_com(tuple(com_ref), tuple(sol.y[2:, -1]), OMEGA)
    assert end.com_in_world == pytest.approx(tuple(com_ref), abs=1e-7)
    assert end.dcm_in_world == pytest.approx(dcm_ref, abs=1e-7)
    assert end.com_velocity_in_world(OMEGA) == pytest.approx(tuple(sol.y[2:, -1]), abs=1e-6)


@given(coord, coord, coord, coord, st.floats(0.0, 1.0))
def test_dcm_of_step_lip_is_eq4(xi_x: float, xi_y: float, ux: float, uy: float, t: float) -> None:
    state = LipState((0.0, 0.0), (xi_x, xi_y))
    end = step_lip(state, (ux, uy), (0.0, 0.0), t, OMEGA, MASS)
    assert end.dcm_in_world == pytest.approx(propagate_dcm((xi_x, xi_y), (ux, uy), t, OMEGA),
                                             abs=1e-9)


def test_a_force_acts_like_a_shifted_cop() -> None:
    shifted = effective_cop((0.1, 0.0), (MASS * OMEGA**2 * 0.02, 0.0), MASS, OMEGA)
    assert shifted == pytest.approx((0.08, 0.0))


def test_a_short_push_moves_the_dcm_by_the_impulse_over_m_omega() -> None:
    state = LipState((0.0, 0.0), (0.0, 0.0))
    end = step_lip(state, (0.0, 0.0), (10000.0, 0.0), 1e-3, OMEGA, MASS)  # 10 N s
    assert end.dcm_in_world[0] == pytest.approx(dcm_impulse_shift(10.0, MASS, OMEGA), rel=1e-2)
    assert dcm_impulse_shift(10.0, MASS, OMEGA) == pytest.approx(0.0572, abs=1e-4)
    assert math.isclose(end.dcm_in_world[1], 0.0)
