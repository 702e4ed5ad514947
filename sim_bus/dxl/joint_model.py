"""A stand-alone joint for an emulated motor: geared rotor + load inertia with friction.

Implements :class:`sim_bus.joint.Joint` (output side, SI units) plus :meth:`JointModel.step`,
which the owning motor calls at its control rate (1 kHz by default) until a physics plant
takes over. Dynamics, semi-implicit Euler with an implicit Coulomb term::

    J = rotor_inertia * gear_ratio^2 + load_inertia            [kg m^2, output side]
    J * dw/dt = tau - b * w - F_c * sign(w)                    (stiction: |w| -> 0 sticks)
    w_{k+1} = w_k + dt * (tau - b * w_{k+1}) / J, then the Coulomb impulse F_c * dt / J is
    removed, stopping at 0 instead of crossing it (no chatter); q_{k+1} = q_k + dt * w_{k+1}.

Defaults are estimates for a 54-size PRO joint (rotor 5e-6 kg m^2 at the motor, i.e.
1.26 kg m^2 through a 501.9:1 gear, dominating a 0.05 kg m^2 link), not measurements.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class JointModelConfig:
    """Parameters (SI): ``rotor_inertia_kgm2`` at the motor shaft, ``gear_ratio`` (motor
    turns per output turn), ``load_inertia_kgm2`` and the friction at the output:
    ``viscous_nms_per_rad`` [N m s/rad], ``coulomb_nm`` [N m]; ``gravity_torque_nm`` [N m]
    is a constant external load (e.g. a link held horizontal)."""

    rotor_inertia_kgm2: float = 5e-6
    gear_ratio: float = 501.923
    load_inertia_kgm2: float = 0.05
    viscous_nms_per_rad: float = 0.5
    coulomb_nm: float = 0.3
    gravity_torque_nm: float = 0.0

    @property
    def inertia_kgm2(self) -> float:
        """Output-side inertia: reflected rotor plus load [kg m^2]."""
        return self.rotor_inertia_kgm2 * self.gear_ratio**2 + self.load_inertia_kgm2


class JointModel:
    """One joint integrated by its owner (see the module docstring)."""

    def __init__(
        self,
        config: JointModelConfig | None = None,
        *,
        position_rad: float = 0.0,
        velocity_rad_s: float = 0.0,
    ) -> None:
        self.config = config or JointModelConfig()
        self._inv_j = 1.0 / self.config.inertia_kgm2
        self._q = float(position_rad)
        self._w = float(velocity_rad_s)
        self._tau = 0.0

    def apply_torque(self, torque_nm: float) -> None:
        """Set the output-side motor torque [N m] held until the next call."""
        self._tau = float(torque_nm)

    def position(self) -> float:
        """Joint angle [rad]."""
        return self._q

    def velocity(self) -> float:
        """Joint angular velocity [rad/s]."""
        return self._w

    def torque(self) -> float:
        """The motor torque [N m] last applied."""
        return self._tau

    def reset(self, position_rad: float = 0.0, velocity_rad_s: float = 0.0) -> None:
        """Put the joint at ``position_rad`` [rad] moving at ``velocity_rad_s`` [rad/s]."""
        self._q = float(position_rad)
        self._w = float(velocity_rad_s)

    def step(self, dt_s: float) -> None:
        """Advance by ``dt_s`` [s] (semi-implicit Euler, implicit viscous and Coulomb terms)."""
        cfg = self.config
        drive = self._tau + cfg.gravity_torque_nm
        damping = 1.0 + dt_s * cfg.viscous_nms_per_rad * self._inv_j
        w = (self._w + dt_s * drive * self._inv_j) / damping
        stick = cfg.coulomb_nm * dt_s * self._inv_j
        if w > stick:
            w -= stick
        elif w < -stick:
            w += stick
        else:
            w = 0.0
        self._w = w
        self._q += dt_s * w
