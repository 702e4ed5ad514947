"""The fixed-timing controller of eq. 5."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from firmware_py.lip.dynamics import propagate_dcm
from firmware_py.lip.params import LipParams
from firmware_py.lip.regions import box_polygon
from firmware_py.lip.tracking import clamped_eq5_cop, eq5_cop, error_feedback_cop

OMEGA = LipParams().omega
BOX = ((0.21, 0.39), (0.035, 0.125))
coord = st.floats(-0.3, 0.6)


@given(coord, coord, coord, coord, st.floats(0.01, 1.0))
def test_eq5_brings_the_dcm_to_the_target(x: float, y: float, tx: float, ty: float,
                                          dt: float) -> None:
    u = eq5_cop((x, y), (tx, ty), dt, OMEGA)
    assert propagate_dcm((x, y), u, dt, OMEGA) == pytest.approx((tx, ty), abs=1e-9)


def test_eq5_is_the_papers_k_form() -> None:
    dt, xi0, xi_t = 0.3, (0.31, 0.07), (0.42, -0.03)
    k = (math.exp(OMEGA * dt) - 1.0) / math.exp(OMEGA * dt)
    expect = tuple(xi0[i] / k + (1 - 1 / k) * xi_t[i] for i in range(2))
    assert eq5_cop(xi0, xi_t, dt, OMEGA) == pytest.approx(expect)


@given(coord, coord, st.floats(0.0, 0.6))
def test_clamped_eq5_stays_in_the_box(x: float, y: float, dt: float) -> None:
    u = clamped_eq5_cop((x, y), (0.42, -0.03), dt, OMEGA, box_polygon(BOX))
    assert BOX[0][0] - 1e-12 <= u[0] <= BOX[0][1] + 1e-12
    assert BOX[1][0] - 1e-12 <= u[1] <= BOX[1][1] + 1e-12


def test_error_form_equals_eq5_about_a_constant_cop_reference() -> None:
    u_ref, target, dt = (0.3, 0.08), (0.4185, -0.0334), 0.35
    xi_ref = propagate_dcm(target, u_ref, -dt, OMEGA)  # on the reference now
    measured = (xi_ref[0] + 0.02, xi_ref[1] - 0.01)
    assert error_feedback_cop(measured, xi_ref, u_ref, dt, OMEGA) == pytest.approx(
        eq5_cop(measured, target, dt, OMEGA))
    assert eq5_cop(xi_ref, target, dt, OMEGA) == pytest.approx(u_ref)
