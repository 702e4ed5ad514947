"""``--config FILE``: TOML overrides of the walk's configuration (sim walk, table1, sweep)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import tools.sim_walk.run as walk_run
from firmware_py.lipsim.config import Timing
from tools import cli
from tools.errors import CliError
from tools.sim_walk.config import (
    LANDING_CLEARANCE_M,
    PRESS_SPEED_M_S,
    SimWalkConfig,
    whole_stack_walking,
)
from tools.sim_walk.config_file import with_config_file
from tools.sim_walk.stages import WalkingStageFactory

OVERRIDES = """\
[walking]
retime_cop_fraction = 0.0
weights = [1, 10.0]

[walking.swing]
press_speed_m_s = 0.05

[sim.plant]
solver_iterations = 60
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "walk.toml"
    path.write_text(text)
    return path


def test_the_file_overrides_what_it_names_and_keeps_the_rest(tmp_path: Path) -> None:
    config = with_config_file(SimWalkConfig(), write(tmp_path, OVERRIDES))
    walking = config.walking
    assert walking.retime_cop_fraction == 0.0 and walking.weights == (1.0, 10.0)
    assert walking.swing.press_speed_m_s == 0.05
    assert walking.swing.landing_clearance_m == LANDING_CLEARANCE_M  # the whole stack's
    assert not walking.swing.measured_pelvis
    assert config.sim.plant.solver_iterations == 60
    assert config.walking.gait == SimWalkConfig().walking.gait


def test_no_file_is_no_change() -> None:
    config = SimWalkConfig(seed=4)
    assert with_config_file(config, None) is config


@pytest.mark.parametrize(("text", "message"), [
    ("[walking]\nretime_fraction = 0.0\n", "walking.retime_fraction: unknown key"),
    ("[walking]\nretime_cop_fraction = 'half'\n",
     "walking.retime_cop_fraction: expected a number"),
    ("[walking.swing]\npress_speed_m_s = true\n", "walking.swing.press_speed_m_s: expected a"),
    ("[walking]\nswing = 3\n", "walking.swing: expected a table"),
    ("[walking\n", "not valid TOML"),
    ("seed = 3\n", "seed: the command line sets it (--seed)"),
    ("[walking]\ntiming = 'fixed'\n", "walking.timing: the command line sets it (--timing)"),
    ("[walking.gait]\nstep_count = 3\n", "walking.gait.step_count: the command line sets it"),
    ("[sim.plant]\nrotor_momentum_correction = true\n", "(--rotors)"),
])
def test_bad_files_are_refused_naming_the_file_and_the_key(tmp_path: Path, text: str,
                                                          message: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(CliError, match=r"walk\.toml") as info:
        with_config_file(SimWalkConfig(), path)
    assert message in str(info.value)


def test_a_missing_file_is_refused(tmp_path: Path) -> None:
    with pytest.raises(CliError, match=r"nothing\.toml: cannot read"):
        with_config_file(SimWalkConfig(), tmp_path / "nothing.toml")


def test_the_stage_factory_keeps_the_swing_it_is_given() -> None:
    """The whole stack's swing settings are SimWalkConfig's default, not forced by the
    factory, so that a file can change them."""
    default = SimWalkConfig().walking
    assert (default.swing.landing_clearance_m, default.swing.press_speed_m_s) == (
        LANDING_CLEARANCE_M, PRESS_SPEED_M_S)
    assert not default.swing.measured_pelvis
    assert WalkingStageFactory(default, 0.05, capacity=8).walking == default
    slower = dataclasses.replace(default, swing=dataclasses.replace(default.swing,
                                                                    press_speed_m_s=0.05))
    assert WalkingStageFactory(slower, 0.05, capacity=8).walking.swing.press_speed_m_s == 0.05
    assert whole_stack_walking() == default


class StopError(Exception):
    pass


def test_sim_walk_applies_the_file_and_its_flags(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[SimWalkConfig] = []

    def fake_run(config: SimWalkConfig, **_: object) -> None:
        seen.append(config)
        raise StopError

    monkeypatch.setattr(walk_run, "run_sim_walk", fake_run)
    path = write(tmp_path, OVERRIDES)
    with pytest.raises(StopError):
        cli.main(["sim", "walk", "--config", str(path), "--timing", "fixed", "--seed", "2",
                  "--steps", "3", "--rotors", "corrected"])
    (config,) = seen
    assert config.walking.retime_cop_fraction == 0.0 and config.walking.timing is Timing.FIXED
    assert config.seed == 2 and config.walking.gait.step_count == 3
    assert config.sim.plant.rotor_momentum_correction


def test_a_bad_file_stops_sim_walk_with_a_message(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, "[walking]\nretime_fraction = 0.0\n")
    assert cli.main(["sim", "walk", "--config", str(path)]) != 0
    assert "walking.retime_fraction: unknown key" in capsys.readouterr().err


def test_table1_and_sweep_take_the_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import tools.sim_walk.sweep as sweep
    import tools.sim_walk.table1 as table1

    seen: list[SimWalkConfig] = []

    def fake(config: object, *_: object, **__: object) -> None:
        seen.append(config.walk)  # type: ignore[attr-defined]
        raise StopError

    monkeypatch.setattr(table1, "make_table1", fake)
    monkeypatch.setattr(sweep, "run_sweep", fake)
    path = write(tmp_path, OVERRIDES)
    for command in (["sim", "table1"], ["sim", "sweep"]):
        with pytest.raises(StopError):
            cli.main([*command, "--config", str(path)])
    assert [w.walking.retime_cop_fraction for w in seen] == [0.0, 0.0]


@pytest.mark.parametrize("path", sorted((Path(__file__).parents[2] / "experiments").glob("*.toml")),
                         ids=lambda p: p.name)
def test_the_shipped_experiment_files_load(path: Path) -> None:
    config = with_config_file(SimWalkConfig(), path)
    assert config != SimWalkConfig()  # each changes something


def test_a_file_reaches_the_walking_controller_end_to_end(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A longer settle in double support delays the first touchdown by as much."""
    import json

    def first_touchdown(*extra: str) -> float:
        assert cli.main(["sim", "walk", "--steps", "1", "--json", *extra]) == 0
        summary = json.loads(capsys.readouterr().out)
        assert summary["survived"]
        return summary["touchdown_times_s"][0]

    path = write(tmp_path, f"[walking]\nsettle_s = {SimWalkConfig().walking.settle_s + 0.2}\n")
    delay = first_touchdown("--config", str(path)) - first_touchdown()
    # The touchdown is the F/T's contact after the press: a few cycles either way.
    assert delay == pytest.approx(0.2, abs=0.025)


@pytest.mark.parametrize("on", [False, True])
def test_the_motors_speed_torque_line_is_switched_from_the_file(tmp_path: Path, on: bool) -> None:
    """``[sim.device] speed_torque_limit`` reaches every emulated motor and the summary (the
    walk's default has it on)."""
    assert SimWalkConfig().sim.device.speed_torque_limit
    path = write(tmp_path, f"[sim.device]\nspeed_torque_limit = {str(on).lower()}\n")
    config = dataclasses.replace(with_config_file(SimWalkConfig(), str(path)), telemetry=False,
                                 walking=dataclasses.replace(
                                     SimWalkConfig().walking,
                                     gait=dataclasses.replace(SimWalkConfig().walking.gait,
                                                              step_count=1)))
    limited: list[bool] = []

    def look(glue, cycle: int) -> None:
        if not limited:
            limited.extend(d.motor.speed_limited
                           for chain in glue.sim.chains.values() for d in chain.devices)

    result = walk_run.run_sim_walk(config, on_cycle=look).result
    assert len(limited) == 20 and all(x == on for x in limited)
    assert result.motor_speed_torque_limit == on
    assert ("keep to their speed-torque line" in result.text()) == on
