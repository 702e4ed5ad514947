"""Configuration of one whole-stack walk (frozen, SI defaults) and the terrain it walks on.

``SimWalkConfig()`` is the paper's experiment: 11 steps of 0.15 m on the bricks, optimized
timing, no push, seed 0. The simulated robot is the default :class:`RobotSimConfig` (noise on,
encoder quantisation on, 4 Mbit/s chains, sensors at 500 Hz) with the bricks of the walk's
footstep plan and ``initial_joint_noise_rad`` of seeded noise on the standing posture at spawn
(the direct harness's 0.003 rad).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from firmware_py.lipsim.config import Push, Timing
from firmware_py.walking.config import WalkingConfig
from sim_bus.plant import Terrain, brick_terrain, paper_footholds
from sim_bus.robot import RobotSimConfig

#: The swing path's end above the brick in the whole stack [m] (SwingConfig): a few mm absorb
#: the estimate's support-height error (with none, fixed timing fell on 3 of seeds 0-4: the
#: sole met the brick while the path still descended); 3 mm and the slow press below walk
#: seeds 0-4 in both modes with every landing within 14.1 mm of its brick.
LANDING_CLEARANCE_M = 0.003
#: The press from there down to the brick [m/s] (SwingConfig.press_speed_m_s): the sole meets
#: it at about this speed with the swing leg's reflected rotor inertia behind it. At 0.2 m/s
#: the impact threw the robot up off both feet (14-31 unloaded cycles a walk over seeds 0-4,
#: the stance sole unloaded and turned by up to 2.5 deg, the odometry moved); at 0.1 m/s from
#: 3 mm it is 1-11, and the press takes 30 ms where it took 25.
PRESS_SPEED_M_S = 0.1
#: The swing apex above the brick in the whole stack [m] (SwingConfig.height_m, 0.06 by
#: default). The emulated motors keep to their speed-torque line
#: (:data:`sim_bus.robot.config.ROBOT_MOTORS`), and with a 6 cm apex the swing knee asks
#: 6.5 rad/s of an H54 whose no-load speed is 3.47 (fixed timing fell on seed 0, optimized
#: landed 43 mm off); 4 cm (HRP-4's) walks seeds 0-4 in both modes with every landing within
#: 17.7 mm and survives the 50 / 100 N pushes.
SWING_HEIGHT_M = 0.04


def whole_stack_walking() -> WalkingConfig:
    """The walking controller's configuration in the whole stack: :class:`WalkingConfig`'s
    defaults with the swing leg's IK from the upright reference pelvis (not the estimator's
    attitude, whose few tenths of a degree of bias would tilt every landing; the measured
    heading still turns it), the swing path ending :data:`LANDING_CLEARANCE_M` above the
    brick, pressed down at :data:`PRESS_SPEED_M_S`, and its apex :data:`SWING_HEIGHT_M` high."""
    walking = WalkingConfig()
    return dataclasses.replace(walking, swing=dataclasses.replace(
        walking.swing, measured_pelvis=False, landing_clearance_m=LANDING_CLEARANCE_M,
        press_speed_m_s=PRESS_SPEED_M_S, height_m=SWING_HEIGHT_M))


#: The plants ``--rotors`` names (:meth:`SimWalkConfig.with_rotors`).
ROTORS = ("lumped", "corrected")
#: Seeded noise on the standing posture at spawn [rad, 1 sigma] (the direct harness's).
INITIAL_JOINT_NOISE_RAD = 0.003
BRICK_HEIGHT_M = 0.05


@dataclass(frozen=True)
class SimWalkConfig:
    """One ``strider sim walk``.

    Attributes:
        walking: the walking controller's configuration (timing mode, gait, gains; default
            :func:`whole_stack_walking`).
        seed: seeds the simulator (spawn posture, motor and sensor noise).
        pushes: pushes on the pelvis; an onset by time counts from the walk's start (the
            first cycle of the walking controller, which then settles ``walking.settle_s`` in
            double support before the first transfer), an onset ``sK:P`` from the start of
            step K's single support as the controller's gait schedule entered it, plus P times
            the nominal single support.
        harness_s: the pelvis hangs in the simulator's harness (``hold_base="always"``) until
            the runtime has run this long and is in STAND (torque on) [s]: the estimator's
            attitude filter learns the gyro bias while the robot is still
            (``AttitudeConfig.startup_s``, 0.5 s), as on a gantry; then the glue lets go.
        stand_s: time standing on the bricks (standing controller, harness released) before
            the operator's walk command [s]; it includes the estimator's level calibration
            (:class:`~firmware_py.estimation.config.LevelConfig`: 0.2 s settling, 0.3 s
            average).
        rest_s: time at rest after the last step before the operator stop [s].
        landing_check_delay_s: a landed sole is compared with its brick this long after the
            touchdown [s].
        fall_height_fraction: fall when the pelvis is lower than this fraction of the LIP
            height above the support [-] (also: trunk tilt past ``fall_tilt_deg``, or any link
            but a sole touching the terrain).
        fall_tilt_deg: see above [deg].
        unloaded_force_fraction: a walking cycle counts as unloaded when the ground carries
            less than this fraction of the robot's weight on its feet (plant truth, the last
            physics step of the cycle): a landing that throws the robot up [-].
        sim: the simulated robot (terrain is always the walk's bricks).
        brick_height_m: height of the bricks [m].
        telemetry: capture every telemetry record (for the MCAP file and the plots).
        stop_after_s: if set, the operator stops the run this long after the runtime's
            start [s], wherever the walk is (benchmarks).
    """

    walking: WalkingConfig = field(default_factory=whole_stack_walking)
    seed: int = 0
    pushes: tuple[Push, ...] = ()
    harness_s: float = 1.0
    stand_s: float = 0.8
    rest_s: float = 1.0
    landing_check_delay_s: float = 0.1
    fall_height_fraction: float = 0.6
    fall_tilt_deg: float = 45.0
    unloaded_force_fraction: float = 1.0 / 3.0
    sim: RobotSimConfig = field(
        default_factory=lambda: RobotSimConfig(initial_joint_noise_rad=INITIAL_JOINT_NOISE_RAD,
                                               hold_base="always")
    )
    brick_height_m: float = BRICK_HEIGHT_M
    telemetry: bool = True
    stop_after_s: float | None = None

    @property
    def timing(self) -> Timing:
        return self.walking.timing

    def with_timing(self, timing: Timing) -> SimWalkConfig:
        """The same walk with another timing mode."""
        return dataclasses.replace(self, walking=dataclasses.replace(self.walking, timing=timing))

    def with_corrected_rotors(self) -> SimWalkConfig:
        """The same walk on a plant that cancels its lumped rotors' fake momentum
        (``PlantConfig.rotor_momentum_correction``); the controller then gets the firmware's
        own model, the real robot's (:class:`~tools.sim_walk.stages.WalkingStageFactory`)."""
        plant = dataclasses.replace(self.sim.plant, rotor_momentum_correction=True)
        return dataclasses.replace(self, sim=dataclasses.replace(self.sim, plant=plant))

    def with_rotors(self, rotors: str) -> SimWalkConfig:
        """The same walk on the plant ``rotors`` names: ``"corrected"``
        (:meth:`with_corrected_rotors`) or ``"lumped"`` (this one, unchanged)."""
        if rotors not in ROTORS:
            raise ValueError(f"rotors {rotors!r}: must be one of {', '.join(ROTORS)}")
        return self.with_corrected_rotors() if rotors == "corrected" else self

    @property
    def rotors(self) -> str:
        """``"corrected"`` on a plant that cancels its rotors' fake momentum, else ``"lumped"``."""
        return "corrected" if self.sim.plant.rotor_momentum_correction else "lumped"

    def budget_s(self) -> float:
        """The longest the walk may take from the walk command to rest [s]."""
        w, g = self.walking, self.walking.gait
        return (w.settle_s + g.initial_transfer_s + self.rest_s + 0.5
                + g.step_count * (g.single_support_max_s + g.double_support_s + 0.1))


def walk_terrain(config: SimWalkConfig) -> Terrain:
    """The bricks under the walk's footholds (the footstep plan's own layout)."""
    gait = config.walking.gait
    footholds = paper_footholds(gait.step_count, gait.step_length_m, gait.step_width_m,
                                "left" if gait.first_swing_left else "right")
    return brick_terrain(footholds, config.brick_height_m)
