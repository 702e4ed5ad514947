"""``strider lip walk``, ``strider lip table1`` and ``strider lip sweep``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tools import cli

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run_json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict[str, object]:
    assert cli.main(argv) == 0
    captured = capsys.readouterr()
    assert captured.err  # the human summary goes to stderr with --json
    return json.loads(captured.out)


def test_walk_json_summary_and_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "walk.png"
    out = run_json(capsys, ["lip", "walk", "--timing", "optimized", "--push", "100@s3:0.5:x",
                            "--json", "--plot", str(png)])
    assert out["steps_taken"] == 11 and out["fell"] is False
    assert isinstance(out["rms_cop_error_m"], float) and out["rms_cop_error_m"] > 0.0
    durations = out["step_durations_s"]
    assert isinstance(durations, list) and len(durations) == 11
    assert durations[2] < 0.6 - 0.05  # the pushed step is shorter
    assert out["pushes"] == ["100@s3:0.5:0/0.1"]
    assert out["push_onset_times_s"] == pytest.approx([2.4])
    assert png.read_bytes()[:8] == PNG_MAGIC


def test_walk_human_output_and_fall(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["lip", "walk", "--timing", "fixed", "--push", "300@s3:0.5:x",
                     "--steps", "6"]) == 0
    out = capsys.readouterr().out
    assert "fell: yes" in out and "RMS CoP error" in out and "6 steps planned" in out


def test_walk_is_deterministic_with_the_seed(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["lip", "walk", "--dcm-noise", "0.001", "--seed", "5", "--json", "--steps", "4"]
    first, second = run_json(capsys, argv), run_json(capsys, argv)
    assert first == second


def test_double_support_flag(capsys: pytest.CaptureFixture[str]) -> None:
    with_ds = run_json(capsys, ["lip", "walk", "--json", "--steps", "3"])
    without = run_json(capsys, ["lip", "walk", "--json", "--steps", "3", "--double-support", "0"])
    assert with_ds["touchdown_times_s"] == pytest.approx([1.2, 1.95, 2.7])
    assert without["touchdown_times_s"] == pytest.approx([1.2, 1.8, 2.4])


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["lip", "walk", "--push", "100@s3:2:x"], "phase '2'"),
        (["lip", "walk", "--push", "100@s12:0.5"], "past the last step"),
        (["lip", "walk", "--steps", "0"], "--steps"),
        (["lip", "table1", "--phase", "1.5"], "--phase"),
        (["lip", "sweep", "--directions", "0"], "--directions"),
        (["lip", "walk", "--double-support", "-1"], "--double-support"),
    ],
)
def test_bad_flags_are_named(capsys: pytest.CaptureFixture[str], argv: list[str],
                             message: str) -> None:
    assert cli.main(argv) == 2
    assert message in capsys.readouterr().err


def test_table1_json(capsys: pytest.CaptureFixture[str]) -> None:
    out = run_json(capsys, ["lip", "table1", "--tolerance", "20", "--json"])
    assert out["push_phase"] == 0.7 and out["push_step"] == 3
    assert out["fixed_at_fixed_fall_fell"] is True
    assert out["fixed_at_fixed_fall_rms_cop_error_m"] is None
    assert out["optimized_analytic_at_fixed_fall_fell"] is False
    assert out["optimized_analytic_push_100n_rms_cop_error_m"] < out[
        "fixed_push_100n_rms_cop_error_m"]
    assert out["fixed_fall_force_n"] > 100.0


def test_sweep_json_and_heat_maps(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "sweep.png"
    out = run_json(capsys, ["lip", "sweep", "--directions", "1", "--phases", "1",
                            "--tolerance", "40", "--processes", "1", "--json",
                            "--plot", str(png)])
    assert out["directions_deg"] == [0.0] and out["phases"] == [0.5]
    fixed, opt, oracle = (out[f"{m}_max_impulse_ns"][0][0]
                          for m in ("fixed", "optimized", "oracle"))
    assert 0.0 < fixed <= opt + 4.0 and opt <= oracle + 4.0
    assert out["optimized_over_fixed_sagittal_mean"] == pytest.approx(opt / fixed)
    assert isinstance(out["optimized_over_oracle_goal_met"], bool)
    for method in ("fixed", "optimized"):
        site = out[f"{method}_fall_site"][0][0]  # the walkers fall at the bracket's top
        assert site[0] in "SDR" and site[1:].isdigit()
    assert png.read_bytes()[:8] == PNG_MAGIC
