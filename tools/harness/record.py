"""What a harness run records: per-cycle arrays, and the summary of a walk."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from firmware_py.runtime.state import RobotState
from firmware_py.walking.controller import WalkingController
from sim_bus.plant import Plant
from sim_bus.plant.frames import rotation_from_quaternion

RMS_COP_DEFINITION = (
    "delta_u_RMS = sqrt(mean(du_x^2 + du_y^2)) with du = CoP measured (both ankle F/T) - the "
    "plan's nominal CoP (stance-foot centre in single support, the blended reference CoP in "
    "double support), every 5 ms cycle from the start of the walk (after the settle) to rest "
    "or to the fall"
)


class Trajectory:
    """Preallocated per-cycle record (rows = control cycles; world frame, SI)."""

    FIELDS: ClassVar[dict[str, int]] = {
        "time_s": 1, "com_m": 3, "com_ref_m": 3, "dcm_m": 2, "cop_measured_m": 2,
        "cop_command_m": 2, "cop_nominal_m": 2, "base_m": 3, "tilt_rad": 1,
        "sole_right_m": 3, "sole_left_m": 3, "phase_index": 1, "swing_phase": 1,
        "force_right_n": 1, "force_left_n": 1, "push_n": 1,
    }

    def __init__(self, cycles: int) -> None:
        self.capacity = cycles
        self.count = 0
        self.arrays = {name: np.zeros((cycles, width)) for name, width in self.FIELDS.items()}

    def append(self, plant: Plant, state: RobotState, sole_frames: dict[str, str],
               time_s: float, controller: WalkingController | None) -> None:
        """Record one cycle (nothing once full): estimate, plant ground truth, controller."""
        if self.count >= self.capacity:
            return
        a, row, est = self.arrays, self.count, state.estimate
        a["time_s"][row] = time_s
        a["com_m"][row] = est.com_position_in_world_m
        a["dcm_m"][row] = est.dcm_in_world_m
        a["cop_measured_m"][row] = est.cop_measured_in_world_m
        position, quaternion = plant.base_pose()
        a["base_m"][row] = position
        up = rotation_from_quaternion(quaternion)[2, 2]
        a["tilt_rad"][row] = math.acos(min(max(up, -1.0), 1.0))
        a["sole_right_m"][row] = plant.link_pose_in_world(sole_frames["right"])[0]
        a["sole_left_m"][row] = plant.link_pose_in_world(sole_frames["left"])[0]
        a["force_right_n"][row] = state.sensors.ft_right.force_n[2]
        a["force_left_n"][row] = state.sensors.ft_left.force_n[2]
        a["push_n"][row] = sum(
            math.hypot(p.force_in_world_n[0], p.force_in_world_n[1]) for p in plant.pushes
            if p.start_step <= plant.step_count - 1 < p.end_step)
        if controller is not None:
            a["com_ref_m"][row] = controller.com.position
            a["cop_command_m"][row] = controller.cop_command_in_world
            a["cop_nominal_m"][row] = controller.cop_nominal_in_world
            a["phase_index"][row] = controller.planner.schedule.phase_index
            a["swing_phase"][row] = controller.swing_phase
        self.count += 1

    def __getitem__(self, name: str) -> np.ndarray:
        """The recorded rows of one field (a view; 1-wide fields flattened)."""
        values = self.arrays[name][: self.count]
        return values[:, 0] if values.shape[1] == 1 else values


@dataclass(frozen=True)
class WalkSummary:
    """The result of one harness walk.

    Attributes:
        timing: "fixed" or "optimized".
        seed: seed of the run's perturbations.
        steps_planned / steps_taken: steps in the plan / touchdowns completed.
        fell: base below 0.6 z_c above the support, pelvis tilt past 45 deg, or a contact of
            anything but a sole with the terrain; ``fall_reason`` and ``fall_time_s`` say which
            and when.
        landing_errors_m: per step, the landed sole centre's horizontal distance from its
            foothold (brick) centre, 0.1 s after touchdown [m].
        step_durations_s: single-support durations [s]; touchdown_times_s: when [s].
        rms_cop_error_m: see :data:`RMS_COP_DEFINITION` (measured CoP); rms_cop_command_error_m
            the same with the commanded CoP (the LIP walker's definition).
        early_touchdowns / late_touchdowns: touchdowns before the planned time by contact /
            after it by the confirmation timeout.
        push_onsets_s: when each push began (None if its step was never reached).
        push_detections: cycles the push detector fired; solves: step-timing solves.
        controller_median_us / controller_p99_us, planner_median_us / planner_p99_us:
            compute time per call [us] (wall clock of this process).
        plant_steps_per_s: physics steps per second of wall time, for the whole loop;
            physics_steps_per_s: the same for the physics steps alone.
        sim_time_s / wall_time_s: simulated and elapsed time [s].
    """

    timing: str
    seed: int
    steps_planned: int
    steps_taken: int
    fell: bool
    fall_reason: str
    fall_time_s: float | None
    landing_errors_m: tuple[float, ...]
    step_durations_s: tuple[float, ...]
    touchdown_times_s: tuple[float, ...]
    rms_cop_error_m: float
    rms_cop_command_error_m: float
    early_touchdowns: int
    late_touchdowns: int
    push_onsets_s: tuple[float | None, ...]
    push_detections: int
    solves: int
    controller_median_us: float
    controller_p99_us: float
    planner_median_us: float
    planner_p99_us: float
    plant_steps_per_s: float
    physics_steps_per_s: float
    sim_time_s: float
    wall_time_s: float

    @property
    def max_landing_error_m(self) -> float:
        """The worst landing error [m] (0 with no step)."""
        return max(self.landing_errors_m, default=0.0)

    @property
    def survived(self) -> bool:
        """Every planned step taken, no fall."""
        return not self.fell and self.steps_taken == self.steps_planned
