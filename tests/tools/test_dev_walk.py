"""``strider dev walk``: the whole-body controller on the plant through the direct harness."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tools import cli

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run_json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict[str, object]:
    assert cli.main(argv) == 0
    captured = capsys.readouterr()
    assert "whole-body walk" in captured.err  # the human summary goes to stderr with --json
    return json.loads(captured.out)


def test_two_steps_json_with_units_and_a_plot(capsys: pytest.CaptureFixture[str],
                                             tmp_path: Path) -> None:
    png = tmp_path / "walk.png"
    out = run_json(capsys, ["dev", "walk", "--steps", "2", "--timing", "fixed", "--json",
                            "--plot", str(png)])
    assert out["steps_planned"] == 2 and out["steps_taken"] == 2 and out["fell"] is False
    assert len(out["landing_errors_m"]) == 2 and out["max_landing_error_m"] < 0.02
    assert all(0.55 < d < 0.7 for d in out["step_durations_s"])
    assert out["rms_cop_error_m"] > 0.0 and "measured" in out["rms_cop_error_definition"]
    assert out["controller_median_us"] > 0.0 and out["plant_steps_per_s"] > 0.0
    assert out["pushes"] == [] and out["solves"] == 0
    assert png.read_bytes()[:8] == PNG_MAGIC


def test_human_output(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["dev", "walk", "--steps", "1", "--timing", "fixed"]) == 0
    out = capsys.readouterr().out
    assert "steps taken: 1" in out and "fell: no" in out and "RMS CoP error" in out
    assert "controller compute per cycle" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["dev", "walk", "--steps", "0"], "--steps"),
        (["dev", "walk", "--steps", "4", "--push", "100@s5:0.5"], "past the last step"),
        (["dev", "walk", "--push", "100@s3:1.5"], "phase '1.5'"),
    ],
)
def test_bad_arguments_are_named(capsys: pytest.CaptureFixture[str], argv: list[str],
                                 message: str) -> None:
    assert cli.main(argv) == 2
    assert message in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("timing", ["fixed", "optimized"])
def test_eleven_steps_on_the_bricks(capsys: pytest.CaptureFixture[str], timing: str) -> None:
    out = run_json(capsys, ["dev", "walk", "--timing", timing, "--seed", "1", "--json"])
    assert out["fell"] is False and out["steps_taken"] == 11
    assert out["max_landing_error_m"] < 0.02  # every sole centre on its brick within 2 cm
    durations = out["step_durations_s"]
    assert all(0.35 <= d <= 1.0 + 0.07 for d in durations)
    if timing == "fixed":
        # Nominal, up to the contact: early within the 30 ms window, late within 60 ms.
        assert all(0.6 - 0.03 - 1e-6 <= d <= 0.6 + 0.06 + 1e-6 for d in durations)


@pytest.mark.slow
def test_optimized_timing_shortens_a_pushed_step_and_lengthens_a_pulled_one(
        capsys: pytest.CaptureFixture[str]) -> None:
    pushed = run_json(capsys, ["dev", "walk", "--push", "100@s3:0.5:x", "--json"])
    pulled = run_json(capsys, ["dev", "walk", "--push", "100@s3:0.5:-x", "--json"])
    for out in (pushed, pulled):
        assert out["fell"] is False and out["steps_taken"] == 11 and out["solves"] > 0
    # The swing floor (0.55 s for a whole swing) leaves the timing 50 ms under the nominal 0.6 s.
    assert pushed["step_durations_s"][2] <= 0.6 - 0.03
    assert pulled["step_durations_s"][2] > 0.6 + 0.1
    # The CoP takes what the timing cannot, so the steps after the next are nominal again
    # (with equal eq. 7 weights they were re-timed to 0.94-1.06 s).
    for out in (pushed, pulled):
        assert all(0.55 <= d <= 0.7 for d in out["step_durations_s"][4:])


def test_json_stdout_is_one_object_even_at_the_file_descriptor(
        capfd: pytest.CaptureFixture[str]) -> None:
    """PyBullet prints to fd 1 when it connects; that must not reach a --json stdout."""
    assert cli.main(["dev", "walk", "--steps", "1", "--timing", "fixed", "--json"]) == 0
    out = capfd.readouterr().out
    assert json.loads(out)["steps_taken"] == 1
