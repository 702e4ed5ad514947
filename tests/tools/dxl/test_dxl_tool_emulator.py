"""``dxl`` against the emulator: ``strider sim serve --pty`` in a subprocess, the tool in-process.

Chain 1 holds the motors the tool works on; chain 2 holds motors with injected faults (a
corrupting ID 5, an overloaded ID 6) so that chain 1 stays clean for ``scan``.
"""

from __future__ import annotations

import io
import os
import select
import subprocess
import sys
from collections.abc import Iterator

import pytest

from tools.dxl import cli, monitor

MOTORS = "H54-200-S500-R:1,2,3+PH54-200-S500-R:7;H54-200-S500-R:5,6"
FAULTS = ["--fault", "corrupt:5", "--fault", "hwerror:6,bits=0x20"]


@pytest.fixture(scope="module")
def ptys() -> Iterator[list[str]]:
    """Start the emulator, read the two pty paths it prints, stop it at the end."""
    command = [sys.executable, "-m", "tools.cli", "sim", "serve", "--motors", MOTORS, "--pty"]
    proc = subprocess.Popen(
        [*command, "--seed", "1", *FAULTS],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        bufsize=0,
    )
    try:
        printed = b""
        while printed.count(b"\n") < 2:  # one line per chain, bounded by the select timeout
            ready, _, _ = select.select([proc.stdout], [], [], 30.0)
            chunk = os.read(proc.stdout.fileno(), 4096) if ready else b""
            if not chunk:
                proc.kill()
                pytest.fail(f"strider sim serve printed no pty: {proc.stderr.read()!r}")
            printed += chunk
        yield printed.decode().split()
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)
        proc.stdout.close()
        proc.stderr.close()


def dxl(capsys: pytest.CaptureFixture[str], port: str, *argv: str) -> tuple[int, str, str]:
    status = cli.main(["--port", port, *argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return status, out, err


def test_scan_lists_exactly_the_emulated_motors(
    ptys: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, err = dxl(capsys, ptys[0], "scan")
    assert status == 0
    assert out.splitlines() == [
        "ID   1  H54-200-S500-R    model 54024  firmware 26  1000000 bps",
        "ID   2  H54-200-S500-R    model 54024  firmware 26  1000000 bps",
        "ID   3  H54-200-S500-R    model 54024  firmware 26  1000000 bps",
        "ID   7  PH54-200-S500-R   model  2020  firmware 12  1000000 bps",
    ]
    assert "4 motors found" in err
    status, out, _ = dxl(capsys, ptys[0], "scan", "--broadcast")
    assert [line.split()[1] for line in out.splitlines()] == ["1", "2", "3", "7"]


def test_dump_shows_the_table(ptys: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = dxl(capsys, ptys[0], "dump", "--id", "1")
    assert status == 0
    lines = out.splitlines()
    assert lines[0] == "ID 1: H54-200-S500-R (model 54024), firmware 26"
    rows = {line.split()[2]: line for line in lines[2:]}
    assert "54024" in rows["model_number"]
    assert "3.1416 rad (250961 raw)" in rows["max_position_limit"]
    assert rows["torque_enable"].split()[3:] == ["0", "RW", "RAM"]
    assert "present_position" in rows and "hardware_error_status" in rows
    assert not any(name.startswith("indirect_") for name in rows)
    _, out, _ = dxl(capsys, ptys[0], "dump", "--id", "1", "--all")
    assert "indirect_address_1 " in out and "indirect_data_256 " in out


def test_eeprom_write_with_torque_on_reports_the_access_error(
    ptys: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert dxl(capsys, ptys[0], "torque", "--id", "2", "on")[1] == "ID 2: torque on\n"
    try:
        status, _, err = dxl(capsys, ptys[0], "write", "--id", "2", "return_delay_time", "0")
        assert status == 2
        assert err.startswith(
            "dxl: error: ID 2: Access Error (write to EEPROM while torque is on?)"
        )
    finally:
        dxl(capsys, ptys[0], "torque", "--id", "2", "off")
    status, out, _ = dxl(capsys, ptys[0], "write", "--id", "2", "return_delay_time", "0")
    assert (status, out) == (0, "ID 2: wrote return_delay_time = 0.0000 s (0 raw)\n")


@pytest.mark.parametrize(
    ("dxl_id", "item", "value", "shown"),
    [
        ("1", "goal_position", "30deg", "goal_position = 0.5236 rad (41827 raw)"),
        ("1", "goal_position", "-0.25rad", "goal_position = -0.2500 rad (-19971 raw)"),
        ("1", "goal_position", "1000", "goal_position = 0.0125 rad (1000 raw)"),
        ("1", "goal_torque", "1.2A", "goal_torque = 1.19 A (74 raw)"),
        ("1", "goal_velocity", "10rpm", "goal_velocity = 1.0472 rad/s (5019 raw)"),
        ("7", "goal_current", "1.2A", "goal_current = 1.200 A (1200 raw)"),
        ("1", "led_red", "255", "led_red = 255"),
    ],
)
def test_write_and_read_back_with_units(
    ptys: list[str],
    capsys: pytest.CaptureFixture[str],
    dxl_id: str,
    item: str,
    value: str,
    shown: str,
) -> None:
    status, out, _ = dxl(capsys, ptys[0], "write", "--id", dxl_id, item, value)
    assert (status, out) == (0, f"ID {dxl_id}: wrote {shown}\n")
    status, out, _ = dxl(capsys, ptys[0], "read", "--id", dxl_id, item)
    assert (status, out) == (0, f"{shown}\n")
    raw = shown.split("(")[-1].split()[0] if "(" in shown else shown.split()[-1]
    assert dxl(capsys, ptys[0], "read", "--id", dxl_id, item, "--raw")[1] == f"{item} = {raw}\n"


def test_read_several_items(ptys: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = dxl(capsys, ptys[0], "read", "--id", "3", "id", "present_temperature")
    assert status == 0
    assert out.splitlines()[0] == "id = 3"
    assert out.splitlines()[1].startswith("present_temperature = ")
    assert out.splitlines()[1].endswith(" raw)")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["read", "--id", "1", "present_positon"],
            "no control-table item 'present_positon'; did you mean present_position",
        ),
        (
            ["write", "--id", "1", "goal_position", "3.5rad"],
            "ID 1: goal_position: 3.5rad is outside -3.1416..3.1416 rad",
        ),
        (
            ["write", "--id", "1", "operating_mode", "2"],
            "operating_mode: 2 is not one of 0, 1, 3, 4",
        ),
        (["write", "--id", "1", "goal_position", "1.2A"], "goal_position is in rad"),
        (["write", "--id", "1", "present_position", "0"], "present_position is read-only"),
        (["ping", "--id", "9"], "ID 9: no reply within"),
        (["--model", "H42-20-S300-R", "ping", "--id", "1"], "expected model H42-20-S300-R"),
    ],
)
def test_clear_errors_exit_2(
    ptys: list[str], capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    status, out, err = dxl(capsys, ptys[0], *argv)
    assert status == 2
    assert out == ""
    assert err.startswith("dxl: error: ") and message in err
    assert len(err.splitlines()) == 1


def test_crc_error_and_hardware_alert_from_injected_faults(
    ptys: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    status, _, err = dxl(capsys, ptys[1], "ping", "--id", "5")
    assert status == 2
    assert "dxl: error: ID 5: corrupt reply" in err and "received" in err
    status, out, err = dxl(capsys, ptys[1], "read", "--id", "6", "present_position")
    assert status == 0 and out.startswith("present_position = ")
    assert "warning: ID 6: hardware alert: overload" in err


def test_monitor_is_bounded_by_count(ptys: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = dxl(
        capsys, ptys[0], "monitor", "--id", "1,2", "--count", "3", "--rate", "50",
        "--items", "present_position,present_current",
    )  # fmt: skip
    assert status == 0
    lines = out.splitlines()
    assert len(lines) == 6
    assert lines[0].startswith("ID   1  present_position ") and " A" in lines[0]
    assert lines[1].startswith("ID   2  ")


def test_set_id_reboot_and_factory_reset(
    ptys: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    assert dxl(capsys, ptys[0], "set-id", "--id", "3", "1")[0] == 2  # ID 1 is taken
    status, out, _ = dxl(capsys, ptys[0], "set-id", "--id", "3", "10")
    assert (status, out) == (0, "ID 3 -> ID 10: done (H54-200-S500-R answers as ID 10)\n")
    assert dxl(capsys, ptys[0], "reboot", "--id", "10")[1] == "ID 10: rebooted\n"
    dxl(capsys, ptys[0], "write", "--id", "10", "return_delay_time", "0")
    status, out, _ = dxl(capsys, ptys[0], "factory-reset", "--id", "10", "--keep-id-baud", "--yes")
    assert status == 0 and out.startswith("ID 10: factory reset: every setting except the ID")
    assert dxl(capsys, ptys[0], "read", "--id", "10", "return_delay_time", "--raw")[1] == (
        "return_delay_time = 250\n"
    )
    assert dxl(capsys, ptys[0], "set-id", "--id", "10", "3")[0] == 0


def test_the_console_script_runs(ptys: list[str]) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "tools.dxl.cli", "--port", ptys[0], "ping", "--id", "7"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("ID   7  PH54-200-S500-R")


class Terminal(io.StringIO):
    """A stdin that says it is a terminal, with the user's typed answer."""

    def isatty(self) -> bool:
        return True


def test_factory_reset_asks_on_the_terminal(
    ptys: list[str], capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    dxl(capsys, ptys[0], "write", "--id", "2", "led_green", "9")
    monkeypatch.setattr(sys, "stdin", Terminal("no\n"))
    status, out, err = dxl(capsys, ptys[0], "factory-reset", "--id", "2", "--keep-id-baud")
    assert (status, out) == (1, "")
    assert "Factory-reset ID 2 (H54-200-S500-R)" in err and "aborted" in err
    monkeypatch.setattr(sys, "stdin", Terminal("yes\n"))
    status, out, _ = dxl(capsys, ptys[0], "factory-reset", "--id", "2", "--keep-id-baud")
    assert status == 0 and out.startswith("ID 2: factory reset")


def test_monitor_stops_cleanly_on_ctrl_c(
    ptys: list[str], capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    def interrupt(seconds: float) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(monitor.time, "sleep", interrupt)
    status, out, err = dxl(capsys, ptys[0], "monitor", "--id", "1")
    assert status == 0
    assert len(out.splitlines()) == 1
    assert "stopped after 1 samples" in err
