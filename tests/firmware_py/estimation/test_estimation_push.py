"""Push detection logic: thresholds, warm-up, one count per excursion, refractory time."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_py.estimation.config import EstimatorConfig, EstimatorConfigError, PushConfig
from firmware_py.estimation.push import PushDetector, dcm_error_m, unexplained_dcm_rate_m_s
from firmware_py.runtime.state import EstimateState

DT = 0.005
CONFIG = PushConfig(
    dcm_error_threshold_m=0.03, dcm_rate_threshold_m_s=0.2, refractory_s=0.3, warmup_s=0.5
)


def run(detector: PushDetector, estimate: EstimateState, errors, rates, start_ns=0) -> list[int]:
    """Feed the criteria cycle by cycle; the cycles at which a push was detected."""
    hits = []
    for k, (error, rate) in enumerate(zip(errors, rates, strict=True)):
        if detector.update(error, rate, start_ns + k * 5_000_000, DT, estimate):
            hits.append(k)
    return hits


def test_criteria() -> None:
    assert dcm_error_m(np.array([0.3, 0.1]), np.array([0.0, -0.3])) == pytest.approx(0.5)
    omega = EstimatorConfig().lip_omega_per_s
    # A 100 N push on the 45 kg LIP: a = omega^2 (c - p) + F / m, the rate is F / (m omega).
    com, cop = np.array([0.02, 0.0]), np.array([0.0, 0.0])
    acceleration = omega**2 * (com - cop) + np.array([100.0 / 45.0, 0.0])
    rate = unexplained_dcm_rate_m_s(com, acceleration, cop, omega)
    assert rate == pytest.approx(100.0 / (45.0 * omega))
    # Following the LIP exactly, nothing is unexplained.
    assert unexplained_dcm_rate_m_s(com, omega**2 * (com - cop), cop, omega) == pytest.approx(0)


def test_detects_once_per_excursion_and_writes_the_estimate() -> None:
    detector, estimate = PushDetector(CONFIG), EstimateState()
    quiet, n = [0.0] * 200, 200
    errors = quiet + [0.04] * 100 + [0.01] * 100 + [0.05] * 10 + quiet[:50]
    hits = run(detector, estimate, errors, [0.0] * len(errors))
    assert hits == [n, n + 200]  # the second excursion after falling below half the threshold
    assert estimate.push_count == 2 and estimate.replan_requested
    assert estimate.push_last_size_m == 0.05
    assert estimate.push_last_time_ns == (n + 200) * 5_000_000


def test_rate_alone_detects_when_it_lasts_two_cycles() -> None:
    detector, estimate = PushDetector(CONFIG), EstimateState()
    # A one-cycle spike (a foot landing hard) is not a push; two cycles in a row are.
    rates = [0.05] * 150 + [0.25] + [0.05] * 10 + [0.25, 0.3, 0.3] + [0.0] * 10
    assert run(detector, estimate, [0.001] * len(rates), rates) == [162]
    assert estimate.push_last_size_m == 0.001 and estimate.push_count == 1


def test_warmup_and_refractory_hold_detections_back() -> None:
    detector, estimate = PushDetector(CONFIG), EstimateState()
    # Above the threshold from the start: detected when the warm-up (100 cycles) is over.
    assert run(detector, estimate, [0.1] * 120, [0.0] * 120) == [99]
    detector.reset()
    estimate = EstimateState()
    # Re-armed at once, but a second jump within 0.3 s waits for the refractory time.
    errors = [0.0] * 100 + [0.1] + [0.0] * 5 + [0.1] * 100
    assert run(detector, estimate, errors, [0.0] * len(errors)) == [100, 160]


def test_nan_criteria_never_detect() -> None:
    detector, estimate = PushDetector(CONFIG), EstimateState()
    values = [math.nan] * 200
    assert run(detector, estimate, values, values) == []
    assert estimate.push_count == 0 and not estimate.replan_requested


def test_config_validation_names_the_field() -> None:
    with pytest.raises(EstimatorConfigError, match=r"PushConfig.rearm_fraction"):
        PushConfig(rearm_fraction=1.0)
    with pytest.raises(EstimatorConfigError, match=r"PushConfig.dcm_error_threshold_m"):
        PushConfig(dcm_error_threshold_m=0.0)
    with pytest.raises(EstimatorConfigError, match=r"EstimatorConfig.lip_com_height_m"):
        EstimatorConfig(lip_com_height_m=math.inf)


def test_without_the_dcm_criteria_only_the_force_detects() -> None:
    """Walking: DCM errors and rates far past their thresholds detect nothing; a force above
    its threshold for the confirm cycles still does."""
    config = PushConfig(dcm_criteria=False, refractory_s=0.3, warmup_s=0.5)
    detector, estimate = PushDetector(config), EstimateState()
    for k in range(200):
        assert not detector.update(0.2, 2.0, k * 5_000_000, DT, estimate, 0.0)
    hits = []
    for k in range(200, 220):
        if detector.update(0.2, 2.0, k * 5_000_000, DT, estimate, 100.0):
            hits.append(k)
    assert hits == [200 + config.external_force_confirm_cycles - 1]
    assert estimate.push_count == 1
