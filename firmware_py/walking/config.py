"""Configuration of the whole-body walking controller (frozen dataclasses, SI defaults).

Defaults are reference/robot.md's parameter set: 45 kg, CoM at z_c = 0.65 m above the soles,
11 steps of 0.15 m, 0.16 m wide, single / double support 0.60 / 0.15 s, single support re-timed
within [0.35, 1.0] s, a 0.20 x 0.11 m foot with a +-0.09 x +-0.045 m CoP box, the step-timing
update every 100 ms and the CoP and joint loops at 200 Hz.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from firmware_py.errors import FirmwareError
from firmware_py.lip.params import GaitParams, LipParams
from firmware_py.lipsim.config import SolverName, Timing, WalkConfig


@dataclass(frozen=True, slots=True)
class JointGains:
    """PD gains of the joints driven by one motor model.

    Attributes:
        model: DYNAMIXEL model name.
        kp_nm_per_rad: stiffness [N m/rad].
        kd_nms_per_rad: damping [N m s/rad].
    """

    model: str
    kp_nm_per_rad: float
    kd_nms_per_rad: float


@dataclass(frozen=True, slots=True)
class JointLoopConfig:
    """The joint loop (:mod:`~firmware_py.walking.joint`).

    The defaults are sized on the reflected inertia ``N^2 J_rotor`` of each model (robot.md;
    the description assumes 0.76 / 0.40 / 0.046 / 0.021 kg m^2): about 35-50 rad/s natural
    frequency, damping ratio about 0.8-1, and ``kd dt / J`` below 0.7 so the 5 ms
    zero-order-hold loop keeps its margin.

    Attributes:
        gains: one entry per motor model in the robot.
        current_limit_scale: multiple of the default Torque Limit register (the continuous
            current) the goal current may reach [-]. 2 by default: in single support the
            stance hip roll (an H54-100, 25.3 N m continuous) must hold about 31-33 N m (the
            upper body and the swing leg beside the hip), so at 1 it saturates and the pelvis
            sags; a brushless servo takes about twice its continuous current for seconds
            (ASSUMED: ROBOTIS gives no peak current for the H54-100).
    """

    gains: tuple[JointGains, ...] = (
        JointGains("H54-200-S500-R", 1000.0, 40.0),
        JointGains("H54-100-S500-R", 600.0, 24.0),
        JointGains("H42-20-S300-R", 60.0, 1.5),
        JointGains("M42-10-S260-R", 20.0, 0.5),
    )
    current_limit_scale: float = 2.0

    def gains_for(self, model: str) -> JointGains:
        """The gains of motor ``model`` (:class:`FirmwareError` if it has none)."""
        for entry in self.gains:
            if entry.model == model:
                return entry
        raise FirmwareError(f"JointLoopConfig.gains: no gains for motor model {model!r}")


@dataclass(frozen=True, slots=True)
class SwingConfig:
    """The swing foot (:mod:`~firmware_py.walking.swing`).

    Attributes:
        height_m: apex of the sole above the higher of lift-off and touchdown [m]. The higher
            it is, the more the knee folds and the faster it turns: at 0.06 m and a 0.6 s
            swing of the 0.30 m stride the knee peaks at 6.5 rad/s, twice an H54's no-load
            speed; the whole stack walks at 0.04 m (``tools.sim_walk.config.SWING_HEIGHT_M``).
        landing_clearance_m: the path ends this far above the brick top [m]; from there the
            press (below) lowers the sole at ``press_speed_m_s`` until the F/T sees contact. A
            few millimetres absorb a support height known only to the estimate's accuracy:
            otherwise the sole meets the brick while the path is still descending.
        press_m: after the planned touchdown, while contact is not yet confirmed, the target
            sinks below the brick top at ``press_speed_m_s`` down to this depth [m].
        press_speed_m_s: that sinking speed [m/s].
        measured_pelvis_phase: the swing leg's IK moves from the reference pelvis pose to the
            measured one over this first part of the swing path [-], so the sole lands on its
            brick whatever the trunk's tilt, without a jump at lift-off.
        measured_pelvis: False: the swing leg's IK uses the upright reference pelvis all the
            way (the leg posture in the joint space, insensitive to a biased attitude
            estimate; the whole-stack walk, whose pelvis attitude is the estimator's).
        measured_heading: with ``measured_pelvis`` False, the swing leg's IK still turns the
            reference pelvis to the measured heading (its rotation about the vertical alone),
            blended in over ``measured_pelvis_phase``, so the sole lands on its brick and
            square to the world however the body has turned; the stance legs, holding the
            upright pelvis over that sole, then turn the body back. Without it the swing
            legs' yaw reactions turn the walk by 1-2 deg in 11 steps and the feet land 3-9 mm
            inward of their bricks. The heading carries none of the roll and pitch estimate's
            few tenths of a degree of bias (a few mm at the sole).
        junction_fraction: where in the remaining time the two cubic pieces of the time law
            meet [-]: short first piece that blends the acceleration, then the long one.
    """

    height_m: float = 0.06
    landing_clearance_m: float = 0.0
    press_m: float = 0.02
    press_speed_m_s: float = 0.2
    junction_fraction: float = 0.1
    measured_pelvis_phase: float = 0.4
    measured_pelvis: bool = True
    measured_heading: bool = True


@dataclass(frozen=True, slots=True)
class TouchdownConfig:
    """How single support ends (:mod:`~firmware_py.walking.schedule`).

    Attributes:
        contact_force_n: F/T normal force above which a foot is in contact [N].
        early_window_s: a contact this long before the planned touchdown ends the step at
            once (an early touchdown) [s].
        confirm_timeout_s: how long after the planned touchdown the step waits for contact
            before switching anyway [s].
        min_swing_time_s: the fastest full swing the whole-body control carries off; the
            solver's lower bound on the remaining time is floored at this times the fraction
            of the swing still to go [s]. Faster swings of the 0.30 m stride (T_min is 0.35 s)
            make the swing leg's reaction push the CoP off the foot (in this plant, where the
            rotor inertia is lumped into the links); 0.55 s keeps pushed steps recoverable.
    """

    contact_force_n: float = 60.0
    early_window_s: float = 0.03
    confirm_timeout_s: float = 0.06
    min_swing_time_s: float = 0.55


@dataclass(frozen=True, slots=True)
class ComConfig:
    """The CoP loop and the CoM integrator (:mod:`~firmware_py.walking.com`).

    Attributes:
        cop_gain: ``k_cop`` of ``com_acc = omega^2 (com - cop_des) + k_cop (cop_meas -
            cop_des)`` [1/s^2]: a measured CoP ahead of the desired one accelerates the CoM
            reference forward, which moves the real CoP back.
        cop_error_limit_m: the CoP error fed back is clamped to this per axis [m].
        anchor_time_s: time constant with which the integrated CoM reference is pulled to the
            measured CoM [s] (keeps the reference from drifting off the real robot).
        anchor_velocity_time_s: the same for the CoM velocity [s].
        cop_correction_limit_m: the most the feed-forward's CoP is pulled back into the
            support per axis and cycle, through the CoM acceleration [m].
    """

    cop_gain: float = 5.0
    cop_error_limit_m: float = 0.05
    anchor_time_s: float = 0.1
    anchor_velocity_time_s: float = 0.1
    cop_correction_limit_m: float = 0.05


@dataclass(frozen=True, slots=True)
class AnkleConfig:
    """Ankle-torque CoP control with F/T feedback (:mod:`~firmware_py.walking.dynamics`).

    Attributes:
        cop_gain: fraction of the foot's CoP error (desired - measured, from its F/T) turned
            into extra ankle torque ``gain * f_z * error`` [-].
        cop_error_limit_m: per-axis clamp of that error [m].
        min_force_n: below this desired normal force the foot gets no CoP feedback [N].
    """

    cop_gain: float = 0.15
    cop_error_limit_m: float = 0.04
    min_force_n: float = 80.0


@dataclass(frozen=True, slots=True)
class WalkingConfig:
    """The whole walking controller.

    Attributes:
        lip, gait: the pendulum and the footstep plan (robot.md defaults).
        timing: fixed (eq. 5 at the nominal timing, the baseline) or optimized (eq. 7 every
            ``update_period_s`` and on a detected push).
        solver: the eq. 7 solver of the optimized planner.
        control_period_s: the CoP and joint loop period [s].
        update_period_s: the step-timing update period [s].
        weights: eq. 7's ``(a1, a2)`` [1/m^2]: the end-of-step DCM error weighs 100 times the
            CoP's distance from the sole centre (the paper gives no values). On this robot the
            timing can hardly shorten a step (the swing floor, ``min_swing_time_s`` 0.55 s, is
            0.05 s under the nominal 0.6 s), so at the floor the CoP must take the error, as
            eq. 5 does for fixed timing; equal weights hand ``1 / (1 + c^2)`` of it (``c =
            e^(omega tau) - 1``) to the next step at every re-solve, the next step is shortened
            again, and the error stays (DEVELOPING.md, "Why optimized timing falls where fixed
            timing walks"). 10, 100 and 1000 give the same whole-robot sweep within a cell.
        dcm_tolerance_m: eq. 7's ``(Delta x, Delta y)`` [m]; None: the lipsim default.
        retime_cop_fraction: the optimized planner re-times a step only when the current plan
            asks eq. 5 for a CoP beyond this fraction of the CoP box's half-size [-] (0: at
            every update, as the LIP walker), or ``retime_after_push_s`` after a push [s].
        ds_horizon_s: the double-support DCM feedback aims this far past the end of the double
            support [s] (:mod:`~firmware_py.walking.tracking`; ``T_ss`` is the LIP walker's).
        settle_s: double-support settle at rest before the walk starts [s].
        acceleration_filter_s: time constant of the low-pass on the reference joint
            accelerations (differences of the IK references) fed to the inverse dynamics [s].
        joint_acceleration_limit_rad_s2: clip of those accelerations [rad/s^2].
        knee_min_rad: the least knee bend the leg IK returns [rad]. Near full extension the
            reach hardly grows (``2 l cos(k / 2)``: 6.7 mm between 0.3 rad and straight) while
            the angle is the whole margin to the knee's limit at 0 rad: a stance or swing leg
            asked for 0.02 rad overshot into the limit (JOINT_LIMIT) in the whole stack.
        swing, touchdown, com, ankle, joints: the parts.
    """

    lip: LipParams = field(default_factory=LipParams)
    gait: GaitParams = field(default_factory=GaitParams)
    timing: Timing = Timing.OPTIMIZED
    solver: SolverName = SolverName.ANALYTIC
    control_period_s: float = 0.005
    update_period_s: float = 0.1
    weights: tuple[float, float] = (1.0, 100.0)
    dcm_tolerance_m: tuple[float, float] | None = None
    retime_cop_fraction: float = 0.5
    retime_after_push_s: float = 0.3
    ds_horizon_s: float = 0.2
    settle_s: float = 0.5
    acceleration_filter_s: float = 0.01
    joint_acceleration_limit_rad_s2: float = 300.0
    knee_min_rad: float = 0.3
    swing: SwingConfig = field(default_factory=SwingConfig)
    touchdown: TouchdownConfig = field(default_factory=TouchdownConfig)
    com: ComConfig = field(default_factory=ComConfig)
    ankle: AnkleConfig = field(default_factory=AnkleConfig)
    joints: JointLoopConfig = field(default_factory=JointLoopConfig)

    @property
    def omega(self) -> float:
        """LIP natural frequency [1/s]."""
        return self.lip.omega

    def lip_walk_config(self) -> WalkConfig:
        """The LIP walker's configuration with the same gait, timing and loop rates (the
        planner reuses :mod:`firmware_py.lipsim.controller` through it)."""
        return WalkConfig(
            lip=self.lip,
            gait=self.gait,
            timing=self.timing,
            solver=self.solver,
            control_period_s=self.control_period_s,
            update_period_s=self.update_period_s,
            weights=self.weights,
            dcm_tolerance_m=self.dcm_tolerance_m,
        )
