"""The fall criterion: the DCM has left what the remaining fixed footholds can still capture.

Definition. Let the walk be in phase ``i`` with the true DCM ``xi``. It has *fallen* when no
CoP history inside the remaining CoP regions (the stance box in single support, the hull of
both feet in double support, the final double support at the end) and no single-support
durations within ``[T_min, T_max]`` (the current one counted from its start) can bring
``xi`` into the final double-support polygon ``P``, with no further external force.

The test. For fixed durations the set of DCMs that can be brought to rest is the Minkowski sum
``V = sum_i W_i R_i + e^{-omega t_end} P`` (see :mod:`~firmware_py.lipsim.oracle`; the
weights are the phases' discounted time masses and sum to 1), with support function
``h_V(n) = h_0(n) + sum_{i >= 1} (h_i(n) - h_{i-1}(n)) e^{-omega a_i}`` (Abel summation,
``a_i`` the start of phase ``i`` from now). For one normal ``n`` the largest ``h_V(n)`` over
all durations is a backward recursion, exact because each term is monotone in each duration::

    G_last = 0,   G_j = max over d_j in [lo_j, hi_j] of e^{-omega d_j} (h_{j+1} - h_j + G_{j+1})

(the shortest duration if the bracket is >= 0, else the longest), ``max h_V(n) = h_i + G_i``.
The walk has fallen if ``n . xi > max h_V(n)`` for some edge normal ``n`` of any remaining
region. This is a *sound* test: it never calls a capturable DCM fallen (each normal may use
its own timing, so a few doomed states pass it until they fail a later check, at the latest
when the DCM leaves the hull of the remaining regions). A second, per-cycle check is that hull
(``Phase.capture_region``): outside it the DCM diverges whatever the CoP and the timing.
A later push that could rescue a fallen walk is not considered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from firmware_py.lip.params import GaitParams
from firmware_py.lip.reference import DcmReference, Phase, PhaseKind

Vec2 = tuple[float, float]

FALL_TOLERANCE_M = 1e-9


@dataclass(frozen=True)
class FallModel:
    """Per-phase data of the timing-aware test, built once per walk."""

    normals: np.ndarray  # (k, 2) edge normals of every CoP region of the walk
    support: np.ndarray  # (phases, k) support value of each phase's region along each normal
    duration_low_s: np.ndarray  # (phases,) shortest duration of each phase
    duration_high_s: np.ndarray  # (phases,) longest
    omega: float


def make_fall_model(reference: DcmReference, gait: GaitParams) -> FallModel:
    """The :class:`FallModel` of a walk."""
    seen: dict[tuple[float, float], Vec2] = {}
    for phase in reference.phases:
        for n in phase.cop_region.normals:
            seen.setdefault((round(n[0], 9), round(n[1], 9)), n)
    normals = np.array(list(seen.values()))
    support = np.array([[p.cop_region.support((n[0], n[1])) for n in normals]
                        for p in reference.phases])
    single = [p.kind is PhaseKind.SINGLE for p in reference.phases]
    low = [gait.single_support_min_s if s else p.duration_s
           for p, s in zip(reference.phases, single, strict=True)]
    high = [gait.single_support_max_s if s else p.duration_s
            for p, s in zip(reference.phases, single, strict=True)]
    return FallModel(normals, support, np.array(low), np.array(high), reference.omega)


def has_left_hull(phase: Phase, dcm_in_world: Vec2) -> bool:
    """True if the DCM [m] is outside the hull of the remaining CoP regions."""
    return phase.capture_region.violation(dcm_in_world) > FALL_TOLERANCE_M


def capture_margin_m(model: FallModel, index: int, time_in_phase_s: float,
                     dcm_in_world: Vec2) -> float:
    """``min_n (max h_V(n) - n . xi)`` [m]: < 0 means a certain fall (see the module doc)."""
    low = model.duration_low_s[index:].copy()
    high = model.duration_high_s[index:].copy()
    if math.isfinite(high[0]):  # the current phase: only what is left of it
        low[0] = max(low[0] - time_in_phase_s, 0.0)
        high[0] = max(high[0] - time_in_phase_s, low[0])
    support = model.support[index:]
    togo = np.zeros(model.normals.shape[0])
    for j in range(support.shape[0] - 2, -1, -1):
        bracket = support[j + 1] - support[j] + togo
        duration = np.where(bracket >= 0.0, low[j], high[j])
        togo = np.exp(-model.omega * duration) * bracket
    reach = support[0] + togo
    return float(np.min(reach - model.normals @ np.asarray(dcm_in_world)))


def has_fallen(model: FallModel, phase: Phase, index: int, time_in_phase_s: float,
               dcm_in_world: Vec2) -> bool:
    """Both checks of the module docstring."""
    if has_left_hull(phase, dcm_in_world):
        return True
    return capture_margin_m(model, index, time_in_phase_s, dcm_in_world) < -FALL_TOLERANCE_M
