"""The CoP loop, the CoM integrator, and the pelvis placement that realises the CoM reference.

CoP loop (paper III: "uses the current estimated CoP position and the CoM states ... to
calculate a compensated acceleration for the CoM controller"): the CoM reference accelerates as
a LIP whose CoP is the desired one, corrected by the CoP error::

    com_acc = omega^2 (com_ref - cop_des) + k_cop (cop_meas - cop_des)

The correction's sign is the short-term one: the real CoP obeys
``cop ~ com - com_acc / omega^2``, so when it lies ahead of the desired CoP, accelerating the CoM
reference forward moves it back. The two terms together are a LIP under the *effective* CoP
``cop_des - k_cop (cop_meas - cop_des) / omega^2``, which the integrator advances exactly over
one period (:func:`firmware_py.lip.dynamics.step_lip`).

CoM integrator: its state is the CoM reference (position, velocity; the height is held at the
support height plus ``z_c``). So that it never drifts off the real robot (a push moves the robot,
not the reference), position and velocity are pulled towards the estimate with time constants
``anchor_time_s`` / ``anchor_velocity_time_s``.

Pelvis placement: the pelvis is put at ``com_ref - offset``, with ``offset = com - pelvis`` of
the model in the reference posture of the previous cycle (a fixed-point iteration on the
model's CoM, one model CoM evaluation per cycle).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from firmware_py.lip.dynamics import LipState, step_lip
from firmware_py.model import RobotModel
from firmware_py.walking.config import ComConfig

Vec2 = tuple[float, float]


def effective_cop(cop_desired: Vec2, cop_measured: Vec2, omega: float, gain: float,
                  limit_m: float) -> Vec2:
    """The CoP under which a LIP has the CoP loop's acceleration [m] (error clamped)."""
    scale = gain / (omega * omega)
    ex = min(max(cop_measured[0] - cop_desired[0], -limit_m), limit_m)
    ey = min(max(cop_measured[1] - cop_desired[1], -limit_m), limit_m)
    return (cop_desired[0] - scale * ex, cop_desired[1] - scale * ey)


class ComIntegrator:
    """The CoM reference: position [m], velocity [m/s], acceleration [m/s^2], world axes."""

    def __init__(self, config: ComConfig, omega: float, mass_kg: float) -> None:
        self.config = config
        self.omega = omega
        self.mass_kg = mass_kg
        self.position = np.zeros(3)
        self.velocity = np.zeros(3)
        self.acceleration = np.zeros(3)
        self.cop_effective = (0.0, 0.0)

    def reset(self, position_m: np.ndarray, velocity_m_s: np.ndarray, height_m: float) -> None:
        """Start from the estimate, at ``height_m`` (velocity and acceleration z: 0)."""
        self.position[0:2] = position_m[0:2]
        self.position[2] = height_m
        self.velocity[0:2] = velocity_m_s[0:2]
        self.velocity[2] = 0.0
        self.acceleration.fill(0.0)

    def step(self, cop_desired: Vec2, cop_measured: Vec2, com_measured: np.ndarray,
             com_velocity_measured: np.ndarray, height_m: float, dt_s: float) -> None:
        """Advance the reference by ``dt_s`` (see the module docstring)."""
        c, w = self.config, self.omega
        v = effective_cop(cop_desired, cop_measured, w, c.cop_gain, c.cop_error_limit_m)
        self.cop_effective = v
        p, vel = self.position, self.velocity
        for k in range(2):
            self.acceleration[k] = w * w * (p[k] - v[k])
        dcm = (p[0] + vel[0] / w, p[1] + vel[1] / w)
        nxt = step_lip(LipState((p[0], p[1]), dcm), v, (0.0, 0.0), dt_s, w, self.mass_kg)
        kp = min(dt_s / c.anchor_time_s, 1.0) if c.anchor_time_s > 0.0 else 0.0
        kv = min(dt_s / c.anchor_velocity_time_s, 1.0) if c.anchor_velocity_time_s > 0.0 else 0.0
        for k in range(2):
            x = nxt.com_in_world[k]
            xd = w * (nxt.dcm_in_world[k] - x)
            p[k] = x + kp * (com_measured[k] - x)
            vel[k] = xd + kv * (com_velocity_measured[k] - xd)
        p[2] = height_m
        vel[2] = 0.0
        self.acceleration[2] = 0.0


    def add_acceleration(self, delta_m_s2: np.ndarray, dt_s: float) -> None:
        """The last step's acceleration was changed by ``delta`` (x, y): move the state as
        that change would have over ``dt_s``."""
        for k in range(2):
            self.position[k] += 0.5 * delta_m_s2[k] * dt_s * dt_s
            self.velocity[k] += delta_m_s2[k] * dt_s
            self.acceleration[k] += delta_m_s2[k]


class PelvisPlacement:
    """Pelvis position for a CoM reference, by a model CoM offset updated every cycle."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self.data = model.model.createData()
        self.q = model.neutral_configuration()
        self.offset_m = np.zeros(3)  # model CoM - pelvis origin, world axes
        self.pelvis_position_m = np.zeros(3)

    def place(self, com_ref_m: np.ndarray, out: np.ndarray) -> np.ndarray:
        """Pelvis origin [m] = ``com_ref - offset`` into ``out``."""
        np.subtract(com_ref_m, self.offset_m, out=out)
        np.copyto(self.pelvis_position_m, out)
        return out

    def update_offset(self, pelvis_position_m: np.ndarray, quaternion_xyzw: np.ndarray,
                      joint_position_rad: np.ndarray) -> np.ndarray:
        """Model CoM of the reference posture minus the pelvis (the next cycle's offset)."""
        q = self.q
        q[0:3] = pelvis_position_m
        q[3:7] = quaternion_xyzw
        self.model.index.joints_into_q(joint_position_rad, q)
        com = pin.centerOfMass(self.model.model, self.data, q)
        np.subtract(com, pelvis_position_m, out=self.offset_m)
        return self.offset_m
