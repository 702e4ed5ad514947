"""The joint loop: feed-forward torque + PD per joint -> goal current [A], clamped.

``tau = tau_ff + kp (q_ref - q) + kd (dq_ref - dq)`` [N m] at each joint's output, then
``i = tau / K_t`` with each motor model's torque constant from :mod:`protocol.tables` (an
*estimate*: the spec's continuous torque / continuous current; see the model's note), clamped to
``+-i_max``, the current the motor's default Torque Limit register allows (``torque_limit`` times
the current unit; e.g. 620 x 16.1 mA = 9.99 A on the H54-200, 48 N m). Currents are in the joint's
sense (a positive current gives a positive joint torque); the bus master applies the motor's
mounting ``direction`` when it writes the register.

Gains follow the reflected rotor inertia ``N^2 J_rotor`` (reference/robot.md: a 200 Hz loop held
for 5 ms is stable with kp/kd 500/8 ... 2000/20 at 0.8 kg m^2, unstable without it): the config
gives kp, kd per motor model (:class:`~firmware_py.walking.config.JointGains`).
"""

from __future__ import annotations

import numpy as np

from firmware_py.errors import FirmwareError
from firmware_py.walking.config import JointLoopConfig
from protocol import tables
from protocol.robot import RobotDescription


def motor_current_limits_a(description: RobotDescription, scale: float = 1.0) -> np.ndarray:
    """Per joint (Strider order) the goal-current bound [A]: the default Torque Limit
    register (``initial``, or the table's documented ``assumed_initial``) times the current
    unit, times ``scale``."""
    limits = []
    for joint in description.actuated_joints:
        assert joint.motor is not None
        model = tables.model(joint.motor.model.name)
        item = model.item("torque_limit")
        raw = item.initial if item.initial is not None else item.assumed_initial
        if raw is None:
            raise FirmwareError(f"joint {joint.name}: {model.name} has no torque_limit value")
        limits.append(model.to_si(item, int(raw)) * scale)
    return np.array(limits)


def torque_constants_nm_per_a(description: RobotDescription) -> np.ndarray:
    """Per joint (Strider order) the estimated torque constant K_t [N m/A] of its motor."""
    values = []
    for joint in description.actuated_joints:
        assert joint.motor is not None
        values.append(tables.model(joint.motor.model.name).torque_constant())
    return np.array(values)


class JointLoop:
    """PD + feed-forward for every joint, with preallocated arrays (Strider joint order)."""

    def __init__(self, description: RobotDescription, config: JointLoopConfig) -> None:
        self.config = config
        count = len(description.joint_names)
        self.kp = np.zeros(count)
        self.kd = np.zeros(count)
        for i, joint in enumerate(description.actuated_joints):
            assert joint.motor is not None
            gains = config.gains_for(joint.motor.model.name)
            self.kp[i], self.kd[i] = gains.kp_nm_per_rad, gains.kd_nms_per_rad
        self.torque_constant_nm_per_a = torque_constants_nm_per_a(description)
        self.current_limit_a = motor_current_limits_a(description, config.current_limit_scale)
        self._negative_limit_a = -self.current_limit_a
        self.torque_limit_nm = self.current_limit_a * self.torque_constant_nm_per_a
        self.torque_nm = np.zeros(count)  # last commanded torque, after the clamp
        self._scratch = np.zeros(count)

    def compute(
        self,
        position_ref_rad: np.ndarray,
        velocity_ref_rad_s: np.ndarray,
        torque_ff_nm: np.ndarray,
        position_rad: np.ndarray,
        velocity_rad_s: np.ndarray,
        current_out_a: np.ndarray,
    ) -> np.ndarray:
        """Write the clamped goal currents [A] into ``current_out_a`` (and ``self.torque_nm``)."""
        tau, tmp = self.torque_nm, self._scratch
        np.subtract(position_ref_rad, position_rad, out=tmp)
        np.multiply(self.kp, tmp, out=tau)
        np.subtract(velocity_ref_rad_s, velocity_rad_s, out=tmp)
        tmp *= self.kd
        tau += tmp
        tau += torque_ff_nm
        np.divide(tau, self.torque_constant_nm_per_a, out=current_out_a)
        np.clip(current_out_a, self._negative_limit_a, self.current_limit_a, out=current_out_a)
        np.multiply(current_out_a, self.torque_constant_nm_per_a, out=tau)
        return current_out_a

    def currents_to_torques(self, current_a: np.ndarray, out_nm: np.ndarray) -> np.ndarray:
        """The output torque [N m] the same K_t estimate gives for goal currents [A]."""
        np.multiply(current_a, self.torque_constant_nm_per_a, out=out_nm)
        return out_nm
