"""The momentum-balance external force against the PyBullet plant: standing, pushed.

As in ``test_estimation_plant``: the robot stands under the test's PD + gravity compensation,
its sensors (seeded noise and turn-on biases) go through ``StateEstimator.update`` every 5 ms;
``Plant.push`` applies a known force on the pelvis. The DCM criteria are switched off
(thresholds out of reach) where the force criterion is measured alone. Run with ``-s`` to see
the figures.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest
from estimation_plant_harness import DT_S, SensorNoise, StandingController, read_sensors, run_cycle

from firmware_py.estimation import EstimatorConfig, PushConfig, StateEstimator
from firmware_py.model import RobotModel
from firmware_py.runtime.state import RobotState
from sim_bus.plant import Plant

FORCE_ONLY = EstimatorConfig(push=PushConfig(dcm_error_threshold_m=1e3, dcm_rate_threshold_m_s=1e3))


@pytest.fixture(scope="module")
def plant() -> Iterator[Plant]:
    with Plant() as plant:
        yield plant


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def stand(
    plant: Plant, model: RobotModel, config: EstimatorConfig
) -> tuple[StandingController, StateEstimator, RobotState]:
    plant.reset()
    return StandingController(plant), StateEstimator(model, config=config), RobotState.create()


def step(plant, controller, estimator, state, noise) -> None:
    run_cycle(plant, controller)
    read_sensors(plant, state, noise)
    estimator.update(state, DT_S)


@pytest.mark.parametrize(
    ("force_n", "seed"),
    [
        ((60.0, 0.0, 0.0), 8),
        ((0.0, -60.0, 0.0), 9),
        ((100.0, 0.0, 0.0), 7),
        ((-70.7, 70.7, 0.0), 8),
    ],
    ids=["60N-forward", "60N-right", "100N-forward", "100N-back-left"],
)
def test_a_push_is_detected_by_its_force_within_six_cycles(
    plant: Plant, model: RobotModel, force_n: tuple[float, float, float], seed: int
) -> None:
    """Noisy sensors, 1 s standing, then 0.1 s of push: detected by the force criterion
    within 6 cycles of the push's first cycle, once; the force over the push's second half
    within 15 % of the applied one (vector), the push's size within 15 % of F T / (m omega)."""
    controller, estimator, state = stand(plant, model, FORCE_ONLY)
    noise = SensorNoise(seed=seed)
    for _ in range(round(1.0 / DT_S)):
        step(plant, controller, estimator, state, noise)
    assert state.estimate.push_count == 0
    plant.push(force_n, 0.1)
    detected_after, forces = None, []
    for k in range(1, round(0.5 / DT_S) + 1):
        step(plant, controller, estimator, state, noise)
        forces.append(estimator.external_force_in_world_n[0:2].copy())
        if state.estimate.replan_requested and detected_after is None:
            detected_after = k  # 1: the first cycle with the push's effect
        state.estimate.replan_requested = False
    applied = np.array(force_n[0:2])
    plateau = np.mean(forces[10:20], axis=0)
    error = float(np.linalg.norm(plateau - applied) / np.linalg.norm(applied))
    size = float(np.linalg.norm(applied)) * 0.1 / (model.total_mass_kg * estimator.omega_per_s)
    print(
        f"\npush {force_n} N: detected after {detected_after} cycles, force "
        f"{plateau.round(1)} N ({error * 100:.1f} % off), size "
        f"{state.estimate.push_last_size_m * 1e3:.1f} mm (F T / (m omega) {size * 1e3:.1f} mm)"
    )
    assert detected_after is not None and detected_after <= 6
    assert state.estimate.push_count == 1
    assert error < 0.15
    assert state.estimate.push_last_size_m == pytest.approx(size, rel=0.15)


def test_standing_five_seconds_with_noise_the_force_stays_quiet(
    plant: Plant, model: RobotModel
) -> None:
    """Noisy sensors (the seed with the largest turn-on biases of the plant tests): no
    detection in 5 s and, after the warm-up, the horizontal force below the re-arm level
    (half the threshold), the learned offset within what the biases explain."""
    controller, estimator, state = stand(plant, model, FORCE_ONLY)
    noise = SensorNoise(seed=8)
    largest = 0.0
    for k in range(round(5.0 / DT_S)):
        step(plant, controller, estimator, state, noise)
        if k * DT_S >= FORCE_ONLY.push.warmup_s:
            largest = max(largest, estimator.external_force.horizontal_n)
    offset = estimator.external_force.bias_xy_n
    print(f"\nstanding 5 s: largest |f_xy| {largest:.1f} N, learned offset {offset.round(1)} N")
    push = FORCE_ONLY.push
    assert state.estimate.push_count == 0 and not state.estimate.replan_requested
    assert largest < push.rearm_fraction * push.external_force_threshold_n
    assert float(np.hypot(*offset)) < 15.0
