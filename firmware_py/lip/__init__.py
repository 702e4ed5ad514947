"""LIP/DCM maths for walking on fixed footholds (paper eq. 1-5), independent of any simulator.

- :mod:`.params`: the pendulum and gait parameters (frozen dataclasses, robot.md defaults).
- :mod:`.dynamics`: eq. 3-4 in closed form and the exact LIP step under a constant CoP and push.
- :mod:`.footsteps`: ``make_footstep_plan(gait) -> FootstepPlan``.
- :mod:`.regions`: CoP boxes and double-support hulls (clamp, contain, support function).
- :mod:`.reference`: ``make_dcm_reference(plan, gait, omega)`` (backward recursion from rest with
  double-support blends) and ``dcm_reference(reference, t)`` / ``sample_phase``.
- :mod:`.tracking`: the fixed-timing eq. 5 controller, clamped to the support.
"""

from firmware_py.lip.dynamics import LipState, dcm_from_com, propagate_dcm, step_lip
from firmware_py.lip.footsteps import Foothold, FootstepPlan, make_footstep_plan
from firmware_py.lip.params import GaitParams, LipParams, natural_frequency
from firmware_py.lip.reference import (
    DcmReference,
    Phase,
    PhaseKind,
    ReferenceSample,
    dcm_reference,
    make_dcm_reference,
    sample_phase,
)
from firmware_py.lip.tracking import clamped_eq5_cop, eq5_cop, error_feedback_cop

__all__ = [
    "DcmReference",
    "Foothold",
    "FootstepPlan",
    "GaitParams",
    "LipParams",
    "LipState",
    "Phase",
    "PhaseKind",
    "ReferenceSample",
    "clamped_eq5_cop",
    "dcm_from_com",
    "dcm_reference",
    "eq5_cop",
    "error_feedback_cop",
    "make_dcm_reference",
    "make_footstep_plan",
    "natural_frequency",
    "propagate_dcm",
    "sample_phase",
    "step_lip",
]
