"""The momentum-balance external-force observer on a synthetic LIP with known pushes.

A 45 kg LIP (CoM 0.65 m above the ground) balances under a DCM feedback on its CoP; the
sensors the observer gets are made from it: the IMU's acceleration at the CoM (gravity removed,
world axes) and the F/T forces (foot on leg, both feet added, world axes), with the sensor
nodes' noise and turn-on biases (BMI088 / Mini45 class) unless said otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest

from firmware_py.estimation import StateEstimator
from firmware_py.estimation.config import (
    ContactConfig,
    EstimatorConfig,
    EstimatorConfigError,
    ExternalForceConfig,
    PushConfig,
)
from firmware_py.estimation.contact import FootContacts
from firmware_py.estimation.external_force import (
    BelowSensorMomentum,
    ExternalForceObserver,
    mass_below_sensor,
    median_of_three,
)
from firmware_py.estimation.push import PushDetector
from firmware_py.model import RobotModel
from firmware_py.runtime.state import EstimateState

DT = 0.005
MASS = 45.0
PLATES = 0.6  # two 0.3 kg sole plates below the sensors, standing still here
G = 9.81
OMEGA = EstimatorConfig().lip_omega_per_s
DCM_GAIN_PER_S = 3.0
PUSH_CONFIG = PushConfig(dcm_error_threshold_m=1e3, dcm_rate_threshold_m_s=1e3)  # force alone


@dataclass
class Noise:
    """White noise std and turn-on bias std: IMU acceleration [m/s^2], the carried term's
    kinematic rate [m/s] (0.15 m/s^2 once differenced, the gyro's share) and each F/T force
    [N] (two sensors)."""

    acceleration_std: float = 0.03
    acceleration_bias_std: float = 0.05
    rate_std: float = 5e-4
    force_std: float = 0.2
    force_bias_std: float = 2.0


@dataclass
class Run:
    force_n: np.ndarray  # the observer's compensated estimate, one row per cycle
    detections: list[int]  # cycles at which a push was detected
    estimate: EstimateState
    observer: ExternalForceObserver


def lip_run(
    duration_s: float,
    push_n: tuple[float, float] = (0.0, 0.0),
    push_start_s: float = 2.0,
    push_duration_s: float = 0.1,
    noise: Noise | None = None,
    seed: int = 0,
    config: ExternalForceConfig | None = None,
    force_bias_n: tuple[float, float] = (0.0, 0.0),
) -> Run:
    """The LIP with the push, the observer and the push detector, cycle by cycle."""
    rng = np.random.default_rng(seed)
    observer = ExternalForceObserver(config or ExternalForceConfig(), MASS, PLATES, G)
    detector = PushDetector(PUSH_CONFIG, dcm_per_impulse_m_per_n_s=1.0 / (MASS * OMEGA))
    estimate = EstimateState()
    c, v = np.zeros(2), np.zeros(2)
    accel_bias = np.zeros(3) if noise is None else rng.normal(0, noise.acceleration_bias_std, 3)
    force_bias = np.zeros(3) if noise is None else rng.normal(0, noise.force_bias_std, 3) * 2**0.5
    force_bias[0:2] += force_bias_n
    acceleration, rate, force, q = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
    rows, detections = [], []
    start, end = round(push_start_s / DT), round((push_start_s + push_duration_s) / DT)
    for k in range(round(duration_s / DT)):
        f = np.array(push_n) if start <= k < end else np.zeros(2)
        xi = c + v / OMEGA
        cop = xi + DCM_GAIN_PER_S / OMEGA * xi
        a = OMEGA**2 * (c - cop) + f / MASS
        acceleration[0:2], acceleration[2] = a, 0.0
        force[0:2] = MASS * a - f  # the ground's force on the LIP, through the sensors
        force[2] = (MASS - PLATES) * G
        rate[:] = 0.0
        q[0:2] = -PLATES * v  # the plates stand still: q = sum m_i (0 - c_dot)
        if noise is not None:
            acceleration += accel_bias + rng.normal(0, noise.acceleration_std, 3)
            rate += rng.normal(0, noise.rate_std, 3)
            force += force_bias + rng.normal(0, noise.force_std * 2**0.5, 3)
        else:
            force += force_bias
        observer.update(acceleration, rate, q, force, DT)
        if detector.update(0.0, 0.0, k * 5_000_000, DT, estimate, observer.horizontal_n):
            detections.append(k)
        rows.append(observer.force_in_world_n.copy())
        # The LIP moves on (semi-implicit Euler).
        v += a * DT
        c += v * DT
    return Run(np.array(rows), detections, estimate, observer)


@pytest.mark.parametrize(
    ("push_n", "seed"),
    [((60.0, 0.0), 1), ((0.0, -60.0), 2), ((-70.7, 70.7), 3), ((100.0, 0.0), 4)],
    ids=["60N-forward", "60N-right", "100N-back-left", "100N-forward"],
)
def test_a_lip_push_is_detected_within_n_plus_2_cycles_and_its_force_within_10_percent(
    push_n: tuple[float, float], seed: int
) -> None:
    """Noisy sensors, 0.1 s push after 2 s: one detection, at most
    ``external_force_confirm_cycles`` + 2 cycles after the first cycle with the force; the
    estimate over the push's second half within 10 % of the force; the push's size within
    10 % of ``F T / (m omega)``."""
    run = lip_run(3.0, push_n, noise=Noise(), seed=seed)
    start = round(2.0 / DT)
    assert len(run.detections) == 1
    latency = run.detections[0] - start + 1  # 1: the push's first cycle
    print(f"\n{push_n} N: detected after {latency} cycles")
    assert latency <= PUSH_CONFIG.external_force_confirm_cycles + 2
    force = np.array(push_n)
    plateau = run.force_n[start + 10 : start + 20, 0:2].mean(axis=0)
    assert np.linalg.norm(plateau - force) < 0.1 * np.linalg.norm(force)
    size = np.linalg.norm(force) * 0.1 / (MASS * OMEGA)
    assert run.estimate.push_last_size_m == pytest.approx(size, rel=0.1)
    assert run.estimate.push_count == 1


@pytest.mark.parametrize("seed", [5, 6, 7])
def test_no_detection_without_a_push_under_noise(seed: int) -> None:
    """20 s of balancing with noisy sensors and 5 N / -8 N of F/T bias on top of the drawn
    ones: no detection, the estimate below the re-arm level (half the threshold) after the
    first second."""
    run = lip_run(20.0, noise=Noise(), seed=seed, force_bias_n=(5.0, -8.0))
    horizontal = np.hypot(run.force_n[:, 0], run.force_n[:, 1])
    assert run.detections == [] and run.estimate.push_count == 0
    rearm_n = PUSH_CONFIG.rearm_fraction * PUSH_CONFIG.external_force_threshold_n
    assert horizontal[round(1.0 / DT) :].max() < rearm_n


def test_ideal_sensors_give_the_force_exactly_after_the_lag() -> None:
    """No noise: the estimate approaches the force as ``1 - (1 - K dt)^n`` after the
    median's one-cycle delay (the plates' share of the acceleration step aside), and is the
    force within 0.1 N once settled."""
    run = lip_run(2.5, (80.0, 0.0), push_duration_s=0.2, config=ExternalForceConfig())
    start = round(2.0 / DT)
    gain = ExternalForceConfig().gain_per_s * DT
    assert run.force_n[start, 0] == pytest.approx(0.0, abs=1e-9)  # the median held it
    assert run.force_n[start + 1, 0] == pytest.approx(80.0 * gain, rel=0.02)
    assert run.force_n[start + 30, 0:2] == pytest.approx([80.0, 0.0], abs=0.1)


def test_a_tilted_attitude_estimate_leaks_nothing() -> None:
    """The IMU acceleration and the F/T forces are turned into world axes with the same
    attitude: a 3 deg tilt error turns the weight 23 N into the horizontal of both, and the
    residual keeps nothing of it (the force is the true one, turned by 3 deg)."""
    tilt = math.radians(3.0)
    rotation = np.array(
        [[math.cos(tilt), 0, math.sin(tilt)], [0, 1, 0], [-math.sin(tilt), 0, math.cos(tilt)]]
    )
    config = ExternalForceConfig(bias_time_constant_s=None)
    observer = ExternalForceObserver(config, MASS, 0.0, G)  # no plates: the tilt alone
    gravity, push = np.array([0.0, 0.0, -G]), np.array([0.0, 50.0, 0.0])
    acceleration = push / MASS  # pushed sideways, the ground holding the weight only
    imu = rotation @ (acceleration - gravity) + gravity  # the specific force turned wrong
    sensors = rotation @ np.array([0.0, 0.0, MASS * G])
    zeros = np.zeros(3)
    for _ in range(200):
        observer.update(imu, zeros, zeros, sensors, DT)
    assert observer.force_in_world_n == pytest.approx(rotation @ push, abs=1e-9)
    # Had the acceleration been the true one, the weight's 23 N would have leaked into x.
    observer.reset()
    for _ in range(200):
        observer.update(acceleration, zeros, zeros, sensors, DT)
    assert observer.force_in_world_n[0] == pytest.approx(-MASS * G * math.sin(tilt), rel=1e-6)


def test_a_single_cycle_outlier_is_taken_out_by_the_median() -> None:
    """An impact between two samples: 1000 N in one cycle's acceleration only. With the
    median the estimate does not move; without it it jumps by K dt of it."""
    zeros = np.zeros(3)
    weight = np.array([0.0, 0.0, (MASS - PLATES) * G])
    for median, expected in ((True, 0.0), (False, 1000.0 * 150.0 * DT)):
        observer = ExternalForceObserver(
            ExternalForceConfig(median_of_three=median, bias_time_constant_s=None), MASS, PLATES, G
        )
        for k in range(20):
            spike = np.array([1000.0 / (MASS - PLATES), 0.0, 0.0]) if k == 10 else zeros
            observer.update(spike, zeros, zeros, weight, DT)
            if k == 10:
                assert observer.force_in_world_n[0] == pytest.approx(expected, abs=1e-6)
    assert median_of_three(3.0, -1.0, 2.0) == 2.0
    assert median_of_three(1.0, 1.0, 9.0) == 1.0


def test_the_bias_is_learned_and_a_push_is_not() -> None:
    """A constant 12 N F/T offset is gone after the bias window; a 60 N push held 0.5 s
    moves the learned offset by less than 0.5 N (learning pauses)."""
    run = lip_run(4.5, (60.0, 0.0), push_start_s=3.0, push_duration_s=0.5,
                  force_bias_n=(-12.0 * 0.6, -12.0 * 0.8))  # fmt: skip
    before = round(3.0 / DT)
    assert abs(run.force_n[before - 1, 0:2]).max() < 0.5
    assert run.observer.bias_xy_n == pytest.approx([7.2, 9.6], abs=0.5)
    plateau = run.force_n[before + 50 : before + 100, 0:2].mean(axis=0)
    assert plateau == pytest.approx([60.0, 0.0], abs=1.0)


def test_a_swinging_plate_is_no_external_force() -> None:
    """The body stands still on one foot while the other sole plate (0.3 kg) swings back and
    forth at 2 Hz, 20 m/s^2: the whole-body CoM accelerates by the plate's share, the sensors'
    forces add up to the body's weight alone (the stance foot takes the plate's pull). Its
    momentum relative to the CoM, ``q``, takes it out; without ``q`` the estimate would
    swing by ~6 N."""
    plate, w, amplitude = 0.3, 2.0 * math.pi * 2.0, 20.0
    sensors, zeros = np.array([0.0, 0.0, (MASS - PLATES) * G]), np.zeros(3)
    peaks = []
    for with_q in (True, False):
        observer = ExternalForceObserver(
            ExternalForceConfig(bias_time_constant_s=None), MASS, PLATES, G
        )
        peak = 0.0
        for k in range(200):
            t = k * DT
            plate_velocity = -amplitude / w * math.cos(w * t)
            com_velocity = plate * plate_velocity / MASS
            com_acceleration = np.array([plate * amplitude * math.sin(w * t) / MASS, 0.0, 0.0])
            q = np.zeros(3)
            if with_q:  # the swing plate and the stance plate, relative to the CoM
                q[0] = plate * (plate_velocity - com_velocity) + plate * (0.0 - com_velocity)
            observer.update(com_acceleration, zeros, q, sensors, DT)
            if k > 50:
                peak = max(peak, observer.horizontal_n)
        peaks.append(peak)
    assert peaks[0] < 0.3
    assert peaks[1] > 4.0


def test_parts_below_the_sensors_from_the_description() -> None:
    """Strider: the 0.3 kg sole plate below each sensor, its CoM 15 mm below the sensor."""
    model = RobotModel()
    for side in ("left", "right"):
        mass, links = mass_below_sensor(model.description, side)
        assert mass == pytest.approx(0.3) and links == [f"{side}_foot"]
    below = BelowSensorMomentum(model, model.description)
    assert below.total_kg == pytest.approx(0.6)
    assert below.com_in_sensor_m == pytest.approx(np.array([[0.0, 0.0, -0.015]] * 2), abs=1e-9)


def test_config_validation_names_the_field() -> None:
    with pytest.raises(EstimatorConfigError, match=r"ExternalForceConfig.gain_per_s"):
        ExternalForceConfig(gain_per_s=0.0)
    with pytest.raises(EstimatorConfigError, match=r"ExternalForceConfig.bias_time_constant_s"):
        ExternalForceConfig(bias_time_constant_s=-1.0)
    with pytest.raises(EstimatorConfigError, match=r"PushConfig.external_force_threshold_n"):
        PushConfig(external_force_threshold_n=math.nan)
    with pytest.raises(EstimatorConfigError, match=r"PushConfig.external_force_confirm_cycles"):
        PushConfig(external_force_confirm_cycles=0)


def test_the_plates_momentum_is_the_rate_of_their_mass_moments_about_the_com() -> None:
    """``q`` from the odometry's kinematics (base origin held, rotating) equals the central
    difference of ``sum_i m_i (x_i - c)`` along the same motion."""
    model = RobotModel()
    estimator = StateEstimator(model)
    rng = np.random.default_rng(3)
    joints = np.array(model.description.standing_positions()) + rng.normal(0, 0.1, 20)
    rates = rng.normal(0.0, 1.0, 20)
    omega = np.array([0.3, -0.2, 0.5])  # pelvis axes
    tilted = pin.Quaternion(pin.rpy.rpyToMatrix(0.1, -0.05, 0.2))
    contacts, below = FootContacts(ContactConfig()), estimator.below_sensors

    def moments(time_s: float) -> np.ndarray:
        rotation = tilted.toRotationMatrix() @ pin.exp3(omega * time_s)
        turned = pin.Quaternion(rotation)
        wxyz = np.array([turned.w, turned.x, turned.y, turned.z])
        estimator.odometry.update(joints + rates * time_s, rates, wxyz, omega, contacts)
        data, total = model.data, np.zeros(3)
        for i, side in enumerate(("left", "right")):
            plate = data.oMf[model.ft_frame_id[side]].act(below.com_in_sensor_m[i])
            total += below.masses_kg[i] * (plate - data.com[0])
        return total

    h = 1e-6
    numeric = (moments(h) - moments(-h)) / (2 * h)
    moments(0.0)
    q = below.update(estimator.odometry.com_velocity_relative_m_s)
    assert q == pytest.approx(numeric, abs=1e-6)
    assert np.linalg.norm(q) > 0.05  # a motion that moves the plates
