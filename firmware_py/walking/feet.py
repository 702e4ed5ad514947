"""The soles' targets: stance soles latched where they landed, the swing sole on its spline.

At the start both soles are latched where the kinematics put them; at every touchdown the
landed sole is latched where it is, not where it was aimed, so the stance legs' references do
not fight the contact (a few millimetres of landing error would otherwise become hundreds of
newtons between the legs). A new single support starts a swing from the lifted sole's latch to
its next foothold (at the support height), a re-timed step plan re-times it (and when the plan
asks for a later touchdown than the moving foot can still make without passing its brick, the
schedule gets the latest one it can make), and once the swing's time is up the schedule is told
(a contact then ends the step at once). The support region
(the stance CoP box, or the hull of both in double support) follows the latched soles.
"""

from __future__ import annotations

import numpy as np

from firmware_py.lip.reference import PhaseKind
from firmware_py.lip.regions import ConvexPolygon, box_polygon, hull_of_boxes
from firmware_py.lipsim.controller import StepPlan
from firmware_py.walking.config import SwingConfig
from firmware_py.walking.schedule import GaitSchedule
from firmware_py.walking.swing import SwingTrajectory


class FeetTargets:
    """Per-cycle sole targets [m, world], rows right and left."""

    def __init__(self, swing: SwingConfig, cop_half_extent_m: tuple[float, float]) -> None:
        self.swing = SwingTrajectory(swing)
        self.cop_half_extent_m = cop_half_extent_m
        self.stance_m = np.zeros((2, 3))  # where each sole stands, latched at contact
        self.target_m = np.zeros((2, 3))
        self.swing_velocity_m_s = np.zeros(3)
        self.swing_acceleration_m_s2 = np.zeros(3)
        self.support_height_m = 0.0
        self.swing_phase = 0.0
        self.swing_side = 0  # the side of the last swing started
        self.support_region: ConvexPolygon = box_polygon(((-1.0, 1.0), (-1.0, 1.0)))
        self._swing_step = -1
        self._swing_version = -1
        self.swing_limited = 0  # re-timings the swing could not follow

    def latch(self, soles_m: np.ndarray, sides: tuple[int, ...]) -> None:
        """The soles of ``sides`` stand where ``soles_m`` (2 x 3) says."""
        for side in sides:
            self.stance_m[side] = soles_m[side]

    def update_region(self, schedule: GaitSchedule) -> None:
        """The CoP region of the current phase around the latched soles."""
        hx, hy = self.cop_half_extent_m
        boxes = [((float(x) - hx, float(x) + hx), (float(y) - hy, float(y) + hy))
                 for x, y in self.stance_m[:, 0:2]]
        if schedule.phase.kind is PhaseKind.SINGLE:
            self.support_region = box_polygon(boxes[schedule.stance_side])
        else:
            self.support_region = hull_of_boxes(boxes)

    def update(self, schedule: GaitSchedule, now_s: float) -> np.ndarray:
        """This cycle's targets (see the module docstring); returns ``target_m``."""
        phase = schedule.phase
        np.copyto(self.target_m, self.stance_m)
        self.swing_phase = 0.0
        if phase.kind is not PhaseKind.SINGLE or schedule.step_plan is None:
            return self.target_m
        touchdown = schedule.step_plan.touchdown_time_s
        side = schedule.swing_side
        if self._swing_step != phase.step:
            _, land = schedule.swing_footholds()
            end = np.array([land.center_in_world[0], land.center_in_world[1],
                            self.support_height_m + self.swing.config.landing_clearance_m])
            self.swing.start(schedule.phase_start_s, touchdown, self.stance_m[side], end)
            self._swing_step, self._swing_version = phase.step, schedule.plan_version
            self.swing_side = side
        elif self._swing_version != schedule.plan_version:
            planned = self.swing.retime(now_s, touchdown)
            if planned < touchdown - 1e-9:
                # Later than the swing can still be: plan the latest touchdown it can do.
                plan = schedule.step_plan
                schedule.set_step_plan(StepPlan(planned, plan.dcm_target_in_world,
                                                "swing-limited"))
                self.swing_limited += 1
            self._swing_version = schedule.plan_version
        self.swing_phase = self.swing.evaluate(now_s, self.target_m[side],
                                               self.swing_velocity_m_s,
                                               self.swing_acceleration_m_s2)
        schedule.swing_complete = now_s >= self.swing.end_time_s
        return self.target_m
