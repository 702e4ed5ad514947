"""The standing controller: hold the standing posture with gravity compensation.

Every cycle: the joint references are the robot description's standing posture (``[standing]``,
at rest), the feed-forward is the whole-body gravity load carried by both soles, split between
them by the CoP of that load (:class:`~firmware_py.walking.dynamics.DynamicsFeedforward` with
zero accelerations), and the joint loop (:class:`~firmware_py.walking.joint.JointLoop`) turns
reference, measurement and feed-forward into goal currents. It implements the runtime's
:class:`~firmware_py.runtime.controller.Controller`.
"""

from __future__ import annotations

import numpy as np

from firmware_py.model import RobotModel
from firmware_py.runtime.state import JointCommand, RobotState
from firmware_py.walking.config import WalkingConfig
from firmware_py.walking.dynamics import DynamicsFeedforward
from firmware_py.walking.joint import JointLoop
from firmware_py.walking.measured import MeasuredState

BOTH_FEET = 2


class StandingController:
    """Posture hold + gravity compensation on both feet (runtime ``Controller``)."""

    def __init__(self, config: WalkingConfig | None = None, model: RobotModel | None = None,
                 posture_rad: np.ndarray | None = None) -> None:
        self.config = config if config is not None else WalkingConfig()
        self.model = model if model is not None else RobotModel()
        d = self.model.description
        count = len(d.joint_names)
        self.position_ref_rad = (np.array(d.standing_positions()) if posture_rad is None
                                 else np.array(posture_rad, dtype=float))
        self.velocity_ref_rad_s = np.zeros(count)
        self.acceleration_ref_rad_s2 = np.zeros(count)
        self.torque_ff_nm = np.zeros(count)
        self.base_acceleration_in_world = np.zeros(3)
        half = self.config.gait.foot_size_m
        self.dynamics = DynamicsFeedforward(self.model, self.config.ankle,
                                            (0.5 * half[0], 0.5 * half[1]))
        self.joint_loop = JointLoop(d, self.config.joints)
        self.measured = MeasuredState()
        self.pelvis_position_m = np.zeros(3)  # only places the soles: not needed standing

    def compute(self, state: RobotState, command_out: JointCommand, dt_s: float) -> None:
        """Goal currents [A] holding the posture (``dt_s`` unused: nothing is integrated)."""
        m = self.measured
        m.update(state, self.config.touchdown.contact_force_n)
        joints = state.joints
        self.dynamics.set_state(self.pelvis_position_m, joints.position_rad,
                                joints.velocity_rad_s, m.quaternion_xyzw,
                                m.angular_velocity_in_world_rad_s,
                                state.estimate.com_velocity_in_world_m_s)
        self.dynamics.compute(self.base_acceleration_in_world, self.acceleration_ref_rad_s2,
                              BOTH_FEET, self.torque_ff_nm)
        self.joint_loop.compute(self.position_ref_rad, self.velocity_ref_rad_s,
                                self.torque_ff_nm, joints.position_rad, joints.velocity_rad_s,
                                command_out.goal_current_a)
