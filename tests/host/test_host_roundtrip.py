"""Round trip: the runtime's publisher -> ``strider record`` -> MCAP -> ``strider plot``.

The recorded raw records must equal what was published (same count, same bytes); the JSON
channel must carry the same records as named fields; the figures must exist.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path

import pytest
from host_fakes import FakeRobot, endpoint, free_port, wait_until, walk_records
from mcap.reader import make_reader

from host import mcap_format as fmt
from host.recording import load_recording
from protocol.telemetry import TelemetrySchema, decode, to_json_object
from tools import cli

N = 600  # 3 s of the synthetic walk: four complete steps and the push at 2 s


def run_cli(argv: list[str], out: dict) -> threading.Thread:
    thread = threading.Thread(target=lambda: out.setdefault("rc", cli.main(argv)))
    thread.start()
    return thread


def test_record_then_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    port, path = free_port(), tmp_path / "walk.mcap"
    out: dict = {}
    with FakeRobot(port, "rig") as robot:
        recorder = run_cli(["record", str(path), "--connect", endpoint(port), "--robot", "rig",
                            "--count", str(N), "--wait", "30", "--idle", "10",
                            "--nominal-single-support", "0.6", "--json"], out)  # fmt: skip
        assert wait_until(robot.matched, timeout_s=15.0), "the recorder never subscribed"
        robot.push(walk_records(N))
        recorder.join(timeout=60.0)
    assert not recorder.is_alive() and out["rc"] == 0
    report = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert report["records_written"] == N and report["lost"] == 0 and report["dropped"] == 0
    assert report["time_base"] == "sim" and report["telemetry_s"] == pytest.approx(3.0)

    recording = load_recording(path)
    assert len(recording.raw) == len(robot.sent) == N
    assert recording.raw == robot.sent  # same count, same bytes, same order
    meta = recording.metadata
    assert meta[fmt.METADATA_RECORDING]["time_base"] == "sim"
    assert meta[fmt.METADATA_RECORDING]["robot"] == "rig"
    assert meta[fmt.METADATA_GAIT] == {"single_support_s": "0.6", "double_support_s": "0.15"}
    assert meta[fmt.METADATA_SUMMARY]["records_written"] == str(N)

    assert cli.main(["plot", str(path), "--out", str(tmp_path / "figures"), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)["figures"]
    names = sorted(Path(f).name for f in figures)
    assert names == ["cycle_timing.png", "dcm_cop_time.png", "joint_currents.png",
                     "step_durations.png", "top_view.png"]  # fmt: skip
    for figure in figures:
        assert Path(figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_file_is_readable_by_other_tools(tmp_path: Path) -> None:
    """JSON records with a jsonschema, raw records, log_time = time_ns, ZSTD chunks."""
    port, path = free_port(), tmp_path / "walk.mcap"
    out: dict = {}
    sent = walk_records(50)
    with FakeRobot(port) as robot:
        recorder = run_cli(["record", str(path), "--connect", endpoint(port), "--count", "50",
                            "--wait", "30", "--idle", "10"], out)  # fmt: skip
        assert wait_until(robot.matched, timeout_s=15.0)
        robot.push(sent)
        recorder.join(timeout=60.0)
    assert out["rc"] == 0
    schema = TelemetrySchema()
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        encodings = {c.topic: c.message_encoding for c in summary.channels.values()}
        assert encodings == {"strider/strider/telemetry": "json",
                             "strider/strider/telemetry/raw": fmt.RAW_ENCODING,
                             "strider/strider/telemetry/schema": "json"}  # fmt: skip
        assert {s.encoding for s in summary.schemas.values()} == {"jsonschema",
                                                                  fmt.DESCRIPTION_ENCODING}
        assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
        messages = list(reader.iter_messages(topics=["strider/strider/telemetry"]))
    assert len(messages) == 50
    for (_, _, message), data in zip(messages, sent, strict=True):
        decoded = decode(schema, data)
        assert json.loads(message.data) == to_json_object(decoded)
        assert message.log_time == message.publish_time == decoded["time_ns"]
        assert message.sequence == decoded["cycle"]


def test_record_without_a_publisher_gives_up_after_the_wait(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    port = free_port()
    rc = cli.main(["record", str(tmp_path / "none.mcap"), "--connect", endpoint(port),
                   "--wait", "1", "--json"])  # fmt: skip
    captured = capsys.readouterr()
    assert rc == 1
    assert f"waiting for telemetry on strider/strider/telemetry at tcp/127.0.0.1:{port}" in (
        captured.err
    )
    report = json.loads(captured.out)
    assert report["records_written"] == 0 and report["stopped_by"] == "wait"
