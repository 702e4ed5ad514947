"""Actuated joints of the plant, each seen through :class:`sim_bus.joint.Joint`.

The plant keeps one array of commanded output-side torques and one of measured joint
positions and velocities (refreshed after every physics step); a :class:`PlantJoint` is a view
of one entry. The torque set with ``apply_torque`` is held until the next call and re-applied
at every physics step (Bullet clears applied torques after each step).

Friction, applied as a torque opposing the motion at every step (output side, parameters of
the joint's motor model in the robot description):

    tau_friction = -b * qdot - F_c * tanh(qdot / v_s)

with b the viscous coefficient [N m s/rad], F_c the Coulomb torque [N m] and v_s the
smoothing speed of :class:`PlantConfig` (a smooth sign: no chatter in explicit integration,
no static friction). Nothing is clamped here: the torque and current limits belong to the
emulated motor that drives the joint.
"""

from __future__ import annotations

import numpy as np


class JointArrays:
    """Commanded torques and measured state of the actuated joints (description order)."""

    def __init__(self, names: tuple[str, ...]) -> None:
        self.names = names
        count = len(names)
        self.torque_command_nm = np.zeros(count)
        self.position_rad = np.zeros(count)
        self.velocity_rad_s = np.zeros(count)
        self.viscous_nms_per_rad = np.zeros(count)
        self.coulomb_nm = np.zeros(count)
        self._applied_nm = np.zeros(count)
        self._scratch = np.zeros(count)

    def applied_torques(self, velocity_scale_rad_s: float) -> np.ndarray:
        """Command minus friction at the current velocities [N m] (a reused array)."""
        np.multiply(self.viscous_nms_per_rad, self.velocity_rad_s, out=self._applied_nm)
        np.divide(self.velocity_rad_s, velocity_scale_rad_s, out=self._scratch)
        np.tanh(self._scratch, out=self._scratch)
        self._scratch *= self.coulomb_nm
        self._applied_nm += self._scratch
        np.subtract(self.torque_command_nm, self._applied_nm, out=self._applied_nm)
        return self._applied_nm


class PlantJoint:
    """One actuated joint of the plant (implements :class:`sim_bus.joint.Joint`)."""

    def __init__(self, arrays: JointArrays, index: int) -> None:
        self._arrays = arrays
        self.index = index
        self.name = arrays.names[index]

    @property
    def arrays(self) -> JointArrays:
        """The plant's joint arrays this joint is entry ``index`` of."""
        return self._arrays

    def apply_torque(self, torque_nm: float) -> None:
        """Set the output-side motor torque [N m] held until the next call."""
        self._arrays.torque_command_nm[self.index] = torque_nm

    def position(self) -> float:
        """Joint angle [rad] after the last physics step."""
        return float(self._arrays.position_rad[self.index])

    def velocity(self) -> float:
        """Joint angular velocity [rad/s] after the last physics step."""
        return float(self._arrays.velocity_rad_s[self.index])

    def torque_command(self) -> float:
        """The torque [N m] last set with :meth:`apply_torque` (before friction)."""
        return float(self._arrays.torque_command_nm[self.index])

    def __repr__(self) -> str:
        return f"PlantJoint({self.name!r}, q={self.position():.4f} rad)"
