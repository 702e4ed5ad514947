"""Round trip: a lockstep ``strider sim walk --publish``, ``strider record`` capturing it, then
``strider plot`` on the file: the recorded records are the walk's (same count, same bytes)."""

from __future__ import annotations

import socket
import threading
from pathlib import Path

import pytest

from host.recording import iter_raw
from tools import cli


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_a_published_walk_is_recorded_byte_for_byte_and_plots(tmp_path: Path) -> None:
    endpoint = f"tcp/127.0.0.1:{_free_port()}"
    recording = tmp_path / "live.mcap"
    out: dict[str, int] = {}
    recorder = threading.Thread(target=lambda: out.setdefault("record", cli.main(
        ["record", str(recording), "--connect", endpoint, "--idle", "3", "--wait", "60"])))
    recorder.start()
    try:
        rc = cli.main(["sim", "walk", "--steps", "2", "--timing", "fixed", "--publish",
                       "--zenoh-listen", endpoint, "--wait", "30", "--out", str(tmp_path / "w")])
    finally:
        recorder.join(timeout=60.0)
    assert rc == 0 and out.get("record") == 0
    walked = [data for _, data in iter_raw(tmp_path / "w" / "walk.mcap")]
    recorded = [data for _, data in iter_raw(recording)]
    assert len(walked) > 1000  # the start-up, the stand, two steps, rest: every 5 ms cycle
    assert recorded == walked
    assert cli.main(["plot", str(recording), "--out", str(tmp_path / "plots")]) == 0
    assert list((tmp_path / "plots").glob("*.png"))
