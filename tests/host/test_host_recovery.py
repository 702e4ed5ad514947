"""An unfinished recording (its recorder killed) gives what it holds up to where it breaks off."""

from __future__ import annotations

from pathlib import Path

import pytest
from host_fakes import walk_records

from host.errors import RecordingError
from host.mcap_writer import CHUNK_SIZE, TelemetryMcapWriter
from host.recording import iter_raw, load_recording, read_metadata
from host.stream import RecordChecker
from tools import cli

KEY = "strider/strider/telemetry"
METADATA = {"strider": {"robot": "strider", "time_base": "monotonic"}}


def _killed_while_writing(tmp_path: Path, records: list[bytes]) -> Path:
    """The bytes a recorder killed after writing ``records`` left on disk: the chunks it had
    written out, no last chunk, no summary, no footer."""
    path = tmp_path / "live.mcap"
    writer = TelemetryMcapWriter(path, KEY, METADATA)
    checker = RecordChecker(KEY)
    for data in records:
        writer.write(checker.check(data)[0], data)
    writer._file.flush()  # what the OS has of the file at the kill
    killed = tmp_path / "killed.mcap"
    killed.write_bytes(path.read_bytes())
    writer.close({})
    return killed


def test_a_killed_recorders_file_gives_its_records_up_to_the_break(tmp_path: Path) -> None:
    records = walk_records(4000)  # ~1.6 MB of JSON + raw: several chunks written out
    killed = _killed_while_writing(tmp_path, records)
    assert killed.stat().st_size > 2 * CHUNK_SIZE
    recording = load_recording(killed)
    got = len(recording.raw)
    assert 0 < got < len(records)
    assert recording.raw == records[:got]  # a prefix, every record whole and checked
    assert recording.unfinished is not None and f"{got} records read" in recording.unfinished
    assert recording.metadata["strider"] == METADATA["strider"]
    assert recording.metadata["strider.recording"]["key"] == KEY  # the writer's own record
    assert read_metadata(killed) == recording.metadata
    assert [data for _, data in iter_raw(killed)] == records[:got]
    finished = load_recording(tmp_path / "live.mcap")
    assert finished.unfinished is None and finished.raw == records


@pytest.mark.parametrize("fraction", [0.3, 0.55, 0.8, 0.999])
def test_a_file_cut_anywhere_keeps_its_whole_records(tmp_path: Path, fraction: float) -> None:
    records = walk_records(3000)
    path = tmp_path / "whole.mcap"
    writer = TelemetryMcapWriter(path, KEY, {})
    checker = RecordChecker(KEY)
    for data in records:
        writer.write(checker.check(data)[0], data)
    writer.close({})
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(len(data) * fraction)])
    recording = load_recording(cut)
    assert recording.raw == records[: len(recording.raw)]
    assert recording.unfinished is not None
    if fraction > 0.5:
        assert len(recording.raw) > 0


def test_a_file_cut_before_any_channel_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "whole.mcap"
    writer = TelemetryMcapWriter(path, KEY, {})
    writer.close({})  # no record: no channel was ever registered
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[:40])
    with pytest.raises(RecordingError, match=r"cut\.mcap: not a readable MCAP file: no channel"):
        load_recording(cut)


def test_strider_plot_plots_an_unfinished_recording_and_says_so(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    killed = _killed_while_writing(tmp_path, walk_records(4000))
    assert cli.main(["plot", str(killed), "--out", str(tmp_path / "fig")]) == 0
    captured = capsys.readouterr()
    assert "warning:" in captured.err and "unfinished recording" in captured.err
    assert (tmp_path / "fig" / "top_view.png").exists()
