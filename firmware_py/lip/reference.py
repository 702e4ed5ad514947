"""The DCM reference on fixed footholds: backward recursion from rest, with double-support blends.

Englsberger-style construction (T-RO 2015):

1. *Ideal* trajectory with an instantaneous CoP switch: during step ``k`` the CoP sits at the
   stance foot centre ``u_k`` for a whole step period ``T_ss + T_ds``; after the last step it
   sits at the rest point ``u_{N+1}`` (between the last two feet) and the DCM rests there. So the
   DCM at the switch from ``u_k`` to ``u_{k+1}`` is, backwards from ``xi_sw,N = u_{N+1}``::

       xi_sw,k = u_{k+1} + (xi_sw,k+1 - u_{k+1}) e^{-omega (T_ss + T_ds)}

2. *Blend*: each double support spans ``[switch - a T_ds, switch + (1 - a) T_ds]``
   (``a = ds_blend_before_switch``); there the DCM is the cubic Hermite between the ideal DCM
   (position and velocity) at both ends, so the reference CoP ``xi - xi_dot / omega`` moves
   continuously from one foot to the next. Single support keeps the ideal exponential about
   the stance centre: its CoP is exactly ``u_k`` (the paper's ``u0``) and eq. 4 holds in it.
3. The walk starts at rest between the feet; an initial transfer (a Hermite too) carries the
   DCM to its value at the start of step 1's single support.

Every phase is stored with its nominal duration and its boundary values, and is sampled in
*phase-local* time, so a controller that re-times a step just moves on to the next phase early
or late; the end-of-single-support DCM of step ``k`` depends only on the later phases and so
stays valid whatever the current step's duration.
"""

from __future__ import annotations

import bisect
import enum
import math
from dataclasses import dataclass

from firmware_py.lip.footsteps import FootstepPlan
from firmware_py.lip.params import GaitParams
from firmware_py.lip.regions import ConvexPolygon, box_polygon, hull_of_boxes

Vec2 = tuple[float, float]
Box2 = tuple[tuple[float, float], tuple[float, float]]


class PhaseKind(enum.StrEnum):
    """What supports the robot in a phase."""

    TRANSFER = "transfer"  # the first double support, leaving rest
    SINGLE = "single"
    DOUBLE = "double"
    REST = "rest"  # after the last step, in double support, for ever


@dataclass(frozen=True, slots=True)
class Phase:
    """One phase of the reference, sampled in phase-local time ``s`` in [0, duration_s].

    Attributes:
        kind: transfer, single, double or rest.
        step: 0 for the transfer, ``k`` for step k's single and following double support,
            ``step_count + 1`` for rest.
        duration_s: nominal duration [s] (``inf`` for rest).
        cop_region: where the CoP may be (the stance CoP box, or the hull of both boxes).
        cop_box: the stance CoP box in single support, else None.
        cop_nominal: the stance centre ``u_k`` in single support; the rest point at rest;
            the CoP at the phase's end otherwise [m].
        dcm_start / dcm_end: reference DCM at the phase's ends [m].
        dcm_velocity_start / dcm_velocity_end: its velocity there [m/s].
        capture_region: hull of this and every later phase's CoP region; a DCM outside it can
            never be brought to rest again (see ``firmware_py.lipsim.fall``).
    """

    kind: PhaseKind
    step: int
    duration_s: float
    cop_region: ConvexPolygon
    cop_box: Box2 | None
    cop_nominal: Vec2
    dcm_start: Vec2
    dcm_velocity_start: Vec2
    dcm_end: Vec2
    dcm_velocity_end: Vec2
    capture_region: ConvexPolygon


@dataclass(frozen=True, slots=True)
class ReferenceSample:
    """The reference at one instant (world frame)."""

    dcm_in_world: Vec2
    dcm_velocity_in_world: Vec2
    cop_in_world: Vec2
    phase_index: int


@dataclass(frozen=True, slots=True)
class DcmReference:
    """All phases of a walk with their nominal start times [s] and the LIP ``omega`` [1/s]."""

    phases: tuple[Phase, ...]
    start_times_s: tuple[float, ...]
    omega: float

    def single_support_index(self, step: int) -> int:
        """Index in ``phases`` of step ``step``'s single support."""
        for i, phase in enumerate(self.phases):
            if phase.kind is PhaseKind.SINGLE and phase.step == step:
                return i
        raise ValueError(f"step: no single support for step {step}")

    @property
    def nominal_duration_s(self) -> float:
        """Nominal time from the start to the beginning of rest [s]."""
        return self.start_times_s[-1]


def make_dcm_reference(plan: FootstepPlan, gait: GaitParams, omega: float) -> DcmReference:
    """Build the reference of ``plan`` (see the module docstring)."""
    t_ss, t_ds, a = gait.single_support_s, gait.double_support_s, gait.ds_blend_before_switch
    n = plan.step_count
    u = [plan.sequence[k].center_in_world for k in range(1, n + 1)]
    u.append(plan.rest_point_in_world)  # u[k-1] = u_k, u[n] = u_{N+1}
    switch = [u[n]] * n  # switch[k-1] = xi_sw,k
    for k in range(n - 1, 0, -1):
        switch[k - 1] = _exp_about(u[k], switch[k], -omega * (t_ss + t_ds))
    boxes = [foot.cop_box_in_world for foot in plan.sequence]

    def capture(first_foot: int) -> ConvexPolygon:
        return hull_of_boxes(boxes[first_foot:])

    phases: list[Phase] = []
    ss_start = [_exp_about(u[k], switch[k], -omega * (a * t_ds + t_ss)) for k in range(n)]
    first = ss_start[0]
    phases.append(
        _blend(PhaseKind.TRANSFER, 0, gait.initial_transfer_s, hull_of_boxes(boxes[:2]),
               plan.start_point_in_world, (0.0, 0.0), first, _vel(first, u[0], omega),
               u[0], capture(0))
    )
    for k in range(1, n + 1):
        uk, sw = u[k - 1], switch[k - 1]
        ss_end = _exp_about(uk, sw, -omega * a * t_ds)
        phases.append(
            Phase(PhaseKind.SINGLE, k, t_ss, box_polygon(boxes[k]), boxes[k], uk,
                  ss_start[k - 1], _vel(ss_start[k - 1], uk, omega), ss_end,
                  _vel(ss_end, uk, omega), capture(k))
        )
        if t_ds > 0.0:
            nxt = u[k]
            ds_end = _exp_about(nxt, sw, omega * (1.0 - a) * t_ds) if k < n else nxt
            phases.append(
                _blend(PhaseKind.DOUBLE, k, t_ds, hull_of_boxes(boxes[k:k + 2]), ss_end,
                       _vel(ss_end, uk, omega), ds_end, _vel(ds_end, nxt, omega), nxt,
                       capture(k))
            )
    rest = plan.rest_point_in_world
    final = hull_of_boxes(boxes[-2:])
    phases.append(
        Phase(PhaseKind.REST, n + 1, math.inf, final, None, rest, rest, (0.0, 0.0), rest,
              (0.0, 0.0), final)
    )
    starts = [0.0]
    for phase in phases[:-1]:
        starts.append(starts[-1] + phase.duration_s)
    return DcmReference(tuple(phases), tuple(starts), omega)


def sample_phase(phase: Phase, time_in_phase_s: float, omega: float) -> tuple[Vec2, Vec2, Vec2]:
    """``(dcm, dcm_velocity, cop)`` of the reference ``time_in_phase_s`` [s] into ``phase``.

    Single support may be sampled past its nominal end (a lengthened step): the exponential
    about the stance centre simply continues. Blends are held at their ends outside [0, T].
    """
    if phase.kind is PhaseKind.REST:
        return phase.dcm_end, (0.0, 0.0), phase.dcm_end
    if phase.kind is PhaseKind.SINGLE:
        u = phase.cop_nominal
        dcm = _exp_about(u, phase.dcm_end, omega * (time_in_phase_s - phase.duration_s))
        return dcm, _vel(dcm, u, omega), u
    span = phase.duration_s
    tau = min(max(time_in_phase_s / span, 0.0), 1.0)
    t2, t3 = tau * tau, tau * tau * tau
    h = (2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + tau, -2 * t3 + 3 * t2, t3 - t2)
    dh = (6 * t2 - 6 * tau, 3 * t2 - 4 * tau + 1, -6 * t2 + 6 * tau, 3 * t2 - 2 * tau)
    p0, m0 = phase.dcm_start, phase.dcm_velocity_start
    p1, m1 = phase.dcm_end, phase.dcm_velocity_end
    dcm = tuple(h[0] * p0[i] + h[1] * span * m0[i] + h[2] * p1[i] + h[3] * span * m1[i]
                for i in range(2))
    vel = tuple((dh[0] * p0[i] + dh[1] * span * m0[i] + dh[2] * p1[i] + dh[3] * span * m1[i])
                / span for i in range(2))
    cop = (dcm[0] - vel[0] / omega, dcm[1] - vel[1] / omega)
    return (dcm[0], dcm[1]), (vel[0], vel[1]), cop


def dcm_reference(reference: DcmReference, time_s: float) -> ReferenceSample:
    """The nominal (never re-timed) reference at ``time_s`` [s] from the start of the walk."""
    index = max(bisect.bisect_right(reference.start_times_s, time_s) - 1, 0)
    phase = reference.phases[index]
    dcm, vel, cop = sample_phase(phase, time_s - reference.start_times_s[index], reference.omega)
    return ReferenceSample(dcm, vel, cop, index)


def _exp_about(center: Vec2, point: Vec2, exponent: float) -> Vec2:
    """``center + (point - center) e^{exponent}``: eq. 4 run forwards or backwards."""
    g = math.exp(exponent)
    return (center[0] + (point[0] - center[0]) * g, center[1] + (point[1] - center[1]) * g)


def _vel(dcm: Vec2, cop: Vec2, omega: float) -> Vec2:
    return (omega * (dcm[0] - cop[0]), omega * (dcm[1] - cop[1]))


def _blend(kind: PhaseKind, step: int, duration_s: float, region: ConvexPolygon, p0: Vec2,
           v0: Vec2, p1: Vec2, v1: Vec2, cop_end: Vec2, capture: ConvexPolygon) -> Phase:
    return Phase(kind, step, duration_s, region, None, cop_end, p0, v0, p1, v1, capture)
