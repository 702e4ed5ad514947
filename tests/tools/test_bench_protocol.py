"""``strider bench protocol``: runs, prints one JSON object with the documented keys."""

from __future__ import annotations

import json

import pytest

from tools import cli

NUMBER_KEYS = (
    "cycle_median_us",
    "cycle_p99_us",
    "allocated_blocks_growth_1000",
    "allocated_blocks_growth_10000",
    "baseline_cycle_median_us",
    "baseline_cycle_p99_us",
    "speedup_vs_baseline",
    "generic_api_cycle_median_us",
)


def test_bench_protocol_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["bench", "protocol", "--json", "--cycles", "30"]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    for key in NUMBER_KEYS:
        value = result[key]
        assert isinstance(value, int | float) and not isinstance(value, bool), key
    assert isinstance(result["allocated_blocks_growth_1000"], int)
    assert isinstance(result["allocated_blocks_growth_10000"], int)
    assert (result["motors"], result["chains"], result["motors_ok"]) == (20, 3, 20)
    assert result["cycles"] == 30 and result["baseline_cycles"] == 10
    assert result["stuffing_bytes_per_cycle"] == 2
    assert isinstance(result["baseline_name"], str) and isinstance(result["within_goal"], bool)
    assert "hot path" in captured.err  # human text goes to stderr with --json


def test_bench_protocol_human_output(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["bench", "protocol", "--cycles", "5"]) == 0
    out = capsys.readouterr().out
    assert "median" in out and "allocated blocks growth" in out


def test_bench_protocol_rejects_bad_cycles(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["bench", "protocol", "--cycles", "0"]) == 2
    assert "--cycles" in capsys.readouterr().err
