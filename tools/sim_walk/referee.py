"""The referee of a walk: what happened, judged after every cycle from truth and stage state.

After each cycle of the walk (:meth:`Referee.after_cycle`) it

- accumulates the RMS CoP error (:data:`RMS_COP_DEFINITION`): the CoP the robot measured
  (the estimator's, from both ankle F/T sensors) against the plan's nominal CoP (the
  controller's ``cop_nominal_in_world``: the stance sole centre in single support, the
  blended reference CoP in double support), every cycle from the start of the walk (after the
  settle) to rest or to the fall; the same with the plant's contact CoP (truth) and with the
  controller's CoP command (the LIP walker's definition) for comparison;
- checks each landing ``landing_check_delay_s`` after its touchdown: the landed sole centre's
  horizontal distance from its foothold (brick) centre, from the plant;
- notes every push the estimator detected (its ``push_count`` went up): when, and how large
  the DCM error was;
- counts the unloaded cycles: the ground carrying less than ``unloaded_force_fraction`` of
  the robot's weight on its feet (the plant's truth), a landing's bounce;
- watches the joint speeds the robot measured against each motor's rated speed
  (:class:`~tools.sim_walk.speed.JointSpeedWatch`; with their speed-torque line on, the
  emulated motors brake past it, without it they do not limit speed at all);
- calls a fall (the plant's truth): pelvis lower than ``fall_height_fraction`` of the LIP
  height above the support, trunk tilt past ``fall_tilt_deg``, or any link but a foot touching
  the terrain;
- ends the walk ``rest_s`` after the gait schedule reached rest.
"""

from __future__ import annotations

import math

from firmware_py.lip.reference import PhaseKind
from firmware_py.runtime.state import RobotState
from sim_bus.plant import ContactPoint, Plant
from sim_bus.plant.frames import rotation_from_quaternion
from sim_bus.plant.sensing import center_of_pressure
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.speed import JointSpeedWatch
from tools.sim_walk.stages import WalkingStages

RMS_COP_DEFINITION = (
    "delta_u_RMS = sqrt(mean(du_x^2 + du_y^2)), du = CoP measured by the robot (estimator, "
    "both ankle F/T) - the plan's nominal CoP (stance sole centre in single support, the "
    "blended reference CoP in double support), every 5 ms cycle from the start of the walk "
    "(after the settle) to rest or to the fall"
)

RMS_COP_COMMAND_DEFINITION = (
    "du = the controller's CoP command (the DCM controller's u_t, before the CoP loop) - the "
    "same nominal CoP, the same cycles: the CoP modification the paper's optimization "
    "minimizes (||u_t - u_0||, eqs. 6-7)"
)

REST = "rest"
#: The glue's stop reason when ``SimWalkConfig.stop_after_s`` ended the run (not a fall).
STOP_AFTER = "stop_after_s"


class Referee:
    """Judges the walk cycle by cycle (see the module docstring)."""

    def __init__(self, config: SimWalkConfig, stages: WalkingStages, plant: Plant,
                 state: RobotState) -> None:
        self.config = config
        self.stages = stages
        self.plant = plant
        self.state = state
        d = plant.description
        self.sole_frames = {foot.side: foot.sole_frame for foot in d.feet}
        self.foot_links = tuple(foot.link for foot in d.feet)
        self.support_height_m = plant.terrain.start_support_height_m
        self.cos_fall_tilt = math.cos(math.radians(config.fall_tilt_deg))
        self.sums = {"measured": 0.0, "truth": 0.0, "command": 0.0}
        self.cop_cycles = 0
        self.truth_cycles = 0
        self.landing_errors_m: list[float] = []
        self._pending: list[tuple[float, str, tuple[float, float]]] = []
        self._touchdowns_seen = 0
        self.detections_s: list[float] = []
        self.detection_sizes_m: list[float] = []
        self._push_count = state.estimate.push_count
        self.fall_reason = ""
        self.fall_time_s: float | None = None
        lip = config.walking.lip
        self.unloaded_below_n = config.unloaded_force_fraction * lip.mass_kg * lip.gravity_mps2
        self.unloaded_cycles = 0
        self.joint_speed = JointSpeedWatch(
            d.joint_names, [j.limits.velocity_rad_s for j in d.actuated_joints])

    def rms_cop_error_m(self, kind: str = "measured") -> float:
        """The RMS CoP error so far [m] (``measured``, ``truth`` or ``command``)."""
        n = self.truth_cycles if kind == "truth" else self.cop_cycles
        return math.sqrt(self.sums[kind] / n) if n else 0.0

    def after_cycle(self, cycle_s: float, now_s: float) -> str:
        """Judge the cycle that woke at ``cycle_s`` [s] (runtime time), before the one at
        ``now_s``; the reason to end the walk ("" to go on, :data:`REST`, or the fall)."""
        stages = self.stages
        schedule, controller = stages.planner.schedule, stages.controller
        estimate = self.state.estimate
        phase = schedule.phase
        walking = schedule.started and cycle_s >= schedule.walk_start_s - 1e-9 \
            and phase.kind is not PhaseKind.REST
        contacts = self.plant.contacts()  # once a cycle: the CoP, the load and the fall
        if walking:
            nx, ny = controller.cop_nominal_in_world
            self._add("measured", float(estimate.cop_measured_in_world_m[0]) - nx,
                      float(estimate.cop_measured_in_world_m[1]) - ny)
            cx, cy = controller.cop_command_in_world
            self._add("command", cx - nx, cy - ny)
            self.cop_cycles += 1
            truth = center_of_pressure(contacts, self.foot_links)
            if truth is not None:
                self._add("truth", float(truth[0]) - nx, float(truth[1]) - ny)
                self.truth_cycles += 1
        if estimate.push_count > self._push_count:
            self._push_count = estimate.push_count
            self.detections_s.append(estimate.push_last_time_ns * 1e-9)
            self.detection_sizes_m.append(float(estimate.push_last_size_m))
        self._landings(now_s)
        if walking:
            carried = sum(c.normal_force_n for c in contacts if c.link in self.foot_links)
            self.unloaded_cycles += int(carried < self.unloaded_below_n)
            self.joint_speed.update(self.state.joints.velocity_rad_s)
        reason = self._fall(contacts)
        if reason:
            self.fall_reason, self.fall_time_s = reason, now_s
            return reason
        if phase.kind is PhaseKind.REST and now_s >= schedule.phase_start_s + self.config.rest_s:
            return REST
        return ""

    def _add(self, kind: str, dx: float, dy: float) -> None:
        self.sums[kind] += dx * dx + dy * dy

    def _landings(self, now_s: float) -> None:
        schedule = self.stages.planner.schedule
        while self._touchdowns_seen < len(schedule.touchdown_times_s):
            self._touchdowns_seen += 1
            foot = self.stages.planner.footsteps.landing_foot(self._touchdowns_seen)
            due = schedule.touchdown_times_s[self._touchdowns_seen - 1] \
                + self.config.landing_check_delay_s
            self._pending.append((due, "left" if foot.is_left else "right",
                                  foot.center_in_world))
        while self._pending and self._pending[0][0] <= now_s + 1e-9:
            _, side, target = self._pending.pop(0)
            sole, _ = self.plant.link_pose_in_world(self.sole_frames[side])
            self.landing_errors_m.append(math.hypot(sole[0] - target[0], sole[1] - target[1]))

    def _fall(self, contacts: list[ContactPoint]) -> str:
        position, quaternion = self.plant.base_pose()
        z_c = self.config.walking.lip.com_height_m
        if position[2] - self.support_height_m < self.config.fall_height_fraction * z_c:
            return f"pelvis below {self.config.fall_height_fraction:g} z_c"
        if rotation_from_quaternion(quaternion)[2, 2] < self.cos_fall_tilt:
            return f"trunk tilt beyond {self.config.fall_tilt_deg:g} deg"
        for contact in contacts:
            if contact.link not in self.foot_links:
                return f"contact of {contact.link}"
        return ""
