"""A stand-alone joint for an emulated motor: geared rotor + load inertia with friction.

Implements :class:`sim_bus.joint.Joint` (output side, SI units) plus :meth:`JointModel.step`,
which the owning motor calls at its control rate (1 kHz by default) until a physics plant
takes over. Dynamics, semi-implicit Euler with an implicit Coulomb term::

    J = rotor_inertia * gear_ratio^2 + load_inertia            [kg m^2, output side]
    J * dw/dt = tau - b * w - F_c * sign(w)                    (stiction: |w| -> 0 sticks)
    w_{k+1} = w_k + dt * (tau - b * w_{k+1}) / J, then the Coulomb impulse F_c * dt / J is
    removed, stopping at 0 instead of crossing it (no chatter); q_{k+1} = q_k + dt * w_{k+1}.

ROBOTIS publishes neither rotor inertia nor friction: :func:`default_joint_config` picks them
by motor class (the same ASSUMED values as the robot description
``protocol/robot/data/strider.toml`` for H54-200, H54-100, H42-20 and M42-10, interpolated by
motor power for the others), with a 0.05 kg m^2 load. Estimates, not measurements.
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


#: (rotor inertia [kg m^2], viscous [N m s/rad], Coulomb [N m]) by the size/power code in the
#: model name (``H54-200-S500-R`` -> ``54-200``; P series ``PH54-200`` and ``54-200`` alike).
MOTOR_CLASSES: dict[str, tuple[float, float, float]] = {
    "54-200": (3.0e-6, 0.5, 0.9),
    "54-100": (1.6e-6, 0.3, 0.5),
    "54-60": (1.0e-6, 0.2, 0.3),
    "54-50": (9.0e-7, 0.2, 0.3),
    "54-40": (7.0e-7, 0.15, 0.2),
    "54-30": (6.0e-7, 0.15, 0.2),
    "42-20": (5.0e-7, 0.05, 0.1),
    "42-10": (3.0e-7, 0.02, 0.04),
}


def default_joint_config(model_name: str, gear_ratio: float) -> JointModelConfig:
    """The stand-alone joint of a motor model (see the module docstring)."""
    size = model_name.upper().lstrip("PHML").split("-S")[0]  # "54-200", "54-060", "42-20"
    power = size.split("-")
    key = f"{power[0]}-{int(power[1])}" if len(power) == 2 and power[1].isdigit() else size
    rotor, viscous, coulomb = MOTOR_CLASSES.get(key, MOTOR_CLASSES["54-100"])
    return JointModelConfig(rotor, gear_ratio, 0.05, viscous, coulomb)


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
