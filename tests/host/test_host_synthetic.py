"""The synthetic walk: deterministic, footholds every 0.15 m, a consistent DCM, faults shown."""

from __future__ import annotations

import math

import numpy as np
from host_fakes import walk_records

from host.synthetic import GRAVITY_M_S2, SyntheticWalk, SyntheticWalkConfig
from protocol.telemetry import SupportPhase, TelemetrySchema, check, decode


def rows(records: list[bytes]) -> np.ndarray:
    return np.frombuffer(b"".join(records), dtype=TelemetrySchema().dtype)


def test_records_are_valid_and_deterministic() -> None:
    first, again = walk_records(300), walk_records(300)
    assert first == again
    for data in first:
        check(TelemetrySchema(), data)
    assert SyntheticWalk(SyntheticWalkConfig(seed=1)).record(7) != first[7]
    assert walk_records(5, start=100) == first[100:105]


def test_footholds_steps_and_support_phases() -> None:
    config = SyntheticWalkConfig()
    r = rows(walk_records(1200, config))  # 6 s = 8 steps of 0.75 s
    assert list(np.unique(r["plan_step_index"])) == list(range(8))
    changes = np.flatnonzero(np.diff(r["plan_step_index"].astype(int))) + 1
    assert np.allclose(np.diff(r["time_ns"][changes]) * 1e-9, config.step_s)
    footholds = np.unique(r["next_foothold_in_world_m"], axis=0)
    assert np.allclose(np.diff(footholds[:, 0]), config.step_length_m)
    assert set(np.abs(footholds[:, 1]).round(6)) == {config.step_width_m / 2}
    double = r["plan_support_phase"] == SupportPhase.DOUBLE
    assert math.isclose(double.mean(), config.double_support_s / config.step_s, abs_tol=1e-3)
    assert np.all(r["plan_remaining_step_time_s"][double] == 0.0)


def test_the_dcm_follows_from_the_com_without_a_push() -> None:
    config = SyntheticWalkConfig(push_time_s=None)
    r = rows(walk_records(400, config))
    omega = math.sqrt(GRAVITY_M_S2 / config.com_height_m)
    com = r["com_position_in_world_m"][:, :2]
    assert np.allclose(r["dcm_in_world_m"], com + r["com_velocity_in_world_m_s"][:, :2] / omega)
    assert np.all(r["push_count"] == 0)


def test_push_missing_and_hot_joints_show_in_the_records() -> None:
    walk = SyntheticWalk(SyntheticWalkConfig(missing_joints=(15,), hot_joints=(3,)))
    before, after = decode(walk.schema, walk.record(399)), decode(walk.schema, walk.record(400))
    assert before["push_count"] == 0 and after["push_count"] == 1
    assert after["push_last_time_ns"] == 2_000_000_000
    assert list(np.flatnonzero(after["joint_missing"])) == [15]
    assert after["joint_temperature_degc"][3] == 85.0 and after["joint_error_flags"][3] == 0x04
