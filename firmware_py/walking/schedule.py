"""Where the walk is: the phase of the DCM reference, when it began, and the step plan.

The phases are those of :func:`firmware_py.lip.make_dcm_reference` (transfer, single and double
supports, rest), entered on the controller's clock. The walk begins ``settle_s`` after
:meth:`GaitSchedule.start` (double support at rest until then). Double supports and the
transfer last their nominal time. A single support ends at its step plan's touchdown (fixed:
nominal; optimized: the planner's, within [T_min, T_max]), confirmed by the swing foot's ankle
F/T: it ends

- at the planned touchdown if the swing foot is loaded then,
- earlier, at the first loaded cycle within ``early_window_s`` before it, or at any time once the
  controller has marked the swing complete (:attr:`GaitSchedule.swing_complete`: the sole
  reached its brick while a later re-timing was still waiting) (an early touchdown),
- or, if no contact comes, ``confirm_timeout_s`` after it (the foot then stands anyway).

:meth:`GaitSchedule.advance` is idempotent for a given time; the planner calls it at 10 Hz and
the controller every cycle. Events (touchdowns, lift-offs) are appended to plain lists, a few
per step, never per cycle.
"""

from __future__ import annotations

import numpy as np

from firmware_py.lip.footsteps import Foothold, FootstepPlan
from firmware_py.lip.reference import DcmReference, Phase, PhaseKind
from firmware_py.lipsim.controller import StepPlan, nominal_step_plan
from firmware_py.walking.config import TouchdownConfig
from protocol.telemetry.codes import SupportPhase

RIGHT, LEFT = 0, 1


class GaitSchedule:
    """The walk's phase machine (see the module docstring)."""

    def __init__(self, footsteps: FootstepPlan, reference: DcmReference,
                 touchdown: TouchdownConfig, settle_s: float) -> None:
        self.footsteps = footsteps
        self.reference = reference
        self.touchdown = touchdown
        self.settle_s = settle_s
        self.started = False
        self.walk_start_s = 0.0
        self.phase_index = 0
        self.phase_start_s = 0.0
        self.step_plan: StepPlan | None = None
        self.plan_version = 0  # bumped whenever ``step_plan`` changes
        self.single_support_starts_s: list[float] = []
        self.touchdown_times_s: list[float] = []
        self.step_durations_s: list[float] = []
        self.early_touchdowns = 0
        self.late_touchdowns = 0
        self.swing_complete = False  # set by the controller when the swing has reached its end

    def start(self, now_s: float) -> None:
        """Begin: rest in double support, the walk's transfer ``settle_s`` from now."""
        self.started = True
        self.walk_start_s = now_s + self.settle_s
        self.phase_index = 0
        self.phase_start_s = self.walk_start_s
        self._set_plan(None)
        self.single_support_starts_s.clear()
        self.touchdown_times_s.clear()
        self.step_durations_s.clear()
        self.early_touchdowns = self.late_touchdowns = 0

    @property
    def phase(self) -> Phase:
        """The current phase of the reference."""
        return self.reference.phases[self.phase_index]

    def time_in_phase(self, now_s: float) -> float:
        """Time since the phase began [s] (0 while settling before the walk)."""
        return max(now_s - self.phase_start_s, 0.0)

    def set_step_plan(self, plan: StepPlan) -> None:
        """The planner's re-timed plan for the current single support."""
        if self.phase.kind is PhaseKind.SINGLE:
            self._set_plan(plan)

    def _set_plan(self, plan: StepPlan | None) -> None:
        self.step_plan = plan
        self.plan_version += 1

    def advance(self, now_s: float, foot_loaded: np.ndarray) -> bool:
        """Move past every phase that has ended at ``now_s`` [s]; True if the phase changed.

        ``foot_loaded``: ankle F/T contact of the right and left foot.
        """
        if not self.started:
            self.start(now_s)
        before = self.phase_index
        while True:
            phase = self.phase
            if phase.kind is PhaseKind.REST:
                break
            if phase.kind is PhaseKind.SINGLE and self.step_plan is not None:
                if not self._touchdown_now(now_s, bool(foot_loaded[self.swing_side])):
                    break
                self.touchdown_times_s.append(now_s)
                self.step_durations_s.append(round(now_s - self.phase_start_s, 9))
            elif now_s < self.phase_start_s + phase.duration_s - 1e-9:
                break
            self.phase_index += 1
            self.phase_start_s = now_s
            self.swing_complete = False
            self._set_plan(None)
            nxt = self.phase
            if nxt.kind is PhaseKind.SINGLE:
                self._set_plan(nominal_step_plan(nxt, now_s))
                self.single_support_starts_s.append(now_s)
        return self.phase_index != before

    def _touchdown_now(self, now_s: float, swing_loaded: bool) -> bool:
        assert self.step_plan is not None
        planned = self.step_plan.touchdown_time_s
        window = now_s >= planned - self.touchdown.early_window_s - 1e-9
        if swing_loaded and (window or self.swing_complete):
            if now_s < planned - 1e-9:
                self.early_touchdowns += 1
            return True
        if now_s >= planned + self.touchdown.confirm_timeout_s - 1e-9:
            self.late_touchdowns += 1
            return True
        return False

    # What the phase means for the feet -------------------------------------------------

    @property
    def step(self) -> int:
        """The current step (0 in the transfer, ``step_count + 1`` at rest)."""
        return self.phase.step

    @property
    def stance_side(self) -> int:
        """RIGHT or LEFT: the foot carrying the robot in single support (or the one that will
        in the transfer, or the front one in a double support)."""
        step = min(max(self.phase.step, 1), self.footsteps.step_count)
        foot = self.footsteps.sequence[step] if self.phase.kind is not PhaseKind.DOUBLE \
            else self.footsteps.sequence[min(step + 1, len(self.footsteps.sequence) - 1)]
        return LEFT if foot.is_left else RIGHT

    @property
    def swing_side(self) -> int:
        """The other foot."""
        return 1 - self.stance_side

    @property
    def support_phase(self) -> SupportPhase:
        """LEFT or RIGHT in single support, DOUBLE otherwise."""
        if self.phase.kind is not PhaseKind.SINGLE:
            return SupportPhase.DOUBLE
        return SupportPhase.LEFT if self.stance_side == LEFT else SupportPhase.RIGHT

    def swing_footholds(self) -> tuple[Foothold, Foothold]:
        """Lift-off and landing footholds of the current (or coming) step."""
        step = min(max(self.phase.step, 1), self.footsteps.step_count)
        if self.phase.kind is PhaseKind.DOUBLE:
            step = min(step + 1, self.footsteps.step_count)
        return self.footsteps.sequence[step - 1], self.footsteps.sequence[step + 1]

    def foot_positions_xy(self, out: np.ndarray) -> np.ndarray:
        """Where each foot stands (rows right, left; x, y [m]) between swings: the footholds
        of the last touchdown of each side up to the current phase."""
        seq = self.footsteps.sequence
        k = self.phase.step
        if self.phase.kind is PhaseKind.SINGLE:
            last = k  # the stance foot's foothold; the swing foot's is seq[k - 1]
        elif self.phase.kind is PhaseKind.TRANSFER:
            last = 1
        else:
            last = min(k + 1, len(seq) - 1)
        for index in (last, last - 1):
            foot = seq[index]
            out[LEFT if foot.is_left else RIGHT] = foot.center_in_world
        return out
