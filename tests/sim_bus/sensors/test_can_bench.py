"""``strider bench can``: the figures are there, named with units, and the load is right."""

from __future__ import annotations

import json

import pytest

from firmware_py.sensors import CanSensorReader, parse_bus_spec
from sim_bus.sensors.bench import Feeder, bench_can
from tools import cli


def _open(spec: str) -> CanSensorReader:
    return CanSensorReader.open(parse_bus_spec(spec))


def test_bench_figures_with_slcan() -> None:
    figures = bench_can(_open, 500.0, 500.0, cycles=20, allocation_cycles=20)
    assert figures["bus_load_percent_worst_case"] == pytest.approx(47.25)
    assert figures["frames_per_second"] == 3500.0
    assert figures["frames_per_drain"] == pytest.approx(17.5)
    for key in ("encode_us_per_cycle", "decode_us_per_cycle", "drain_slcan_median_us"):
        assert figures[key] > 0.0
    assert figures["slcan_empty_poll_us_timeout_0"] > 0.0


def test_feeder_sends_at_the_sensor_rates() -> None:
    sent: list[int] = []
    feeder = Feeder(lambda message: sent.append(message.arbitration_id), 500.0, 200.0)
    for cycle in range(4):
        feeder.cycle(cycle)
    assert sent.count(0x100) == 10 and sent.count(0x110) == 4


def test_command_prints_one_json_object(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["bench", "can", "--json", "--cycles", "10", "--allocation-cycles", "10", "--no-slcan"]
    assert cli.main([*argv, "--ft-rate-hz", "250"]) == 0
    out = capsys.readouterr()
    figures = json.loads(out.out)
    assert figures["bus_load_percent_worst_case"] == pytest.approx(33.75)
    assert figures["bus_load_under_50_percent"] is True
    assert "drain_slcan_median_us" not in figures
    assert "bus load" in out.err


def test_command_refuses_bad_rates(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["bench", "can", "--imu-rate-hz", "0", "--no-slcan"]) == 2
    assert "--imu-rate-hz" in capsys.readouterr().err
