"""``strider bench walk``: the walk it measures (the figures themselves are benchmarks)."""

from __future__ import annotations

import pytest

import tools.benchmarks.walk as bench
from tools import cli
from tools.sim_walk.config import SimWalkConfig


def _stub_walks(monkeypatch: pytest.MonkeyPatch) -> list[SimWalkConfig]:
    """Replace the walk by its configuration's record (bench_walk then fails on the result)."""
    seen: list[SimWalkConfig] = []

    def fake_run(config: SimWalkConfig, on_cycle: object = None) -> None:
        seen.append(config)
        raise RuntimeError("stub")

    monkeypatch.setattr(bench, "run_sim_walk", fake_run)
    return seen


@pytest.mark.parametrize(("rotors", "corrected"), [("lumped", False), ("corrected", True)])
def test_the_rotors_flag_reaches_the_plant(monkeypatch: pytest.MonkeyPatch, rotors: str,
                                           corrected: bool) -> None:
    seen = _stub_walks(monkeypatch)
    with pytest.raises(RuntimeError, match="stub"):
        bench.bench_walk(1.0, 2, "fixed", 3, rotors)
    (config,) = seen
    assert config.sim.plant.rotor_momentum_correction is corrected
    assert config.seed == 3 and config.stop_after_s == 1.0 and not config.telemetry


def test_an_unknown_rotors_name_is_refused() -> None:
    with pytest.raises(ValueError, match="rotors 'geared'"):
        bench.bench_walk(1.0, 2, rotors="geared")


def test_the_command_line_takes_rotors(monkeypatch: pytest.MonkeyPatch) -> None:
    seen = _stub_walks(monkeypatch)
    with pytest.raises(RuntimeError, match="stub"):
        cli.main(["bench", "walk", "--rotors", "corrected", "--duration", "1"])
    assert seen[0].sim.plant.rotor_momentum_correction
