"""``strider sim serve`` (a real subprocess on ptys) and ``strider bench bus``."""

from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
import time

import pytest
import serial

from protocol import dxl
from tools import cli

DEADLINE_S = 20.0

# dynamixel.md 4.2: 20 motors on one chain, Return Delay 0, ms (rounded as printed there).
REFERENCE_MS = {
    ("pro_r_sr12", "1mbps"): 5.68,
    ("pro_r_sr12", "3mbps"): 1.89,
    ("pro_r_sr12", "4p5mbps"): 1.26,
    ("p_sr10", "1mbps"): 5.28,
    ("p_sr10", "3mbps"): 1.76,
    ("p_sr10", "4p5mbps"): 1.17,
    ("p_fsr10", "1mbps"): 3.96,
    ("p_fsr10", "3mbps"): 1.32,
    ("p_fsr10", "4p5mbps"): 0.88,
}


def read_lines(fd: int, count: int, end: float) -> list[str]:
    """The first ``count`` lines written to ``fd`` (raw reads: no buffering surprises)."""
    data = b""
    while data.count(b"\n") < count and time.monotonic() < end:
        ready, _, _ = select.select([fd], [], [], 0.1)
        if ready:
            chunk = os.read(fd, 4096)
            if not chunk:
                break
            data += chunk
    lines = data.decode().splitlines()
    assert len(lines) >= count, f"sim serve printed {data!r}"
    return lines[:count]


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGINT])
def test_sim_serve_prints_one_pty_per_chain_answers_and_stops_on_a_signal(stop: int) -> None:
    command = [sys.executable, "-m", "tools.cli", "sim", "serve", "--pty", "--seed", "2"]
    command += ["--motors", "H54-200-S500-R:1,2;PH54-200-S500-R:3", "--duration", "60"]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        end = time.monotonic() + DEADLINE_S
        assert proc.stdout is not None and proc.stderr is not None
        paths = read_lines(proc.stdout.fileno(), 2, end)
        assert all(p.startswith("/dev/pts/") for p in paths) and paths[0] != paths[1]
        port = serial.Serial(paths[1], timeout=0.05)
        port.write(dxl.build_ping(3))
        parser, got = dxl.StreamParser(), []
        while not got and time.monotonic() < end:
            got = parser.feed(port.read(64))
        port.close()
        assert got and got[0].dxl_id == 3 and got[0].params[:2] == (2020).to_bytes(2, "little")
        proc.send_signal(stop)
        assert proc.wait(timeout=10) == 0
        assert "chain 2: " + paths[1] in proc.stderr.read().decode()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)


def test_sim_serve_bad_spec_is_an_error_naming_the_part(capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["sim", "serve", "--motors", "H54-200-S500-R:1;NOPE:2"]) == 2
    assert "chain 2, group 'NOPE:2'" in capsys.readouterr().err
    assert cli.main(["sim", "serve", "--motors", "H54-200-S500-R:1", "--fault", "zap:1"]) == 2
    assert "kind 'zap'" in capsys.readouterr().err


@pytest.fixture(scope="module")
def bench() -> dict:
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        assert cli.main(["bench", "bus", "--json", "--cycles", "20"]) == 0
    assert "simulated wire time per 200 Hz cycle" in err.getvalue()
    return json.loads(out.getvalue())


def test_bench_single_chain_figures_equal_the_reference_table(bench: dict) -> None:
    for (variant, baud), reference in REFERENCE_MS.items():
        figure = bench[f"{variant}_1chain_{baud}_rdt0_wire_time_per_cycle_ms"]
        assert round(figure, 2) == reference, (variant, baud, figure)
    assert bench["pro_r_sr12_1chain_sync_write_bytes"] == 74
    assert bench["pro_r_sr12_1chain_read_request_bytes"] == 34
    assert bench["pro_r_sr12_1chain_read_reply_bytes"] == 460
    assert bench["p_sr10_1chain_read_reply_bytes"] == 420
    assert bench["p_fsr10_1chain_read_reply_bytes"] == 288
    assert bench["pro_r_sr10_indirect_1chain_read_reply_bytes"] == 420


def test_bench_three_chains_and_return_delay(bench: dict) -> None:
    # Slowest chain (8 motors): SW 14+24 B, SR 14+8 B out and 8 x 23 B back, at 1 Mbps.
    assert bench["pro_r_sr12_3chains_1mbps_rdt0_wire_time_per_cycle_ms"] == pytest.approx(2.44)
    rdt = bench["pro_r_sr12_3chains_1mbps_rdt250_wire_time_per_cycle_ms"]
    assert rdt == pytest.approx(2.44 + 8 * 0.5)
    assert bench["pro_r_sr12_1chain_1mbps_rdt250_wire_time_per_cycle_ms"] == pytest.approx(15.68)
    assert bench["p_fsr10_1chain_1mbps_rdt250_wire_time_per_cycle_ms"] == pytest.approx(4.46)
    assert bench["pro_r_sr12_3chains_3mbps_rdt0_fits_5ms"] is True
    assert bench["pro_r_sr12_1chain_1mbps_rdt0_fits_5ms"] is False


def test_bench_speed_keys_carry_units(bench: dict) -> None:
    for key in ("transactions_per_second", "emulator_cycle_median_us", "model_realtime_factor"):
        assert bench[key] > 0
    assert bench["emulator_over_parser_ratio"] > 0
    assert all(isinstance(v, int | float | bool | str) for v in bench.values())
