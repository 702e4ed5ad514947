"""``strider bench record`` runs both modes and reports its figures as one JSON object."""

from __future__ import annotations

import json

import pytest

from tools import cli

KEYS = {"mode", "records_published", "records_written", "records_lost", "dropped",
        "missing_cycles", "publisher_errors", "ring_dropped", "telemetry_minutes",
        "file_size_bytes", "file_mb_per_minute", "elapsed_s", "recorder_records_per_s",
        "realtime_factor", "record_size_bytes"}  # fmt: skip


@pytest.mark.parametrize("flags", [[], ["--fast"]])
def test_bench_record_json(flags: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    rc = cli.main(["bench", "record", "--minutes", "0.02", "--json", *flags])  # 240 records
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert set(result) == KEYS
    assert result["mode"] == ("fast" if flags else "paced")
    assert result["records_published"] == 240
    assert result["records_written"] + result["records_lost"] == 240
    assert rc == (0 if result["records_lost"] == 0 else 1)
    assert result["file_size_bytes"] > 0 and result["telemetry_minutes"] == pytest.approx(
        0.02, rel=0.01
    )
    assert "MB per minute of 200 Hz telemetry" in captured.err
