"""``strider bench cycle --json``: one JSON object with the cycle's figures and their units."""

from __future__ import annotations

import json

import pytest

from tools import cli


@pytest.mark.slow
def test_bench_cycle_reports_compute_time_and_allocation_growth(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code = cli.main(["bench", "cycle", "--cycles", "100", "--allocation-cycles", "10", "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    figures = json.loads(captured.out)
    for key in (
        "compute_median_us",
        "compute_p99_us",
        "baseline_median_us",
        "ratio_to_baseline",
        "firmware_blocks_growth_n_cycles",
        "firmware_blocks_growth_10n_cycles",
        "allocated_blocks_growth_10n_cycles",
        "gc_collections_in_loop",
    ):
        assert isinstance(figures[key], int | float), key
    assert figures["compute_median_us"] > 0 and figures["baseline_median_us"] > 0
    assert figures["final_state"] == "OFF"
    stages = figures["stages"]
    for name in ("bus_read", "sensors", "estimate", "control", "safety", "bus_write"):
        assert stages[name]["median_us"] > 0 and stages[name]["cycles_run"] == 100, name
    assert 0 < stages["plan"]["cycles_run"] < 100  # the 10 Hz slot
    assert "compute median" in captured.err and "firmware blocks growth" in captured.err
    assert "per stage, median us: bus_read" in captured.err
