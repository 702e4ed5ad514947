"""``strider monitor``: waits politely, names schema versions, shows the dashboard and plots."""

from __future__ import annotations

import io
import threading

import pytest
from host_fakes import (
    SNAPSHOT_CONFIG,
    FakeRobot,
    endpoint,
    free_port,
    walk_records,
    with_version,
)
from matplotlib.figure import Figure
from rich.console import Console

from host.live_plot import LivePlot
from host.monitor import MonitorOptions, monitor_live
from protocol.telemetry import SCHEMA_VERSION, TelemetrySchema
from tools import cli


def feed(robot: FakeRobot, records: list[bytes], stop: threading.Event) -> threading.Thread:
    """Publish ``records`` at 200 Hz in the background until done or ``stop``."""

    def run() -> None:
        for data in records:
            if stop.is_set():
                return
            robot.push([data])

    thread = threading.Thread(target=run)
    thread.start()
    return thread


def test_without_a_publisher_it_says_it_is_waiting(capsys: pytest.CaptureFixture[str]) -> None:
    port = free_port()
    rc = cli.main(["monitor", "--once", "--duration", "1", "--connect", endpoint(port)])
    err = capsys.readouterr().err
    assert rc == 1
    assert f"waiting for telemetry on strider/strider/telemetry at tcp/127.0.0.1:{port} ..." in err
    assert f"no telemetry on strider/strider/telemetry at tcp/127.0.0.1:{port} within 1 s" in err


def test_a_schema_mismatch_names_both_versions(capsys: pytest.CaptureFixture[str]) -> None:
    port, stop = free_port(), threading.Event()
    records = [with_version(d, SCHEMA_VERSION + 1) for d in walk_records(2000)]
    with FakeRobot(port) as robot:
        feeder = feed(robot, records, stop)
        try:
            rc = cli.main(["monitor", "--once", "--duration", "20", "--connect", endpoint(port)])
        finally:
            stop.set()
            feeder.join()
    err = capsys.readouterr().err
    assert rc == 1
    assert (f"telemetry schema version mismatch on strider/strider/telemetry: the robot "
            f"publishes version {SCHEMA_VERSION + 1}, this host decodes version "
            f"{SCHEMA_VERSION}") in err  # fmt: skip


def test_once_prints_the_dashboard_with_the_missing_motor(
    capsys: pytest.CaptureFixture[str],
) -> None:
    port, stop = free_port(), threading.Event()
    with FakeRobot(port, "rig") as robot:
        feeder = feed(robot, walk_records(2000, SNAPSHOT_CONFIG), stop)
        try:
            rc = cli.main(["monitor", "--once", "--duration", "20", "--robot", "rig",
                           "--connect", endpoint(port)])  # fmt: skip
        finally:
            stop.set()
            feeder.join()
    out = capsys.readouterr().out
    assert rc == 0
    assert "receiving strider/rig/telemetry" in out
    assert "MISSING" in next(line for line in out.splitlines() if " right_elbow " in line)


def test_the_live_dashboard_runs_for_its_duration_and_shows_records() -> None:
    port, stop = free_port(), threading.Event()
    console = Console(file=io.StringIO(), width=120, force_terminal=False, color_system=None)
    with FakeRobot(port) as robot:
        feeder = feed(robot, walk_records(4000), stop)  # up to 20 s, stopped below
        try:
            rc = monitor_live(MonitorOptions(connect=(endpoint(port),), duration_s=3.0), console)
        finally:
            stop.set()
            feeder.join()
    text = console.file.getvalue()
    assert rc == 0
    assert "Strider monitor" in text and "right_hip_yaw" in text


def test_the_live_dashboard_without_a_publisher_shows_the_waiting_line() -> None:
    port = free_port()
    console = Console(file=io.StringIO(), width=120, force_terminal=False, color_system=None)
    assert monitor_live(MonitorOptions(connect=(endpoint(port),), duration_s=0.5), console) == 0
    assert f"waiting for telemetry on strider/strider/telemetry at tcp/127.0.0.1:{port}" in (
        console.file.getvalue()
    )


def test_live_plot_keeps_a_bounded_window_and_draws_footholds() -> None:
    schema = TelemetrySchema()
    plot = LivePlot(Figure(), window_s=1.0, rate_hz=200.0)
    assert plot.add((schema, data) for data in walk_records(600)) == 600
    plot.draw()
    assert plot.point_count() == 200  # the last second only
    x, y = plot.lines[("dcm_in_world_m", "top")].get_data()
    assert len(x) == len(y) == 200
    assert len(plot._drawn_footholds) == 4  # next footholds of steps 0..3 in 3 s


def test_once_and_plot_do_not_go_together(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["monitor", "--once", "--plot"]) == 2
    assert "--once and --plot" in capsys.readouterr().err


def test_the_live_plots_run_beside_the_dashboard(monkeypatch: pytest.MonkeyPatch) -> None:
    import matplotlib.pyplot as plt

    monkeypatch.setattr(plt, "show", lambda **kwargs: None)  # no window in the test
    previous = plt.get_backend()
    plt.switch_backend("Agg")
    port, stop = free_port(), threading.Event()
    console = Console(file=io.StringIO(), width=120, force_terminal=False, color_system=None)
    try:
        with FakeRobot(port) as robot:
            feeder = feed(robot, walk_records(4000), stop)
            try:
                options = MonitorOptions(connect=(endpoint(port),), duration_s=3.0, plot=True)
                assert monitor_live(options, console) == 0
            finally:
                stop.set()
                feeder.join()
        figure = plt.gcf()
        lines = [line for ax in figure.axes for line in ax.get_lines()]
        assert lines and max(len(line.get_xdata()) for line in lines) > 0
    finally:
        plt.ioff()  # the monitor turned interactive mode on
        plt.close("all")
        plt.switch_backend(previous)
    assert "right_hip_yaw" in console.file.getvalue()
