"""The CoP command of every cycle: the LIP walker's law, with a configurable double-support horizon.

Single support and rest are exactly :func:`firmware_py.lipsim.controller.cop_command` (eq. 5
for the plan, clamped to the stance box; at rest about the rest point). In a double support (and
the initial transfer, the first double support)
the LIP walker aims eq. 5 at the *next* touchdown, ``T_ds - t + T_ss`` ahead; its feedback gain
``sigma / (sigma - 1)`` is then only about 1.06, so a DCM error left by a re-timed or early
touchdown is carried whole into the next single support, where the CoP box is a third of the
double-support hull (the paper's "future work": the DCM can be controlled more flexibly in
double support). This is the same law with the horizon ``T_ds - t + ds_horizon_s``: with
``ds_horizon_s = T_ss`` it is the LIP walker's; shorter corrects the error while both feet are
down (the hull clamps the CoP).
"""

from __future__ import annotations

from firmware_py.lip.reference import Phase, PhaseKind, sample_phase
from firmware_py.lip.tracking import error_feedback_cop
from firmware_py.lipsim.config import WalkConfig
from firmware_py.lipsim.controller import StepPlan, cop_command, zoh_feedforward_cop

Vec2 = tuple[float, float]


def walking_cop_command(
    phase: Phase,
    time_in_phase_s: float,
    now_s: float,
    dcm_measured: Vec2,
    plan: StepPlan | None,
    config: WalkConfig,
    ds_horizon_s: float,
) -> tuple[Vec2, Vec2]:
    """``(cop_command, cop_nominal)`` [m] (see the module docstring)."""
    if phase.kind is not PhaseKind.DOUBLE and phase.kind is not PhaseKind.TRANSFER:
        return cop_command(phase, time_in_phase_s, now_s, dcm_measured, plan, config)
    omega, dt = config.lip.omega, config.control_period_s
    dcm_ref, _, _ = sample_phase(phase, time_in_phase_s, omega)
    dcm_next, _, _ = sample_phase(phase, time_in_phase_s + dt, omega)
    cop_ref = zoh_feedforward_cop(dcm_ref, dcm_next, dt, omega)
    remaining = max(phase.duration_s - time_in_phase_s, 0.0) + ds_horizon_s
    raw = error_feedback_cop(dcm_measured, dcm_ref, cop_ref, remaining, omega)
    return phase.cop_region.project(raw), cop_ref
