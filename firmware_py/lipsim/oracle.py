"""The oracle: the largest push the LIP on these footholds can survive at all.

Question. The walk is at its nominal state ``xi0`` at the push onset, ``t_on`` into single
support of step ``K``. A force ``F d`` (``|d| = 1``) acts from then for ``D``; the oracle knows
the whole push at onset (it does not have to react causally, but cannot prepare before it).
Is there a CoP history in the CoP regions (the stance box in single support, the hull of both
feet in double support) and single-support durations in ``[T_min, T_max]`` (the current one
also ``>= t_on``: touchdown may be at once, or during the push; double supports fixed) that
brings the DCM into the final double-support polygon ``P``, i.e. walks the remaining footholds
and stops? The oracle is the largest such ``F``.

Formulation. Over a segment ``[a, b]`` with constant effective CoP ``v``,
``e^{-omega b} xi(b) = e^{-omega a} xi(a) - (e^{-omega a} - e^{-omega b}) v``; telescoping::

    xi0 + F c d = e^{-omega t_end} q + sum_i W_i u_i,   q in P, u_i in R_i,
    W_i = e^{-omega a_i} - e^{-omega b_i},  c = (1 - e^{-omega D}) / (m omega^2)

(times from the onset; ``[a_i, b_i]`` is phase ``i``, and the push shifts ``xi0`` the same in
whatever phase it falls).
For fixed durations this is a linear program in ``(q, u_i, F)``: maximise ``F``
(:func:`max_force_lp`, scipy's linprog). A constant CoP per phase loses nothing: the end
state depends on a CoP history only through its positively weighted mean over each phase,
which lies in the (convex) region. The right-hand side ranges over the Minkowski sum
``V = e^{-omega t_end} P + sum_i W_i R_i``, a polygon whose edge normals are those of the
summands, with support function ``h_V(n) = e^{-omega t_end} h_P(n) + sum_i W_i h_{R_i}(n)``. So
the LP has the closed form used for speed (:func:`max_force`)::

    F_max = min over normals n with n.d > 0 of (h_V(n) - n.xi0) / (c n.d)

(a ray cast from ``xi0`` along ``d``; it counts only if the ray meets ``V`` at some ``F >= 0``:
the normals with ``n.d < 0`` give the lower end of the feasible interval of ``F``, which need
not contain 0, since a push can be what makes a given timing work).

``c`` does not depend on the timing: only the ``W_i`` do. The timing search
(:func:`oracle_max_force`) is a grid over the first ``len(grid)`` durations (the rest nominal;
the first is the *remaining* single support of step ``K``)
followed by a bounded Powell refinement of all of them; a finite search, so the result is a
lower bound of the model's true limit (it could be beaten by a timing it did not try).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, minimize

from firmware_py.lip.params import GaitParams, LipParams
from firmware_py.lip.reference import DcmReference, PhaseKind, sample_phase
from firmware_py.lip.regions import ConvexPolygon

Vec2 = tuple[float, float]

# Objective value of an unrecoverable timing in the refinement (a finite stand-in for +inf).
UNRECOVERABLE_PENALTY = 1e9


@dataclass(frozen=True, slots=True)
class OracleResult:
    """The oracle's answer for one push.

    Attributes:
        max_force_n: the largest survivable force [N] (0 if even no push is unrecoverable).
        single_support_durations_s: the durations of steps K..N that achieve it [s] (the first
            one whole, from the start of step K's single support).
    """

    max_force_n: float
    single_support_durations_s: tuple[float, ...]


@dataclass(frozen=True)
class OracleModel:
    """Everything about the remaining walk that does not depend on the push or the timing."""

    dcm_start: np.ndarray  # xi0 (2,) [m], at the onset
    onset_s: float  # t_on, time into step K's single support [s]
    normals: np.ndarray  # (k, 2) every edge normal of every region
    support: np.ndarray  # (phases + 1, k): h_R(n) per phase region, last row P
    is_single: np.ndarray  # (phases,) bool
    fixed_durations_s: np.ndarray  # (phases,) double-support durations (0 for single)
    nominal_single_s: int  # count of single supports (steps K..N)
    omega: float
    mass_kg: float
    regions: tuple[ConvexPolygon, ...]  # per phase, then P


def oracle_model(reference: DcmReference, lip: LipParams, step: int, onset_s: float
                 ) -> OracleModel:
    """The model of the walk from ``onset_s`` [s] into step ``step``'s single support."""
    first = reference.single_support_index(step)
    xi0, _, _ = sample_phase(reference.phases[first], onset_s, lip.omega)
    phases = reference.phases[first:-1]
    regions = (*(p.cop_region for p in phases), reference.phases[-1].cop_region)
    normals = _unique_normals(regions)
    support = np.array([[r.support((n[0], n[1])) for n in normals] for r in regions])
    single = np.array([p.kind is PhaseKind.SINGLE for p in phases])
    fixed = np.array([0.0 if s else p.duration_s for p, s in zip(phases, single, strict=True)])
    return OracleModel(np.array(xi0), onset_s, normals, support, single, fixed,
                       int(single.sum()), lip.omega, lip.mass_kg, regions)


def push_gain(model: OracleModel, duration_s: float) -> float:
    """``c`` [m/N]: how far a unit force moves ``xi0`` in the discounted frame."""
    w = model.omega
    return -math.expm1(-w * duration_s) / (model.mass_kg * w * w)


def viability_slack(model: OracleModel, durations_s: np.ndarray) -> np.ndarray:
    """``h_V(n) - n . xi0`` [m] per normal for a batch of durations ``(..., K..N)``.

    The first duration is the single support of step K remaining after the onset [s]. All
    entries >= 0 iff the DCM ``xi0`` can be brought to rest with these durations and no push.
    """
    dur = np.broadcast_to(model.fixed_durations_s, durations_s.shape[:-1] + model.is_single.shape
                          ).copy()
    dur[..., model.is_single] = durations_s
    ends = np.cumsum(dur, axis=-1)
    starts = ends - dur
    weights = np.exp(-model.omega * starts) - np.exp(-model.omega * ends)
    h = weights @ model.support[:-1] + np.exp(-model.omega * ends[..., -1:]) * model.support[-1]
    return h - model.normals @ model.dcm_start


def max_force(model: OracleModel, durations_s: np.ndarray, direction: Vec2, gain: float
              ) -> np.ndarray:
    """Closed-form ``F_max`` [N] for a batch of single-support durations ``(..., K..N)``.

    Returns ``-inf`` where no ``F >= 0`` is recoverable with these durations.
    """
    slack = viability_slack(model, durations_s)
    nd = model.normals @ np.asarray(direction)
    safe = np.where(np.abs(nd) > 1e-12, nd, 1.0) * gain
    upper = np.where(nd > 1e-12, slack / safe, np.inf).min(axis=-1)
    lower = np.maximum(np.where(nd < -1e-12, slack / safe, -np.inf).max(axis=-1), 0.0)
    parallel_ok = np.where(np.abs(nd) <= 1e-12, slack, 0.0).min(axis=-1) >= -1e-12
    return np.where(parallel_ok & (upper >= lower - 1e-9), upper, -np.inf)


def oracle_max_force(model: OracleModel, gait: GaitParams, duration_s: float,
                     direction_rad: float, grid: Sequence[int] = (27, 14, 14)) -> OracleResult:
    """Search the single-support durations for the largest survivable push (module doc)."""
    direction = (math.cos(direction_rad), math.sin(direction_rad))
    gain = push_gain(model, duration_s)
    count = model.nominal_single_s
    lo = np.full(count, gait.single_support_min_s)
    hi = np.full(count, gait.single_support_max_s)
    nominal = np.full(count, gait.single_support_s)
    lo[0], hi[0] = max(lo[0] - model.onset_s, 0.0), hi[0] - model.onset_s
    nominal[0] = min(max(nominal[0] - model.onset_s, lo[0]), hi[0])
    axes = [np.linspace(lo[i], hi[i], g) for i, g in enumerate(grid[:count])]
    combos = np.array(list(itertools.product(*axes)))
    full = np.tile(nominal, (combos.shape[0], 1))
    full[:, : combos.shape[1]] = combos
    values = max_force(model, full, direction, gain)
    best = full[int(np.argmax(values))]

    def negative(x: np.ndarray) -> float:
        value = float(max_force(model, np.clip(x, lo, hi)[None, :], direction, gain)[0])
        return -value if math.isfinite(value) else UNRECOVERABLE_PENALTY

    refined = minimize(negative, best, method="Powell", bounds=list(zip(lo, hi, strict=True)),
                       options={"xtol": 1e-4, "ftol": 1e-6, "maxfev": 4000})
    candidate = np.clip(refined.x, lo, hi)
    if -negative(candidate) > -negative(best):
        best = candidate
    force = max(-negative(best), 0.0)
    durations = best.copy()
    durations[0] += model.onset_s
    return OracleResult(force, tuple(float(t) for t in durations))


def max_force_lp(model: OracleModel, durations_s: Sequence[float], direction: Vec2,
                 gain: float) -> float:
    """The same ``F_max`` [N] as :func:`max_force`, as a linear program (scipy linprog).

    Variables ``(u_1..u_n, q, F)``; equality ``sum W_i u_i + e^{-omega t_end} q - F c d =
    xi0``; ``u_i`` in ``R_i``, ``q`` in ``P`` as half-planes. An independent cross-check.
    """
    dur = model.fixed_durations_s.copy()
    dur[model.is_single] = durations_s
    ends = np.cumsum(dur)
    starts = ends - dur
    coeff = list(np.exp(-model.omega * starts) - np.exp(-model.omega * ends))
    coeff.append(math.exp(-model.omega * ends[-1]))
    count = len(model.regions)
    a_eq = np.zeros((2, 2 * count + 1))
    a_ub_rows, b_ub = [], []
    for i, (region, w) in enumerate(zip(model.regions, coeff, strict=True)):
        a_eq[0, 2 * i], a_eq[1, 2 * i + 1] = w, w
        for n, h in zip(region.normals, region.offsets, strict=True):
            row = np.zeros(2 * count + 1)
            row[2 * i: 2 * i + 2] = n
            a_ub_rows.append(row)
            b_ub.append(h)
    a_eq[:, -1] = [-gain * direction[0], -gain * direction[1]]
    cost = np.zeros(2 * count + 1)
    cost[-1] = -1.0
    res = linprog(cost, A_ub=np.array(a_ub_rows), b_ub=np.array(b_ub), A_eq=a_eq,
                  b_eq=model.dcm_start, bounds=[(None, None)] * (2 * count) + [(0.0, None)],
                  method="highs")
    return float(res.x[-1]) if res.status == 0 else -math.inf


def _unique_normals(regions: Sequence[ConvexPolygon]) -> np.ndarray:
    seen: dict[tuple[float, float], tuple[float, float]] = {}
    for region in regions:
        for n in region.normals:
            seen.setdefault((round(n[0], 9), round(n[1], 9)), n)
    return np.array(list(seen.values()))
