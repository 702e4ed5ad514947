"""The estimator against the PyBullet plant's ground truth: standing, pushed, allocation.

The robot stands under the harness's PD + gravity compensation; every 5 ms its joint
readings, IMU and ankle F/T wrenches go into a RobotState and through
``StateEstimator.update``; the plant's ground truth (CoM, its velocity, contact CoP, pelvis
orientation) is what the estimate is compared with. Run with ``-s`` to see the figures.
"""

from __future__ import annotations

import gc
import itertools
import math
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pytest
from estimation_plant_harness import (
    DT_S,
    SensorNoise,
    StandingController,
    read_sensors,
    rotation_angle_deg,
    run_cycle,
)

from firmware_py.estimation import StateEstimator
from firmware_py.estimation.config import EstimatorConfig, LevelConfig
from firmware_py.estimation.quaternion import quaternion_multiply_wxyz
from firmware_py.model import RobotModel
from firmware_py.runtime.interfaces import Estimator
from firmware_py.runtime.state import RobotState
from sim_bus.plant import Plant
from sim_bus.sensors.noise import ImuNoise

SETTLE_S = 0.1  # the robot drops 0.2 mm onto its feet at spawn: compare from here on
FOOT_COP_MIN_FORCE_N = 100.0


@pytest.fixture(scope="module")
def plant() -> Iterator[Plant]:
    with Plant() as plant:
        yield plant


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@dataclass
class Errors:
    """Largest errors [m, m/s, deg] seen over the compared cycles, and compute times [ns]."""

    com_m: float = 0.0
    com_velocity_m_s: float = 0.0
    cop_m: float = 0.0
    cop_foot_m: float = 0.0
    orientation_deg: float = 0.0
    dcm_m: float = 0.0
    base_velocity_m_s: float = 0.0
    update_ns: list[int] = field(default_factory=list)

    def record(self, plant: Plant, estimator: StateEstimator, state: RobotState) -> None:
        e = state.estimate
        com, velocity = plant.com_in_world(), plant.com_velocity_in_world()
        self.com_m = max(self.com_m, float(np.linalg.norm(e.com_position_in_world_m - com)))
        self.com_velocity_m_s = max(
            self.com_velocity_m_s, float(np.linalg.norm(e.com_velocity_in_world_m_s - velocity))
        )
        cop = plant.contact_cop_in_world()
        self.cop_m = max(self.cop_m, float(np.linalg.norm(e.cop_measured_in_world_m - cop[:2])))
        feet = (("left", e.cop_left_in_world_m), ("right", e.cop_right_in_world_m))
        for force, (side, estimate) in zip(estimator.foot_vertical_force_n, feet, strict=True):
            # A foot that barely touches has an ill-conditioned CoP (its own 0.3 kg and its
            # rocking are then a large part of the wrench): compared while it carries weight.
            if force > FOOT_COP_MIN_FORCE_N:
                foot = plant.contact_cop_in_world(side)
                error = float(np.linalg.norm(estimate - foot[:2]))
                self.cop_foot_m = max(self.cop_foot_m, error)
        _, quaternion_xyzw = plant.base_pose()
        angle = rotation_angle_deg(estimator.odometry.q[3:7], quaternion_xyzw)
        self.orientation_deg = max(self.orientation_deg, angle)
        base_velocity, _ = plant.base_twist()
        error = float(np.linalg.norm(estimator.base_velocity_in_world_m_s - base_velocity))
        self.base_velocity_m_s = max(self.base_velocity_m_s, error)
        dcm = com[:2] + velocity[:2] / estimator.omega_per_s
        self.dcm_m = max(self.dcm_m, float(np.linalg.norm(e.dcm_in_world_m - dcm)))

    def report(self, title: str) -> str:
        times = np.array(self.update_ns) / 1e3
        return (
            f"{title}: max errors CoM {self.com_m * 1e3:.2f} mm, CoM velocity "
            f"{self.com_velocity_m_s:.4f} m/s, CoP {self.cop_m * 1e3:.2f} mm (per foot "
            f"{self.cop_foot_m * 1e3:.2f} mm), orientation {self.orientation_deg:.3f} deg, DCM "
            f"{self.dcm_m * 1e3:.2f} mm, pelvis velocity {self.base_velocity_m_s:.4f} m/s; "
            f"update median {np.median(times):.0f} us, "
            f"p99 {np.percentile(times, 99):.0f} us"
        )


def bias_tilt_deg(noise: SensorNoise) -> float:
    """The tilt [deg] the accelerometer's horizontal turn-on bias fakes: no gyro +
    accelerometer filter can see it (standing still it is indistinguishable from a tilt), so
    the orientation error is bounded by it plus what the filter adds."""
    bias = noise.accel.bias
    return math.degrees(math.hypot(bias[0], bias[1]) / 9.81)


def start(plant: Plant, model: RobotModel) -> tuple[StandingController, StateEstimator, RobotState]:
    plant.reset()
    estimator = StateEstimator(model)
    typed: Estimator = estimator  # it implements the runtime's Estimator protocol
    assert typed is estimator
    return StandingController(plant), estimator, RobotState.create()


def cycle(plant, controller, estimator, state, noise=None, errors=None) -> None:
    run_cycle(plant, controller)
    read_sensors(plant, state, noise)
    begin = time.perf_counter_ns()
    estimator.update(state, DT_S)
    elapsed = time.perf_counter_ns() - begin
    if errors is not None and plant.time_s >= SETTLE_S:
        errors.update_ns.append(elapsed)
        errors.record(plant, estimator, state)


@pytest.mark.parametrize("noisy", [False, True], ids=["ideal-sensors", "noisy-sensors"])
def test_standing_five_seconds_matches_the_truth_and_detects_no_push(
    plant: Plant, model: RobotModel, noisy: bool
) -> None:
    """CoM within 1 cm, its velocity within 0.05 m/s, CoP within 5 mm (both feet's, and each
    foot's while it carries over 100 N), pelvis orientation within 1 deg; the plan's DCM is
    the feet's midpoint and no push is detected in 5 s. Noisy: the sensor nodes' white noise
    and turn-on biases (BMI088 / Mini45 class)."""
    controller, estimator, state = start(plant, model)
    state.plan.dcm_desired_in_world_m[:] = 0.0  # the plant spawns the feet around the origin
    noise = SensorNoise(seed=7) if noisy else None
    errors = Errors()
    for _ in range(round(5.0 / DT_S)):
        cycle(plant, controller, estimator, state, noise, errors)
    print("\n" + errors.report("standing, " + ("noisy" if noisy else "ideal") + " sensors"))
    assert errors.com_m < 0.01
    assert errors.com_velocity_m_s < 0.05
    assert errors.cop_m < 0.005 and errors.cop_foot_m < 0.005
    assert errors.orientation_deg < 1.0
    if noise is not None:
        assert errors.orientation_deg < bias_tilt_deg(noise) + 0.25
    assert errors.base_velocity_m_s < 0.05
    assert state.estimate.push_count == 0 and not state.estimate.replan_requested
    assert estimator.contacts.in_contact == [True, True]
    # Well below the thresholds, not just under them.
    assert estimator.push.dcm_rate_m_s < 0.5 * estimator.config.push.dcm_rate_threshold_m_s


@pytest.mark.parametrize(
    ("force_n", "noisy"),
    [((100.0, 0.0, 0.0), False), ((0.0, -100.0, 0.0), True)],
    ids=["100N-forward-ideal", "100N-right-noisy"],
)
def test_push_is_detected_within_three_cycles_once(
    plant: Plant, model: RobotModel, force_n: tuple[float, float, float], noisy: bool
) -> None:
    """Plant.push 100 N for 0.1 s on the pelvis after 1 s of standing, the plan's DCM the
    pre-push DCM: detected within 3 cycles of the push's onset, counted once (the lateral push
    nearly lifts the left foot, which lands hard 0.3 s later: no second count), and the
    estimate stays within the standing bounds through the push and the recovery."""
    controller, estimator, state = start(plant, model)
    noise = SensorNoise(seed=8) if noisy else None
    for _ in range(round(1.0 / DT_S)):
        cycle(plant, controller, estimator, state, noise)
    assert state.estimate.push_count == 0
    state.plan.dcm_desired_in_world_m[:] = state.estimate.dcm_in_world_m
    record = plant.push(force_n, 0.1)
    errors = Errors()
    detected_after = None
    for k in range(1, round(0.6 / DT_S) + 1):
        cycle(plant, controller, estimator, state, noise, errors)
        if state.estimate.replan_requested and detected_after is None:
            detected_after = k  # cycles since the push began (1: the first with its effect)
            assert state.estimate.push_last_time_ns == state.time_ns
        state.estimate.replan_requested = False  # the executive clears it when it plans
    print("\n" + errors.report(f"push {force_n} N"))
    print(f"detected {detected_after} cycles after the push started at {record.start_s} s")
    assert detected_after is not None and detected_after <= 3
    assert state.estimate.push_count == 1
    assert state.estimate.push_last_size_m > 0.0
    assert errors.com_m < 0.01 and errors.com_velocity_m_s < 0.05
    assert errors.orientation_deg < 1.0
    if noise is not None:
        assert errors.orientation_deg < bias_tilt_deg(noise) + 0.25


def test_steady_state_update_does_not_allocate(plant: Plant, model: RobotModel) -> None:
    """Recorded plant readings replayed in a loop: after warm-up, the growth of
    sys.getallocatedblocks() over N updates and over 10 N updates does not scale with N."""
    controller, estimator, state = start(plant, model)
    s = state.sensors
    targets = (
        state.joints.position_rad,
        state.joints.velocity_rad_s,
        s.imu.gyro_rad_s,
        s.imu.accel_m_s2,
        s.imu.quaternion_wxyz,
        s.ft_left.force_n,
        s.ft_left.torque_nm,
        s.ft_right.force_n,
        s.ft_right.torque_nm,
    )
    recorded = []
    for _ in range(200):
        run_cycle(plant, controller)
        read_sensors(plant, state)
        recorded.append([a.copy() for a in targets])
    pairs = [tuple(zip(targets, row, strict=True)) for row in recorded]
    replay = itertools.cycle(pairs)

    def one_cycle() -> None:
        for target, source in next(replay):
            np.copyto(target, source)
        estimator.update(state, DT_S)

    def growth(calls: int) -> int:
        counts = np.zeros(2, dtype=np.int64)
        loop = itertools.repeat(None, calls)
        counts[0] = sys.getallocatedblocks()
        for _ in loop:
            one_cycle()
        counts[1] = sys.getallocatedblocks()
        return int(counts[1] - counts[0])

    for _ in range(400):
        one_cycle()
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        for _ in range(200):
            one_cycle()
        small, large = growth(200), growth(2000)
    finally:
        gc.enable()
        gc.unfreeze()
    print(f"\nallocated blocks growth: {small} over 200 updates, {large} over 2000")
    assert large < 50 and large <= small + 20


def _tilt_error_deg(plant: Plant, estimator: StateEstimator) -> float:
    """Angle between the estimated and the true pelvis up axes [deg]."""
    _, truth = plant.base_pose()
    estimate = estimator.odometry.q[3:7]  # (x, y, z, w)
    ups = []
    for x, y, z, w in (truth, estimate):
        ups.append(np.array([2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)]))
    return math.degrees(math.acos(min(1.0, float(ups[0] @ ups[1]))))


@pytest.mark.parametrize("level", [True, False], ids=["level-calibration", "no-calibration"])
def test_an_accelerometer_bias_is_calibrated_away_while_standing(
    plant: Plant, model: RobotModel, level: bool
) -> None:
    """A 0.1 m/s^2 horizontal accelerometer bias (2 sigma of the node's model) fakes a
    0.58 deg tilt that no gyro + accelerometer filter can see; standing 1.5 s on the level
    plant, the level calibration (0.5 s) finds it from the kinematics and the tilt error is
    then under 0.05 deg, where without it stays near the faked tilt."""
    plant.reset()
    # The stance soles' tilt correction off: the calibration alone.
    config = EstimatorConfig(level=LevelConfig(enabled=level, stance_tilt_gain_per_s=0.0))
    estimator = StateEstimator(model, config=config)
    controller, state = StandingController(plant), RobotState.create()
    quiet = ImuNoise(angular_velocity_bias_std_rad_s=0.0, specific_force_bias_std_m_s2=0.0)
    noise = SensorNoise(seed=7, imu=quiet)
    noise.accel.bias[:] = (0.07, -0.07, 0.0)
    faked = bias_tilt_deg(noise)
    assert faked == pytest.approx(0.58, abs=0.01)
    for _ in range(round(1.5 / DT_S)):
        cycle(plant, controller, estimator, state, noise)
    error = _tilt_error_deg(plant, estimator)
    print(f"\naccelerometer bias {noise.accel.bias} (tilt {faked:.2f} deg): level "
          f"calibration {'on' if level else 'off'}, tilt error {error:.3f} deg, bias learnt "
          f"{estimator.level.bias_m_s2}")
    if level:
        assert estimator.level.done
        assert np.allclose(estimator.level.bias_m_s2[:2], noise.accel.bias[:2], atol=0.01)
        assert error < 0.05
    else:
        assert error > 0.7 * faked


def _heading_rad(x: float, y: float, z: float, w: float) -> float:
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@pytest.mark.parametrize("align", [True, False], ids=["heading-aligned", "imu-heading"])
def test_the_level_calibration_takes_the_heading_from_the_start_stance(
    plant: Plant, model: RobotModel, align: bool
) -> None:
    """An IMU whose own heading is 20 mrad off (its on-board estimate: gyro-integrated or
    magnetic, not the bricks'): with ``align_heading`` the calibration turns the estimate to
    the soles' forward axis, the world's +x, and places the feet again; without it every
    frame stays turned by the IMU's heading (1.4 mm sideways per 0.15 m step walking)."""
    plant.reset()
    config = EstimatorConfig(level=LevelConfig(align_heading=align, stance_tilt_gain_per_s=0.0))
    estimator = StateEstimator(model, config=config)
    controller, state = StandingController(plant), RobotState.create()
    offset = 0.02
    turn = np.array([math.cos(0.5 * offset), 0.0, 0.0, math.sin(0.5 * offset)])
    for _ in range(round(1.0 / DT_S)):
        run_cycle(plant, controller)
        read_sensors(plant, state)
        imu = state.sensors.imu
        quaternion_multiply_wxyz(turn, imu.quaternion_wxyz, imu.quaternion_wxyz)
        estimator.update(state, DT_S)
    _, truth_xyzw = plant.base_pose()
    error = _heading_rad(*estimator.odometry.q[3:7]) - _heading_rad(*truth_xyzw)
    sole_errors = []
    for i, side in enumerate(("left", "right")):
        sole, _ = plant.link_pose_in_world(model.description.foot(side).sole_frame)
        sole_errors.append(float(np.linalg.norm(estimator.odometry.sole_in_world_m[i] - sole)))
    print(f"\nIMU heading {offset * 1e3:.0f} mrad off, align_heading={align}: heading error "
          f"{error * 1e3:.2f} mrad, removed {estimator.heading_aligned_rad * 1e3:.2f} mrad, "
          f"soles {sole_errors[0] * 1e3:.2f} / {sole_errors[1] * 1e3:.2f} mm")
    assert estimator.level.done
    if align:
        assert abs(error) < 1e-3
        assert estimator.heading_aligned_rad == pytest.approx(offset, abs=1e-3)
        assert max(sole_errors) < 2e-3
    else:
        assert error == pytest.approx(offset, abs=1e-3)
        assert estimator.heading_aligned_rad == 0.0
