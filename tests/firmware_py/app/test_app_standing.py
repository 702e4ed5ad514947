"""The standing must-show: ``strider run --sim --duration 10`` through the whole stack
(Protocol 2.0 over the in-process RS-485 wires, CAN sensors, the 200 Hz runtime) keeps the
robot standing; the ankle F/T vertical forces carry the supported weight within 2 % and the CoP
from the F/T readings is the plant's contact CoP within 5 mm."""

from __future__ import annotations

import numpy as np
import pytest
from lockstep import GRAVITY, Capture, config, ft_cop_in_world

from protocol.telemetry.codes import CommandMode, RuntimeState
from tools.run_sim import LockstepRun

DURATION_S = 10.0
SETTLE_CYCLES = 100  # 0.5 s after torque on


@pytest.mark.slow
def test_ten_seconds_standing_weight_on_the_sensors_cop_where_the_plant_has_it() -> None:
    capture = Capture()
    with LockstepRun(config(DURATION_S), seed=0) as run:
        capture.attach(run)
        summary = run.run()
        sim = run.sim
        supported_kg = sim.plant.body.total_mass_kg - sum(
            sim.description.link(f.link).mass_kg for f in sim.description.feet
        )
        torque_after = [d.torque_on for d in sim.devices.values()]
    records = capture.decoded()
    stand = np.flatnonzero(records["runtime_state"] == RuntimeState.STAND)
    assert stand.size >= DURATION_S * 200 - 20
    assert summary.final_state == "OFF" and not summary.fault and summary.exceptions == 0
    assert summary.bus_errors == 0 and summary.bus_timeouts == 0
    steady = stand[SETTLE_CYCLES:]
    heights = np.array(capture.height_m)[steady]
    assert np.ptp(heights) < 0.002, np.ptp(heights)  # steady, no fall
    assert heights.min() > 0.7
    assert np.all(records["command_mode"][steady] == CommandMode.CURRENT)
    vertical = records["ft_left_force_n"][steady, 2] + records["ft_right_force_n"][steady, 2]
    weight = supported_kg * GRAVITY
    assert np.all(np.abs(vertical - weight) < 0.02 * weight), (
        vertical.min(),
        vertical.max(),
        weight,
    )
    errors = []
    for k in steady:
        contact = capture.contact_cop_m[k]
        assert contact is not None
        errors.append(
            np.linalg.norm((ft_cop_in_world(records[k], capture.sensor_poses[k]) - contact)[:2])
        )
    estimated = [
        np.linalg.norm(records["cop_measured_in_world_m"][k] - capture.contact_cop_m[k][:2])
        for k in steady
    ]
    print(
        f"CoP error from the F/T readings: median {np.median(errors) * 1e3:.2f} mm, max "
        f"{max(errors) * 1e3:.2f} mm; the estimator's CoP: max {max(estimated) * 1e3:.2f} mm"
    )
    assert max(errors) < 0.005
    assert max(estimated) < 0.005
    # the stop at the end: damping, then torque off on every motor
    assert not any(torque_after)
    modes = records["command_mode"][stand[-1] + 1 :]
    assert modes[0] == CommandMode.DAMP and modes[-1] == CommandMode.TORQUE_OFF
