"""``strider sim walk`` end to end: one JSON object with units on stdout, the --out files, the
recording read back by ``strider plot``; push onsets by time and by step and phase."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from firmware_py.lipsim.config import Push
from tools import cli
from tools.sim_walk.config import SimWalkConfig
from tools.sim_walk.run import run_sim_walk

KEYS = (
    "timing", "seed", "rotors", "steps_planned", "steps_taken", "fell", "fall_reason", "survived",
    "ik_out_of_reach_cycles", "ik_out_of_reach_swing_cycles", "joint_speed_peak_rad_s",
    "joint_speed_peak_joint", "joint_speed_peak_over_limit", "joint_speed_over_limit_cycles",
    "landing_errors_m", "max_landing_error_m", "step_durations_s", "rms_cop_error_m",
    "rms_cop_error_truth_m", "rms_cop_command_error_m", "rms_cop_error_definition", "pushes",
    "push_onsets_s", "push_detections", "push_detection_latencies_s", "controller_median_us",
    "controller_p99_us", "realtime_factor", "bus_errors", "bus_timeouts",
    "wire_time_per_cycle_max_us", "final_state",
)
FIGURES = ("top_view.png", "dcm_cop_time.png", "step_durations.png", "joint_currents.png",
           "cycle_timing.png")


def test_sim_walk_json_and_out_dir_and_strider_plot_reads_the_recording(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "walk_out"
    code = cli.main(["sim", "walk", "--steps", "2", "--push", "40@s1:0.5:y", "--json",
                     "--out", str(out)])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    summary = json.loads(captured.out)  # stdout is the one JSON object, nothing else
    for key in KEYS:
        assert key in summary, key
    assert summary["steps_planned"] == 2 and summary["timing"] == "optimized"
    assert summary["pushes"] == ["40@s1:0.5:90/0.1"]
    assert summary["final_state"] == "OFF" and summary["bus_errors"] == 0
    assert summary["wire_time_per_cycle_max_us"] < 5000.0
    assert "strider sim walk: optimized timing" in captured.err
    assert (f"leg IK out of reach: {summary['ik_out_of_reach_cycles']} leg-cycles "
            f"({summary['ik_out_of_reach_swing_cycles']} on the swing leg") in captured.err
    # Two steps swing the knees: the peak is a leg joint, measured, and against its limit.
    assert summary["joint_speed_peak_joint"].startswith(("right_", "left_"))
    assert summary["joint_speed_peak_rad_s"] > 1.0
    assert math.isclose(summary["joint_speed_peak_over_limit"],
                        summary["joint_speed_peak_rad_s"] / 3.54, rel_tol=0.05)
    assert (f"joint speed: peak {summary['joint_speed_peak_rad_s']:.2f} rad/s at "
            f"{summary['joint_speed_peak_joint']}") in captured.err
    for name in ("walk.mcap", "summary.json", *FIGURES):
        assert (out / name).stat().st_size > 0, name
    assert json.loads((out / "summary.json").read_text())["steps_taken"] == summary["steps_taken"]
    figures = tmp_path / "figures"
    assert cli.main(["plot", str(out / "walk.mcap"), "--out", str(figures), "--json"]) == 0
    plotted = json.loads(capsys.readouterr().out)
    assert plotted["records"] > 400  # start-up, stand, walk at 200 Hz
    assert plotted["nominal_single_support_s"] == 0.6  # the file's strider.gait metadata
    assert all((figures / name).exists() for name in FIGURES)


def test_a_step_phase_push_starts_in_that_single_support_and_a_timed_one_on_time() -> None:
    config = SimWalkConfig(pushes=(Push(30.0, math.pi / 2, 0.1, step=1, phase=0.5),
                                   Push(20.0, -math.pi / 2, 0.1, start_time_s=0.2)),
                           telemetry=False)
    walk = run_sim_walk(config)
    gait, walking = config.walking.gait, config.walking
    by_step, by_time = walk.result.push_onsets_s
    # Step 1's single support begins after the settle and the transfer, which are not re-timed.
    expected = walking.settle_s + gait.initial_transfer_s + 0.5 * gait.single_support_s
    assert by_step is not None and abs(by_step - expected) <= 0.0051
    assert by_time is not None and abs(by_time - 0.2) <= 1e-9


def test_corrected_rotors_walk_and_say_so(capsys: pytest.CaptureFixture[str]) -> None:
    code = cli.main(["sim", "walk", "--rotors", "corrected", "--steps", "2", "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    summary = json.loads(captured.out)
    assert summary["rotors"] == "corrected" and summary["survived"]
    assert "; corrected rotors" in captured.err
