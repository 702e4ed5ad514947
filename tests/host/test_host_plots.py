"""Experiment figures and the step/foothold/push analysis they rest on."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from host_fakes import walk_records
from mcap.writer import Writer

from host import mcap_format as fmt
from host.errors import RecordingError
from host.mcap_writer import TelemetryMcapWriter
from host.plots import make_plots, nominal_gait
from host.recording import load_recording
from host.steps import NominalGait, footholds, push_events, step_timings
from host.stream import RecordChecker
from host.synthetic import SyntheticWalkConfig
from tools import cli


def write(path: Path, records: list[bytes], metadata: dict | None = None) -> Path:
    writer = TelemetryMcapWriter(path, "strider/strider/telemetry", metadata or {})
    checker = RecordChecker(writer.key)
    for data in records:
        writer.write(checker.check(data)[0], data)
    writer.close({})
    return path


def test_steps_footholds_and_pushes_of_the_synthetic_walk(tmp_path: Path) -> None:
    config = SyntheticWalkConfig(single_support_s=0.5, double_support_s=0.2, push_time_s=1.5)
    recording = load_recording(write(tmp_path / "w.mcap", walk_records(1000, config)))
    steps = step_timings(recording.records, recording.time_s)
    assert [s.index for s in steps] == [1, 2, 3, 4, 5, 6]  # steps 0 and 7 are cut off
    for step in steps:
        assert step.single_support_s == pytest.approx(0.5)
        assert step.double_support_s == pytest.approx(0.2)
        assert step.duration_s == pytest.approx(0.7)
    points = footholds(recording.records)
    assert np.allclose(points[:3], [[0.15, 0.08], [0.30, -0.08], [0.45, 0.08]])
    (push,) = push_events(recording.records, recording.time_s)
    assert push.time_s == pytest.approx(1.5) and push.size_m == pytest.approx(0.04)


def test_nominal_timing_from_flags_then_metadata_then_the_paper(tmp_path: Path) -> None:
    plain = load_recording(write(tmp_path / "a.mcap", walk_records(10)))
    assert nominal_gait(plain) == NominalGait(0.6, 0.15)
    stored = {fmt.METADATA_GAIT: {"single_support_s": "0.5", "double_support_s": "0.1"}}
    recording = load_recording(write(tmp_path / "b.mcap", walk_records(10), stored))
    assert nominal_gait(recording) == NominalGait(0.5, 0.1)
    assert nominal_gait(recording, single_support_s=0.7) == NominalGait(0.7, 0.1)
    bad = {fmt.METADATA_GAIT: {"single_support_s": "fast"}}
    with pytest.raises(RecordingError, match=r"strider\.gait"):
        nominal_gait(load_recording(write(tmp_path / "c.mcap", walk_records(10), bad)))


def test_plot_command_writes_every_figure(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    path = write(tmp_path / "walk.mcap", walk_records(800))
    rc = cli.main(["plot", str(path), "--out", str(tmp_path / "out"),
                   "--nominal-double-support", "0.2"])  # fmt: skip
    out = capsys.readouterr().out
    assert rc == 0 and "nominal 0.6 s single + 0.2 s double support" in out
    for name in ("top_view", "dcm_cop_time", "step_durations", "joint_currents",
                 "cycle_timing"):  # fmt: skip
        assert (tmp_path / "out" / f"{name}.png").stat().st_size > 10_000


def test_unusable_files_are_errors_naming_them(tmp_path: Path) -> None:
    with pytest.raises(RecordingError, match="cannot read"):
        load_recording(tmp_path / "absent.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"\x00" * 4)
    with pytest.raises(RecordingError, match=r"junk\.mcap: not an MCAP file"):
        load_recording(junk)
    other = tmp_path / "other.mcap"
    with other.open("wb") as f:  # an MCAP file of someone else: JSON only, no raw channel
        writer = Writer(f)
        writer.start()
        schema = writer.register_schema("x", "jsonschema", b"{}")
        writer.add_message(writer.register_channel("/x", "json", schema), 0, b"{}", 0)
        writer.finish()
    with pytest.raises(RecordingError, match="no channel with message encoding"):
        load_recording(other)
    with pytest.raises(RecordingError, match="plots need at least 2"):
        make_plots(load_recording(write(tmp_path / "one.mcap", walk_records(1))), tmp_path)


def test_the_top_view_marks_a_push_at_its_recording_time(tmp_path: Path) -> None:
    from host.labels import robot_labels
    from host.plot_walk import top_view

    config = SyntheticWalkConfig(push_time_s=1.5)
    recording = load_recording(write(tmp_path / "w.mcap", walk_records(1000, config)))
    labels = robot_labels(len(recording.records["joint_position_rad"][0]), 3)
    texts = [t.get_text() for t in top_view(recording, labels).axes[0].texts]
    assert texts == ["detected at 1.50 s (recording)\n|DCM err| 0.040 m"]
