"""The direct harness: the standing controller holds the robot 5 s on the bricks."""

from __future__ import annotations

import numpy as np

from tools.harness.direct import HarnessConfig, run_standing


def test_standing_controller_holds_the_robot_five_seconds_on_the_bricks() -> None:
    record, plant = run_standing(HarnessConfig(seed=3), 5.0)
    try:
        base = record["base_m"]
        assert record.count == 1000
        settled = base[100:]  # after 0.5 s
        assert np.ptp(settled, axis=0).max() < 2e-3  # steady: under 2 mm of motion
        assert np.max(np.abs(base[-1, 0:2] - base[0, 0:2])) < 5e-3
        assert record["tilt_rad"].max() < np.radians(1.0)
        forces = record["force_right_n"][100:] + record["force_left_n"][100:]
        weight_on_sensors = (plant.body.total_mass_kg - 0.6) * 9.81
        assert np.all(np.abs(forces - weight_on_sensors) < 0.05 * weight_on_sensors)
        assert plant.foot_in_contact("right") and plant.foot_in_contact("left")
        assert not [c for c in plant.contacts() if c.link not in ("right_foot", "left_foot")]
    finally:
        plant.close()
