"""The robot served in real time: endpoint lines, a ping through a pty and a TCP port, CAN frames
through python-can slcan on the CAN pty, clean termination."""

from __future__ import annotations

import gc
import io
import os
import select
import signal
import socket
import subprocess
import sys
import time

import can
import pytest
import serial

from protocol.can import LAYOUT_BY_ID, decode
from protocol.dxl import Packet, StreamParser, build_ping
from sim_bus.robot import RobotSimError
from sim_bus.robot.realtime import RobotServer
from sim_bus.robot.server import ServeOptions, serve_robot
from tools import cli

DEADLINE_S = 20.0
H54_100_MODEL_NUMBER = 53768


def ping(port: serial.SerialBase, dxl_id: int) -> Packet:
    """Ping ``dxl_id`` and wait (bounded) for its status packet."""
    port.write(build_ping(dxl_id))
    parser = StreamParser()
    end = time.monotonic() + 5.0
    while time.monotonic() < end:
        for item in parser.feed(port.read(64)):
            if isinstance(item, Packet) and item.is_status:
                return item
    raise AssertionError(f"no reply from ID {dxl_id} within 5 s")


def read_lines(process: subprocess.Popen[str], count: int) -> list[str]:
    """The first ``count`` stdout lines (bounded: the server stops after its --duration)."""
    assert process.stdout is not None
    lines = []
    while len(lines) < count and (line := process.stdout.readline()):
        lines.append(line.strip())
    return lines


def test_served_robot_answers_ping_and_sends_can_frames() -> None:
    command = [sys.executable, "-m", "sim_bus.robot.server", "--pty", "--can-pty"]
    command += ["--duration", "30", "--seed", "4"]
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    with subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    ) as process:
        try:
            lines = read_lines(process, 4)
            endpoints = dict(line.split(" ", 1) for line in lines)
            assert list(endpoints) == ["right_leg", "left_leg", "arms", "can"], lines
            assert all(path.startswith("/dev/") for path in endpoints.values())
            with serial.Serial(endpoints["right_leg"], 4_000_000, timeout=0.05) as port:
                reply = ping(port, 1)
            assert reply.dxl_id == 1 and reply.error == 0
            assert int.from_bytes(reply.params[:2], "little") == H54_100_MODEL_NUMBER
            with can.Bus(
                interface="slcan", channel=endpoints["can"], sleep_after_open=0, timeout=0
            ) as bus:
                seen: set[int] = set()
                end = time.monotonic() + 5.0
                while len(seen) < len(LAYOUT_BY_ID) and time.monotonic() < end:
                    message = bus.recv(0.5)
                    if message is not None:
                        decode(message.arbitration_id, message.data)  # CRC and layout check
                        seen.add(message.arbitration_id)
            assert seen == set(LAYOUT_BY_ID)
        finally:
            process.send_signal(signal.SIGTERM)
            _, err = process.communicate(timeout=DEADLINE_S)
        assert process.returncode == 0, err
        assert "stopped after" in err


def test_tcp_server_in_a_thread_answers_on_each_chain() -> None:
    with RobotServer(kind="tcp", can_pty=False, realtime_factor=2.0, seed=1) as server:
        addresses = dict(server.addresses)
        assert sorted(addresses) == ["arms", "left_leg", "right_leg"]
        for chain, dxl_id in (("left_leg", 7), ("arms", 20)):
            with serial.serial_for_url(addresses[chain], timeout=0.05) as port:
                assert ping(port, dxl_id).dxl_id == dxl_id
        with server.lock:
            assert server.sim is not None and server.sim.base_held
        end = time.monotonic() + DEADLINE_S
        while server.sim_s < 0.05 and time.monotonic() < end:
            time.sleep(0.01)
        assert server.sim_s >= 0.05


def test_serve_robot_prints_the_endpoints_and_stops_after_the_duration() -> None:
    out, err = io.StringIO(), io.StringIO()
    assert serve_robot(ServeOptions(kind="tcp", duration_s=0.3), out=out, err=err) == 0
    names = [line.split(" ")[0] for line in out.getvalue().splitlines()]
    assert names == ["right_leg", "left_leg", "arms"]
    assert "stopped after" in err.getvalue()


def test_strider_sim_serve_robot_runs_the_robot_server(capsys: pytest.CaptureFixture[str]) -> None:
    with socket.socket() as probe:  # a free base port (the three chains take it and the next 2)
        probe.bind(("127.0.0.1", 0))
        base = probe.getsockname()[1]
    argv = ["sim", "serve", "--robot", "--tcp", str(base), "--duration", "0.3"]
    assert cli.main([*argv, "--terrain", "bricks", "--realtime-factor", "2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == f"right_leg socket://127.0.0.1:{base}"
    assert [line.split()[0] for line in lines] == ["right_leg", "left_leg", "arms"]
    assert cli.main(["sim", "serve"]) == 2
    assert "--motors SPEC is required (or --robot)" in capsys.readouterr().err


def test_bad_options_are_refused() -> None:
    with pytest.raises(RobotSimError, match="realtime factor"):
        ServeOptions(realtime_factor=0.0)
    with pytest.raises(RobotSimError, match="duration"):
        ServeOptions(duration_s=-1.0)


def _behind(server: RobotServer, seconds: float) -> None:
    """Make the server's pacing ``seconds`` behind the wall clock (without running it)."""
    assert server.sim is not None
    server._t0_ns = time.monotonic_ns() - round(seconds * 1e9)
    server._base_steps = server.sim.step_count


def test_a_request_is_answered_from_the_last_step_without_stepping_first() -> None:
    """A reply never waits for physics: with the simulation a whole second behind, the ping
    is answered and no step has run (one turn of the loop for each readable endpoint)."""
    server = RobotServer(kind="tcp", can_pty=False, seed=1)
    try:
        assert server.sim is not None
        _behind(server, 1.0)
        steps = server.sim.step_count
        with serial.serial_for_url(dict(server.addresses)["arms"], timeout=0.0) as port:
            port.write(build_ping(20))
            parser, replies = StreamParser(), []
            end = time.monotonic() + 5.0
            while not replies and time.monotonic() < end:
                ready, _, _ = select.select(list(server._by_fd), [], [], 0.05)
                for fd in ready:
                    server._on_readable(fd)
                for endpoint in server.endpoints.values():
                    endpoint.flush()
                replies = [p for p in parser.feed(port.read(64)) if isinstance(p, Packet)]
        assert replies and replies[0].dxl_id == 20
        assert server.sim.step_count == steps
    finally:
        server.close()


def test_the_loop_serves_the_endpoints_between_every_physics_step() -> None:
    server = RobotServer(kind="tcp", can_pty=False, seed=1)
    try:
        assert server.sim is not None and server.batch_steps == 1
        _behind(server, 1.0)
        steps = server.sim.step_count
        server._catch_up(time.monotonic_ns())
        assert server.sim.step_count == steps + 1
    finally:
        server.close()


def test_run_freezes_what_start_up_built_out_of_the_collectors_way() -> None:
    gc.unfreeze()
    server = RobotServer(kind="tcp", can_pty=False, seed=1)
    try:
        server.run(0.05)
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()
        server.close()


def test_the_served_robot_can_have_corrected_rotors(capsys: pytest.CaptureFixture[str]) -> None:
    import unittest.mock

    from sim_bus.robot import server as server_module

    built = []
    real = server_module.RobotServer

    def spy(config, **kwargs):
        built.append(config.plant.rotor_momentum_correction)
        return real(config, **kwargs)

    with socket.socket() as probe:  # a free base port, as above
        probe.bind(("127.0.0.1", 0))
        base = probe.getsockname()[1]
    with unittest.mock.patch.object(server_module, "RobotServer", spy):
        argv = ["sim", "serve", "--robot", "--tcp", str(base), "--duration", "0.2"]
        assert cli.main([*argv, "--rotors", "corrected"]) == 0
        assert "corrected rotors" in capsys.readouterr().err
        assert cli.main(argv) == 0
        assert "lumped rotors" in capsys.readouterr().err
    assert built == [True, False]
