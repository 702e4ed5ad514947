"""Configuration of the state estimator: frozen dataclasses with SI defaults.

Every threshold, gain and noise level of :mod:`firmware_py.estimation` is here, with its unit in
its name. ``EstimatorConfig()`` is the configuration for Strider (45 kg, CoM 0.65 m above the
soles, 200 Hz); each part validates itself and raises :class:`EstimatorConfigError` naming
the field that is wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

from firmware_py.errors import FirmwareError


class EstimatorConfigError(FirmwareError, ValueError):
    """A field of an estimator configuration is out of range (names the field)."""


def _require_positive(config: object, *, allow_zero: tuple[str, ...] = ()) -> None:
    """Every float field of ``config`` must be finite and > 0 (>= 0 for ``allow_zero``)."""
    for f in fields(config):  # type: ignore[arg-type]
        value = getattr(config, f.name)
        if isinstance(value, bool) or not isinstance(value, float | int):
            continue
        low_ok = value >= 0.0 if f.name in allow_zero else value > 0.0
        if not (math.isfinite(value) and low_ok):
            bound = ">= 0" if f.name in allow_zero else "> 0"
            raise EstimatorConfigError(
                f"{type(config).__name__}.{f.name}: must be finite and {bound}, got {value}"
            )


@dataclass(frozen=True)
class AttitudeConfig:
    """IMU attitude filter (Mahony complementary filter on the unit quaternion).

    - ``tilt_gain_per_s``: proportional gain of the accelerometer tilt correction [1/s]; the
      tilt error decays with this rate (time constant 1/gain) once the filter runs.
    - ``bias_gain_per_s2``: integral gain [1/s^2] that learns the gyro bias about the two
      horizontal axes (the only ones gravity observes; yaw is gyro-only).
    - ``startup_tilt_gain_per_s``: the proportional gain during the start-up window, so that
      a wrong initial tilt is gone before the robot moves.
    - ``startup_s``: length of that window [s]; while the gyro reads below
      ``still_gyro_rad_s`` throughout, its mean becomes the initial gyro bias (all three
      axes, so yaw does not drift from a turn-on bias either).
    - ``accel_gate_m_s2``: the tilt correction fades linearly to zero as the specific force's
      norm leaves g by this much [m/s^2] (during impacts and pushes it is not gravity).
    - ``horizontal_accel_gate_m_s2``: the tilt correction also fades linearly to zero as the
      estimated horizontal acceleration of the body grows to this [m/s^2]: a push of 2 m/s^2
      would otherwise pull the believed vertical towards 12 deg at the tilt gain's rate.
    - ``max_bias_rad_s``: clamp of every learned bias component [rad/s].
    - ``initial_orientation_from_imu``: start from the IMU's own orientation output (its
      on-board estimate, heading included); otherwise from the accelerometer's roll and
      pitch with yaw 0, at the first reading whose norm is within the gate of g (not in free
      fall). Either way yaw is the gyro's from then on.
    """

    tilt_gain_per_s: float = 0.5
    bias_gain_per_s2: float = 0.02
    startup_tilt_gain_per_s: float = 10.0
    startup_s: float = 0.5
    still_gyro_rad_s: float = 0.05
    accel_gate_m_s2: float = 2.0
    horizontal_accel_gate_m_s2: float = 0.5
    max_bias_rad_s: float = 0.05
    initial_orientation_from_imu: bool = True

    def __post_init__(self) -> None:
        _require_positive(self, allow_zero=("bias_gain_per_s2", "startup_s"))


@dataclass(frozen=True)
class ContactConfig:
    """Contact of each foot from its F/T vertical force, with hysteresis [N].

    A foot touches down when the force exceeds ``on_force_n`` and lifts off when it has stayed
    below ``off_force_n`` (< ``on_force_n``) for ``lift_off_cycles`` cycles in a row; the
    robot's weight is ~440 N. The wait is for landings: the swing foot's impact (several times
    the body weight for a few ms) unloads the stance foot, or both, for a cycle or two, and a
    foot that never left its place must not be re-anchored where a bounce put the estimate.
    """

    on_force_n: float = 50.0
    off_force_n: float = 25.0
    lift_off_cycles: int = 4

    def __post_init__(self) -> None:
        _require_positive(self)
        if isinstance(self.lift_off_cycles, bool) or not isinstance(self.lift_off_cycles, int):
            raise EstimatorConfigError(
                f"ContactConfig.lift_off_cycles: must be an int >= 1, got {self.lift_off_cycles!r}"
            )
        if self.off_force_n >= self.on_force_n:
            raise EstimatorConfigError(
                f"ContactConfig.off_force_n: must be < on_force_n ({self.on_force_n}), "
                f"got {self.off_force_n}"
            )


@dataclass(frozen=True)
class LevelConfig:
    """Accelerometer level calibration while standing (:mod:`~.level`).

    - ``enabled``: calibrate at the first still stand (False: trust the accelerometer).
    - ``settle_s``: stillness before the average begins [s] (a robot just set down still
      rocks on its soles).
    - ``duration_s``: stillness averaged [s].
    - ``min_foot_force_n``: each foot must carry at least this [N] (both soles flat).
    - ``still_gyro_rad_s``: the norm of the gyro rate (its bias removed) must stay below
      this [rad/s].
    - ``max_bias_m_s2``: a larger result is not a bias (the robot was not level, or not
      still): the calibration starts over [m/s^2].
    - ``stance_tilt_gain_per_s``: the same assumption while walking
      (:mod:`~.stance_tilt`): the attitude's tilt is pulled towards the up of every sole
      that carries ``stance_min_force_n`` [N] with its CoP within ``stance_cop_fraction`` of
      the sole's half-length and half-width, at this rate [1/s]; 0: off (uneven ground).
    - ``align_heading``: when the calibration completes, also turn the attitude's heading
      so that the soles' mean forward axis is world +x: the world frame is the start
      stance's (its origin is already the feet's midpoint, :class:`OdometryConfig`), and an
      IMU's own heading (gyro-integrated or magnetic) is not. Every step turns by the
      heading error in the world: 9 mrad made 1.4 mm of sideways drift per 0.15 m step.
    """

    enabled: bool = True
    align_heading: bool = True
    settle_s: float = 0.2
    duration_s: float = 0.3
    min_foot_force_n: float = 100.0
    still_gyro_rad_s: float = 0.02
    max_bias_m_s2: float = 0.5
    stance_tilt_gain_per_s: float = 2.0
    stance_min_force_n: float = 100.0
    stance_cop_fraction: float = 0.6

    def __post_init__(self) -> None:
        _require_positive(self, allow_zero=("settle_s", "stance_tilt_gain_per_s"))


@dataclass(frozen=True)
class OdometryConfig:
    """Where the feet are assumed to be at start-up (the world frame's definition).

    At the first update both soles are taken to stand on the ground at ``ground_height_m``
    [m] with their midpoint at ``initial_feet_midpoint_xy_m`` [m] (the plant spawns them
    so); from then on each stance foot stays where it landed.
    """

    initial_feet_midpoint_xy_m: tuple[float, float] = (0.0, 0.0)
    ground_height_m: float = 0.0


@dataclass(frozen=True)
class ComFilterConfig:
    """Kalman filter of the CoM, constant-acceleration model per axis.

    - ``jerk_psd_m2_s5``: power spectral density of the white jerk driving the model
      [m^2/s^5] (how fast the CoM acceleration may change).
    - ``position_std_m``: noise of the kinematic CoM (pinocchio CoM of the estimated
      configuration) [m].
    - ``imu_acceleration_std_m_s2``: noise of the pelvis IMU's acceleration in world
      (gravity removed), carried to the CoM with the kinematics, as a measurement of the CoM
      acceleration [m/s^2]; None: not used. It includes the gyro noise amplified by the
      differencing (~0.15 m/s^2 with a BMI088-class gyro), hence 1.0 rather than the
      accelerometer's own 0.03. Without it a push shows in the CoM velocity 30-40 ms late.
    - ``lip_acceleration_std_m_s2``: noise of the LIP acceleration omega^2 (com - cop) as a
      horizontal measurement [m/s^2]; None: not used (it is blind to pushes: an external
      force is exactly what it does not see, so it drags the estimate back during a push:
      0.5 m/s^2 quadruples the CoM velocity error of a 100 N push).
    - ``acceleration_gate_sigma``: the acceleration measurements' innovation is clipped to
      this many of its standard deviations (a Huber-type robust update) [-]; None: no clip.
      A landing's impact puts a 10-20 m/s^2 spike of one or two samples into the carried IMU
      acceleration (the CoM itself changes speed by ~2 cm/s); unclipped, the filter takes it
      as a 4-5 cm/s velocity change. A 100 N push (2.2 m/s^2) stays inside 3 sigma.
    - ``initial_*_std``: standard deviations of the first estimate (position from the first
      kinematic CoM, velocity and acceleration zero).
    """

    jerk_psd_m2_s5: float = 100.0
    position_std_m: float = 0.002
    imu_acceleration_std_m_s2: float | None = 1.0
    lip_acceleration_std_m_s2: float | None = None
    acceleration_gate_sigma: float | None = 3.0
    initial_position_std_m: float = 0.01
    initial_velocity_std_m_s: float = 0.1
    initial_acceleration_std_m_s2: float = 1.0

    def __post_init__(self) -> None:
        _require_positive(self)
        for name in ("imu_acceleration_std_m_s2", "lip_acceleration_std_m_s2",
                     "acceleration_gate_sigma"):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0.0):
                raise EstimatorConfigError(
                    f"ComFilterConfig.{name}: must be None or finite and > 0, got {value}"
                )


@dataclass(frozen=True)
class ExternalForceConfig:
    """Momentum-balance observer of the external force (:mod:`~.external_force`).

    - ``gain_per_s``: observer gain K [1/s]: the estimate follows the external force as a
      first-order lag of time constant 1/K (150/s: 6.7 ms; three quarters of a step after one
      5 ms cycle). At most 1/dt is used (the plain residual, the noisiest).
    - ``median_of_three``: the residual goes through a median of its last three values first,
      which takes out single-cycle outliers (impacts between two samples) and delays a step
      by one cycle.
    - ``bias_time_constant_s``: the horizontal estimate's slowly varying offset (the F/T
      sensors' turn-on bias, the weight leaking into the horizontal through the attitude's
      tilt error: together ~10 N) is learned and removed with this time constant [s]. None:
      not learned.
    - ``bias_initial_s``: over the first this-long [s] the offset is the running mean of the
      estimate, never paused (the push detector's warm-up: the robot stands or is held still).
    - ``bias_freeze_force_n``: after that the offset is not learned while the compensated
      horizontal estimate is above this [N] (a push is not an offset).
    """

    gain_per_s: float = 150.0
    median_of_three: bool = True
    bias_time_constant_s: float | None = 2.0
    bias_initial_s: float = 0.5
    bias_freeze_force_n: float = 15.0

    def __post_init__(self) -> None:
        _require_positive(self, allow_zero=("bias_initial_s",))
        tau = self.bias_time_constant_s
        if tau is not None and not (math.isfinite(tau) and tau > 0.0):
            raise EstimatorConfigError(
                f"ExternalForceConfig.bias_time_constant_s: must be None or finite and > 0, "
                f"got {tau}"
            )


@dataclass(frozen=True)
class PushConfig:
    """Push detection: a jump of the DCM away from the plan, an unexplained DCM rate, or an
    external force from the momentum balance.

    - ``dcm_error_threshold_m``: |dcm - dcm_desired| above this is a push [m].
    - ``dcm_rate_threshold_m_s``: |d(dcm)/dt - omega (dcm - cop)| above this is a push [m/s]:
      the DCM moving faster than the measured CoP explains; it equals F_ext / (m omega), so
      0.2 m/s is a 35 N horizontal force on the 45 kg robot.
    - ``rate_confirm_cycles``: the rate must stay above its threshold this many cycles in a
      row (a foot landing hard spikes it for one cycle).
    - ``external_force_enabled``: use the momentum-balance criterion: the horizontal external
      force estimate (:class:`ExternalForceConfig`) above ``external_force_threshold_n`` [N]
      for ``external_force_confirm_cycles`` cycles in a row. On the walking robot it is the
      criterion that works: walking alone moves the DCM off its one-cycle LIP prediction by up
      to 7 mm, where a 100 N push adds 2.9 mm, while the force estimate stays within ~10 N.
    - ``external_force_contact_holdoff_s``: the force's cycles count only this long [s] after
      a foot touched down or lifted off (impacts between the samples: the sampled F/T forces
      and IMU acceleration disagree for a few cycles); 0: always.
    - ``dcm_criteria``: use the DCM error and rate criteria (False: the force alone, for the
      walking robot: its own tracking errors keep the DCM a few centimetres off the plan and
      its rate off the LIP's, which made false detections every few steps, and each one's
      refractory time could hide a real push).
    - ``rearm_fraction``: after a detection every criterion must fall below this fraction of
      its threshold before the next push can be detected (one count per excursion).
    - ``refractory_s``: and at least this long after the last detection [s].
    - ``warmup_s``: no detection before the filters have run this long [s].
    """

    dcm_error_threshold_m: float = 0.03
    dcm_rate_threshold_m_s: float = 0.2
    rate_confirm_cycles: int = 2
    external_force_enabled: bool = True
    external_force_threshold_n: float = 35.0
    external_force_confirm_cycles: int = 4
    external_force_contact_holdoff_s: float = 0.02
    dcm_criteria: bool = True
    rearm_fraction: float = 0.5
    refractory_s: float = 0.3
    warmup_s: float = 0.5

    def __post_init__(self) -> None:
        _require_positive(
            self, allow_zero=("refractory_s", "warmup_s", "external_force_contact_holdoff_s")
        )
        if self.rearm_fraction >= 1.0:
            raise EstimatorConfigError(
                f"PushConfig.rearm_fraction: must be in (0, 1), got {self.rearm_fraction}"
            )


@dataclass(frozen=True)
class EstimatorConfig:
    """The whole estimator; ``lip_com_height_m`` [m] and ``gravity_m_s2`` [m/s^2] set the
    LIP frequency omega of the DCM (the planner's: CoM 0.65 m above the soles)."""

    gravity_m_s2: float = 9.81
    lip_com_height_m: float = 0.65
    attitude: AttitudeConfig = field(default_factory=AttitudeConfig)
    contact: ContactConfig = field(default_factory=ContactConfig)
    level: LevelConfig = field(default_factory=LevelConfig)
    odometry: OdometryConfig = field(default_factory=OdometryConfig)
    com_filter: ComFilterConfig = field(default_factory=ComFilterConfig)
    push: PushConfig = field(default_factory=PushConfig)
    external_force: ExternalForceConfig = field(default_factory=ExternalForceConfig)

    def __post_init__(self) -> None:
        _require_positive(self)

    @property
    def lip_omega_per_s(self) -> float:
        """LIP natural frequency sqrt(g / z_c) [1/s]."""
        return math.sqrt(self.gravity_m_s2 / self.lip_com_height_m)
