"""``strider monitor``: the live terminal dashboard of a robot's telemetry.

The dashboard is redrawn ``refresh_hz`` times a second (rich ``Live``) from the newest record
only: whatever arrived in between is dropped, never queued (:meth:`TelemetrySubscriber.latest`).
Until a record arrives the screen says where it is waiting; a record of another schema version
is named with both versions. ``--once`` prints one dashboard as plain text and exits: 0 with a
record, 1 on a schema mismatch or when nothing arrived within the wait. ``--plot`` adds the
live matplotlib plots (:class:`~host.live_plot.LivePlot`), fed with every record.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TextIO

from rich.console import Console
from rich.live import Live

from host.dashboard import dashboard_text, render_dashboard
from host.subscriber import TelemetrySubscriber
from host.zenoh_session import DEFAULT_ENDPOINT
from protocol.telemetry import decode

ONCE_WAIT_S = 10.0
"""How long ``--once`` waits for a record without ``--duration`` [s]."""


@dataclass(frozen=True)
class MonitorOptions:
    """Where to watch and for how long (``duration_s`` None: until Ctrl-C) [s, Hz]."""

    robot: str = "strider"
    connect: tuple[str, ...] = (DEFAULT_ENDPOINT,)
    listen: tuple[str, ...] = ()
    once: bool = False
    duration_s: float | None = None
    plot: bool = False
    refresh_hz: float = 10.0
    width: int = 120


def _subscriber(options: MonitorOptions, capacity: int) -> TelemetrySubscriber:
    return TelemetrySubscriber(options.robot, options.connect, options.listen, capacity)


def monitor_once(
    options: MonitorOptions, out: TextIO, say: Callable[[str], None],
    stop: threading.Event | None = None,
) -> int:  # fmt: skip
    """Wait (bounded) for one record, print its dashboard to ``out``; the exit code."""
    stop = stop or threading.Event()
    wait_s = options.duration_s if options.duration_s is not None else ONCE_WAIT_S
    with _subscriber(options, capacity=64) as sub:
        deadline = time.monotonic() + wait_s
        said = ""
        while True:
            newest = sub.latest()
            stats = sub.stats()
            if newest is not None:
                record = decode(*newest)
                out.write(dashboard_text(record, stats, width=options.width))
                return 0
            if stats.refused and stats.status != said:
                say(stats.status)  # a schema mismatch (or a malformed record): say which
                return 1
            if stats.status != said:
                say(stats.status)
                said = stats.status
            if time.monotonic() >= deadline or stop.wait(0.05):
                say(f"no telemetry on {sub.key} at {sub.where} within {wait_s:g} s")
                return 1


def monitor_live(
    options: MonitorOptions, console: Console, stop: threading.Event | None = None
) -> int:
    """Run the live dashboard until ``duration_s`` is over, ``stop`` is set or Ctrl-C."""
    stop = stop or threading.Event()
    period_s = 1.0 / options.refresh_hz
    plot = None
    if options.plot:
        import matplotlib.pyplot as plt

        from host.live_plot import LivePlot

        plt.ion()
        plot = LivePlot()
        plt.show(block=False)
    record = None
    with _subscriber(options, capacity=4096 if plot else 256) as sub, Live(
        console=console, auto_refresh=False, transient=False
    ) as live:
        end = None if options.duration_s is None else time.monotonic() + options.duration_s
        try:
            while True:
                tick = time.monotonic()
                if plot is not None:
                    batch = sub.poll()
                    plot.add(batch)
                    newest = batch[-1] if batch else None
                else:
                    newest = sub.latest()
                if newest is not None:
                    record = decode(*newest)
                live.update(render_dashboard(record, sub.stats()), refresh=True)
                if stop.is_set() or (end is not None and time.monotonic() >= end):
                    break  # after one frame at least, so a short run still shows something
                if plot is not None:
                    plot.draw()
                    plt.pause(max(period_s - (time.monotonic() - tick), 0.001))
                else:
                    stop.wait(max(period_s - (time.monotonic() - tick), 0.0))
        except KeyboardInterrupt:
            pass  # Ctrl-C is how a live monitor is left
    return 0
