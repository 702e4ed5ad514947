"""The real-time settings go to the loop's thread alone, after every other thread started."""

from __future__ import annotations

import socket
import threading

import pytest

from firmware_py.app import AppConfig, RunConfig, TelemetryConfig, backends
from firmware_py.app.backends import PortsBackend, SimBackend
from firmware_py.runtime.realtime import RealtimeConfig
from tools.run_sim import LockstepRun


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def test_the_loop_enters_real_time_after_the_publisher_thread_started(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Threads inherit the scheduling policy and CPU affinity of the thread that starts them:
    applied before the telemetry publisher (and Zenoh) started, they ran at the loop's
    SCHED_FIFO priority on its CPU."""
    seen: list[tuple[str, list[str]]] = []

    def enter(self: SimBackend, config: AppConfig) -> str:
        seen.append((threading.current_thread().name, [t.name for t in threading.enumerate()]))
        return "real-time: recorded"

    monkeypatch.setattr(SimBackend, "enter_realtime", enter)
    endpoint = f"tcp/127.0.0.1:{_free_port()}"
    config = AppConfig(run=RunConfig(duration_s=0.2),
                       telemetry=TelemetryConfig(enabled=True, listen=(endpoint,)))
    lines: list[str] = []
    with LockstepRun(config, log=lines.append) as run:
        run.run()
    assert len(seen) == 1
    thread, alive = seen[0]
    assert thread == threading.main_thread().name
    assert "telemetry-publisher" in alive
    assert "real-time: recorded" in lines


def test_the_ports_backend_applies_the_settings_only_when_the_loop_enters(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    applied: list[RealtimeConfig] = []

    def configure(config: RealtimeConfig) -> object:
        applied.append(config)
        return type("Report", (), {"message": "real-time: applied"})()

    monkeypatch.setattr(backends, "configure_realtime", configure)
    backend = PortsBackend(ports=("/dev/null",), can_spec="virtual:x")
    config = AppConfig(realtime=RealtimeConfig(fifo_priority=10))
    backend.clock(config)
    assert applied == []
    assert backend.enter_realtime(config) == "real-time: applied"
    assert applied == [config.realtime]
