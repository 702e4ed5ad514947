"""``strider bench plant``: runs, prints one JSON object with the documented keys; the robot
stands on its own feet under the bench's bus master."""

from __future__ import annotations

import json

import pytest

from tools import cli

SHARES = ("physics_share", "devices_share", "can_share", "other_share")
NUMBERS = (
    "realtime_factor",
    "realtime_factor_with_host",
    "wall_s",
    "sim_s",
    "simulator_wall_s",
    "plant_only_realtime_factor",
    "realtime_factor_ratio_to_plant_only",
    "physics_us_per_step",
    "devices_us_per_step",
    "can_us_per_step",
    *SHARES,
)


def test_bench_plant_json(capfd: pytest.CaptureFixture[str]) -> None:
    """capfd: the JSON object must be all of file descriptor 1 (PyBullet prints there)."""
    argv = ["bench", "plant", "--json", "--duration", "0.5", "--baseline-steps", "200"]
    assert cli.main(argv) == 0
    captured = capfd.readouterr()
    result = json.loads(captured.out)
    for key in NUMBERS:
        assert isinstance(result[key], float) and result[key] > -1e-3, key
    assert sum(result[key] for key in SHARES) == pytest.approx(1.0)
    assert result["sim_s"] == pytest.approx(0.5) and result["cycles"] == 100
    assert result["motors"] == 20 and result["fresh_replies_fraction"] == 1.0
    assert result["can_frames_received"] == 100 * 5 * 7 // 2
    assert result["fell"] is False and isinstance(result["meets_goal"], bool)
    assert "real-time factor" in captured.err


def test_bench_plant_refuses_a_bad_duration(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["bench", "plant", "--duration", "0"]) != 0
    assert "--duration" in capsys.readouterr().err
