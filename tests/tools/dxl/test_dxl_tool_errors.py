"""``dxl`` without motors: clear one-line errors (exit 2), scan exit 1, latency warning at open."""

from __future__ import annotations

import functools
import os
import tty
from collections.abc import Iterator
from pathlib import Path

import pytest

from firmware_py.bus import SerialTransport, read_latency_timer
from tools.dxl import cli, session


@pytest.fixture
def pty_path() -> Iterator[str]:
    master, slave = os.openpty()
    for fd in (master, slave):
        tty.setraw(fd)
    yield os.ttyname(slave)
    os.close(master)
    os.close(slave)


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    status = cli.main(argv)
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return status, out, err


def test_port_is_required(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(["ping", "--id", "1"], capsys)
    assert status == 2
    assert "dxl: error: --port is required" in err


def test_missing_port(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(["--port", "/dev/ttyUSB_nothing", "ping", "--id", "1"], capsys)
    assert status == 2
    assert err.strip() == (
        "dxl: error: /dev/ttyUSB_nothing: no such port "
        "(adapter unplugged? see ls /dev/serial/by-id/)"
    )


def test_busy_port(pty_path: str, capsys: pytest.CaptureFixture[str]) -> None:
    with SerialTransport(pty_path):
        status, _, err = run(["ping", "--port", pty_path, "--id", "1"], capsys)
    assert status == 2
    assert f"dxl: error: {pty_path}: port is busy" in err


def test_no_reply_names_the_id(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(
        ["--port", "loop://", "--timeout", "0.005", "read", "--id", "4", "id"], capsys
    )
    assert status == 2
    assert "dxl: error: ID 4: no reply within" in err


def test_scan_finding_nothing_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(["--port", "loop://", "scan", "--ids", "1-3"], capsys)
    assert status == 1
    assert out == ""
    assert "0 motors found" in err


def test_one_rate_only_outside_scan(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(["--port", "loop://", "--baud", "57600,1M", "ping", "--id", "1"], capsys)
    assert status == 2
    assert "takes one bit rate" in err


def test_factory_reset_refuses_without_a_terminal(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(["--port", "loop://", "factory-reset", "--id", "1"], capsys)
    assert status == 2
    assert "needs a confirmation" in err and "--yes" in err


def test_latency_timer_is_reported_and_warned_at_open(
    pty_path: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A fake sysfs entry for the pty's kernel name: the tool treats it as an FTDI adapter.
    entry = tmp_path / "bus" / "usb-serial" / "devices" / os.path.basename(pty_path)
    entry.mkdir(parents=True)
    (entry / "latency_timer").write_text("16\n", encoding="ascii")
    fake = functools.partial(read_latency_timer, sysfs_root=tmp_path)
    monkeypatch.setattr(session, "read_latency_timer", fake)
    status, _, err = run(["--port", pty_path, "scan", "--ids", "1"], capsys)
    assert status == 1
    assert "FTDI latency timer 16 ms" in err
    assert "warning:" in err and "echo 1 >" in err and "udev" in err


def test_no_latency_report_for_urls(capsys: pytest.CaptureFixture[str]) -> None:
    _, _, err = run(["--port", "loop://", "scan", "--ids", "1"], capsys)
    assert "latency" not in err
