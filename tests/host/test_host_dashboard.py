"""The monitor's dashboard, rendered from recorded records, matches the checked-in snapshot.

Regenerate the snapshot after an intended change with ``STRIDER_UPDATE_SNAPSHOTS=1``.
"""

from __future__ import annotations

from pathlib import Path

from host_fakes import (
    SNAPSHOT_CYCLE,
    STATS,
    check_snapshot,
    joint_cells,
    recorded,
    snapshot_text,
    walk_records,
)

from host.dashboard import dashboard_text
from host.labels import generic_labels, robot_labels
from host.stream import StreamStats
from protocol.telemetry import RuntimeState, TelemetryRecord, TelemetrySchema, decode


def test_dashboard_of_a_recorded_record_matches_the_snapshot(tmp_path: Path) -> None:
    raw = recorded(tmp_path, SNAPSHOT_CYCLE + 1)
    text = snapshot_text(decode(TelemetrySchema(), raw[SNAPSHOT_CYCLE]))
    check_snapshot(text)
    lines = text.splitlines()
    elbow = next(line for line in lines if " right_elbow " in line)
    knee = next(line for line in lines if " right_knee " in line)
    assert "MISSING" in elbow
    assert "85.0!" in knee and "overheating" in knee and "ERROR" in knee
    assert all(len(line) <= 120 for line in lines)
    assert "1, last 0.040 m at 2.000 s (sim)" in text  # the push
    assert "next foothold m x +0.600  y -0.080" in text


def test_out_of_range_values_are_flagged() -> None:
    schema = TelemetrySchema()
    record = decode(schema, walk_records(1)[0])
    labels = robot_labels(20, 3)
    record["joint_position_rad"][0] = labels.joints[0].upper_rad + 0.1
    record["joint_velocity_rad_s"][1] = -(labels.joints[1].velocity_limit_rad_s + 1.0)
    record["joint_current_a"][2] = labels.joints[2].current_limit_a + 1.0
    record["timing_slack_ns"] = -1_000_000
    text = dashboard_text(record, STATS)
    assert joint_cells(text, "right_hip_yaw")[4] == "+0.600!"  # position above its limit
    assert joint_cells(text, "right_hip_roll")[5].endswith("!")  # velocity beyond its limit
    assert joint_cells(text, "right_hip_pitch")[6].endswith("!")  # current beyond its limit
    assert not joint_cells(text, "right_knee")[4].endswith("!")
    assert "-1.000 ms" in text


def test_without_a_record_only_the_stream_line_is_shown() -> None:
    stats = StreamStats(status="waiting for telemetry on strider/strider/telemetry at "
                        "tcp/127.0.0.1:7447 ...")  # fmt: skip
    text = dashboard_text(None, stats)
    assert "waiting for telemetry on strider/strider/telemetry at tcp/127.0.0.1:7447" in text
    assert "Joints" not in text


def test_another_robot_layout_gets_generic_labels_and_a_safe_state_stands_out() -> None:
    schema = TelemetrySchema(4, 2)
    record = TelemetryRecord(schema)
    record.views["runtime_state"][0] = RuntimeState.SAFE
    record.views["joint_missing"][2] = 1
    text = dashboard_text(decode(schema, bytes(record.buffer)), STATS)
    assert generic_labels(4, 2).joints[3].name in text and "chain 1" in text
    assert "SAFE" in text and text.count("MISSING") == 1
