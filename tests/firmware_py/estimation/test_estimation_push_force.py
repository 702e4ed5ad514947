"""The push detector's external-force criterion: confirmation, hysteresis, refractory time,
its own re-arming, the push's DCM size."""

from __future__ import annotations

import math

import pytest

from firmware_py.estimation.config import EstimatorConfig, PushConfig
from firmware_py.estimation.push import PushDetector
from firmware_py.runtime.state import EstimateState

DT = 0.005
MASS = 45.0
OMEGA = EstimatorConfig().lip_omega_per_s
DCM_PER_IMPULSE = 1.0 / (MASS * OMEGA)
CONFIG = PushConfig()  # 35 N for 4 cycles, re-armed below 17.5 N, 0.3 s refractory
WARMUP = [0.0] * 120  # past the 0.5 s warm-up


def run(
    detector: PushDetector,
    estimate: EstimateState,
    forces: list[float],
    errors: list[float] | None = None,
) -> list[int]:
    """Feed the force (and DCM errors, default 0) cycle by cycle; the cycles that detected."""
    errors = errors if errors is not None else [0.0] * len(forces)
    hits = []
    for k, (force, error) in enumerate(zip(forces, errors, strict=True)):
        if detector.update(error, 0.0, k * 5_000_000, DT, estimate, force):
            hits.append(k)
    return hits


def fresh(config: PushConfig = CONFIG) -> tuple[PushDetector, EstimateState]:
    return PushDetector(config, dcm_per_impulse_m_per_n_s=DCM_PER_IMPULSE), EstimateState()


def test_the_force_must_last_the_confirmation_cycles() -> None:
    detector, estimate = fresh()
    n = len(WARMUP)
    # Three cycles above 35 N are not a push (an impact); four in a row are, at the fourth.
    forces = WARMUP + [50.0] * 3 + [0.0] * 100 + [50.0] * 6 + [0.0] * 10
    assert run(detector, estimate, forces) == [n + 103 + 3]
    assert estimate.push_count == 1 and estimate.replan_requested
    assert estimate.push_last_time_ns == (n + 106) * 5_000_000
    assert detector.force_streak == 0


def test_hysteresis_one_count_per_force_excursion() -> None:
    detector, estimate = fresh()
    n = len(WARMUP)
    # Detected; it stays above the re-arm level (17.5 N) and rises again well after the
    # refractory time: the same excursion, no second count. Below 17.5 N once: re-armed.
    forces = WARMUP + [60.0] * 10 + [20.0] * 100 + [60.0] * 10 + [10.0] + [60.0] * 10
    assert run(detector, estimate, forces) == [n + 3, n + 121 + 3]
    assert estimate.push_count == 2


def test_a_second_push_within_the_refractory_time_waits_for_it() -> None:
    detector, estimate = fresh()
    n = len(WARMUP)
    forces = WARMUP + [60.0] * 10 + [0.0] * 10 + [60.0] * 100
    assert run(detector, estimate, forces) == [n + 3, n + 3 + 60]


def test_the_force_re_arms_alone_while_the_dcm_stays_away() -> None:
    """A DCM error stuck above its threshold (walking off the plan) counts once and would
    keep every criterion disarmed; pushes are still detected by their force, and the stuck
    error does not count again."""
    detector, estimate = fresh()
    n = len(WARMUP)
    forces = WARMUP + [0.0] * 100 + [60.0] * 10 + [0.0] * 100 + [60.0] * 10 + [0.0] * 100
    errors = WARMUP + [0.05] * (len(forces) - n)
    assert run(detector, estimate, forces, errors) == [n, n + 103, n + 213]
    assert not detector.armed  # the DCM criteria are still waiting for the error to fall


def test_the_push_size_is_its_impulse_over_m_omega() -> None:
    """60 N for 20 cycles: at the detection the size is the impulse so far; it grows with
    the excursion to F T / (m omega) = 34 mm and stays there; a DCM error larger than the
    impulse's share is the size instead."""
    detector, estimate = fresh()
    run(detector, estimate, WARMUP + [60.0] * 4)
    assert estimate.push_last_size_m == pytest.approx(60.0 * 4 * DT * DCM_PER_IMPULSE)
    run(detector, estimate, [60.0] * 16 + [0.0] * 50 + [30.0] * 10)
    assert estimate.push_last_size_m == pytest.approx(60.0 * 0.1 * DCM_PER_IMPULSE)
    assert estimate.push_last_size_m == pytest.approx(0.0343, abs=0.0005)
    detector, estimate = fresh()
    run(detector, estimate, WARMUP + [60.0] * 4, WARMUP + [0.02] * 4)
    assert estimate.push_last_size_m == 0.02
    # Without the conversion factor every push is sized by its DCM error alone.
    detector, estimate = PushDetector(CONFIG), EstimateState()
    run(detector, estimate, WARMUP + [60.0] * 20, WARMUP + [0.004] * 20)
    assert estimate.push_last_size_m == 0.004


def test_disabled_or_nan_the_force_never_detects() -> None:
    detector, estimate = fresh(PushConfig(external_force_enabled=False))
    assert run(detector, estimate, WARMUP + [500.0] * 100) == []
    # The DCM criteria still work, and the force does not hold their re-arming back.
    forces, errors = WARMUP + [500.0] * 100, WARMUP + [0.05] * 10 + [0.0] * 80 + [0.05] * 10
    assert run(detector, estimate, forces, errors) == [120, 210]
    detector, estimate = fresh()
    assert run(detector, estimate, WARMUP + [math.nan] * 100) == []
    assert estimate.push_count == 0 and not estimate.replan_requested


def test_the_force_counts_only_after_the_contact_hold_off() -> None:
    """A touchdown or lift-off (``contact_event``) holds the force's count at zero for
    20 ms: a landing's 4-cycle disagreement is no push, a push is detected 4 cycles after the
    hold-off (or after its own start, whichever is later)."""
    detector, estimate = fresh()
    n = len(WARMUP)
    forces = WARMUP + [0.0] * 10 + [150.0] * 5 + [0.0] * 100 + [60.0] * 20 + [0.0] * 10
    events = [False] * len(forces)
    events[n + 10] = True  # the landing's first cycle
    events[n + 115 + 2] = True  # a touchdown during the push
    hits = []
    for k, (force, event) in enumerate(zip(forces, events, strict=True)):
        if detector.update(0.0, 0.0, k * 5_000_000, DT, estimate, force, event):
            hits.append(k)
    # The hold-off: 4 cycles after the event (20 ms), then 4 more to confirm.
    assert hits == [n + 117 + 4 + 3]
    detector, estimate = fresh(PushConfig(external_force_contact_holdoff_s=0.0))
    hits = [k for k, (force, event) in enumerate(zip(forces, events, strict=True))
            if detector.update(0.0, 0.0, k * 5_000_000, DT, estimate, force, event)]  # fmt: skip
    assert hits == [n + 13, n + 118]
