"""Real-time settings report, the clock bench on fake time, and ``strider bench clock``."""

from __future__ import annotations

import json
import os

import pytest

from firmware_py.runtime.clock import ClockError, SimClock
from firmware_py.runtime.clock_bench import bench_clock
from firmware_py.runtime.realtime import RealtimeConfig, RealtimeReport, configure_realtime
from firmware_py.runtime.wall_clock import WallClock
from tools import cli


def test_nothing_requested_says_so() -> None:
    report = configure_realtime(RealtimeConfig())
    assert report == RealtimeReport((), ())
    assert report.message == "real-time: no real-time settings requested"


def test_refusals_make_one_clear_message(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object) -> None:
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    monkeypatch.setattr(os, "sched_setaffinity", lambda pid, cpus: None)
    report = configure_realtime(RealtimeConfig(fifo_priority=80, cpus=(0,)))
    assert report.applied == ("CPU affinity [0]",)
    assert report.refused == ("SCHED_FIFO 80 (Operation not permitted)",)
    assert report.message == (
        "real-time: CPU affinity [0] applied; "
        "running without SCHED_FIFO 80 (Operation not permitted)"
    )
    assert "\n" not in report.message


class Ticking:
    """Fake monotonic time: every read is 0.01 ms later; a sleep jumps to its deadline."""

    def __init__(self) -> None:
        self.now = 0

    def time_ns(self) -> int:
        self.now += 10_000
        return self.now

    def sleep_until(self, deadline_ns: int) -> None:
        self.now = max(self.now, deadline_ns)


def test_bench_on_fake_time_reports_its_figures() -> None:
    fake = Ticking()
    clock = WallClock(5_000_000, 300_000, time_ns=fake.time_ns, sleep_until_ns=fake.sleep_until)
    result = bench_clock(clock, 50)
    assert result.cycles == 50 and result.period_ms == 5.0
    assert result.overruns == 0 and result.skipped_cycles == 0
    assert 0.0 <= result.period_error_p50_us <= result.period_error_max_us
    assert set(result.as_dict()) >= {"period_error_p99_us", "lateness_max_us", "overruns"}
    sim = bench_clock(SimClock(), 10)
    assert sim.period_error_max_us == 0.0 and sim.lateness_max_us == 0.0
    with pytest.raises(ClockError, match="cycles"):
        bench_clock(SimClock(), 1)


def test_bench_clock_command_prints_one_json_object(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["bench", "clock", "--json", "--duration", "0.05"]) == 0
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["cycles"] == 10 and out["period_ms"] == 5.0
    for key in ("period_error_p50_us", "period_error_p99_us", "period_error_max_us", "overruns"):
        assert isinstance(out[key], (int, float))
    assert "real-time" in captured.err


def test_bench_clock_command_refuses_a_too_short_run() -> None:
    assert cli.main(["bench", "clock", "--duration", "0.001"]) == 2
