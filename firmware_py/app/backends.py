"""Where the application's bytes and time come from: lockstep simulation or serial ports.

* :class:`SimBackend` — in-process lockstep. The caller (``tools/run_sim.py``, which may
  import the simulator; ``firmware_py`` may not) passes one :class:`protocol.transport.Transport`
  per chain, the CAN bus spec of the sensors (``virtual:CHANNEL``) and the simulator's
  ``advance(dt_ns)``: the clock is a :class:`~firmware_py.runtime.clock.SimClock` that steps the
  world at every cycle.
* :class:`PortsBackend` — real time: one serial port per chain (``/dev/ttyUSB0``, a pty of
  ``strider sim serve``), a CAN spec such as ``slcan:/dev/ttyACM0``, the
  :class:`~firmware_py.runtime.wall_clock.WallClock`. The ports are opened here and closed in
  :meth:`PortsBackend.close`; each USB adapter's FTDI latency timer is checked and widens the
  reply margin.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from firmware_py.app.config import AppConfig
from firmware_py.bus import SerialTransport, latency_report, read_latency_timer, reply_margin_s
from firmware_py.bus.errors import BusError
from firmware_py.busmaster import MotorProblem
from firmware_py.runtime.clock import Clock, SimClock
from firmware_py.runtime.realtime import configure_realtime
from firmware_py.runtime.wall_clock import WallClock
from protocol.transport import Transport

#: Line rate a port is opened at when the configuration names none [bit/s]: Strider's chains
#: (and the simulator's) run at 4 Mbit/s (a pty ignores it).
DEFAULT_PORT_BAUD_BPS = 4_000_000


@dataclass
class SimBackend:
    """Lockstep: the simulator's transports, CAN spec and ``advance(dt_ns)``."""

    transports: Sequence[Transport]
    can_spec: str
    advance: Callable[[int], None]
    name: str = "sim"
    lines: list[str] = field(default_factory=list)
    problems: list[MotorProblem] = field(default_factory=list)

    def clock(self, config: AppConfig) -> Clock:
        return SimClock(config.run.period_ns, advance=self.advance)

    def enter_realtime(self, config: AppConfig) -> str | None:
        """Nothing in lockstep: simulated time needs no scheduling guarantees."""
        return None

    #: Replies are instant in lockstep: reading at the start of the cycle costs nothing.
    request_ahead = False

    def open(self, config: AppConfig, chains: Sequence[str]) -> tuple[list[Transport], float]:
        """The transports, and the reply margin to use [s]."""
        return list(self.transports), config.bus.reply_margin_s

    def close(self) -> None:
        """Nothing: the caller owns the simulator and its transports."""


@dataclass
class PortsBackend:
    """Real time on serial ports (``ports`` one per chain, description order) and a CAN spec."""

    ports: Sequence[str]
    can_spec: str
    name: str = "ports"
    lines: list[str] = field(default_factory=list)
    problems: list[MotorProblem] = field(default_factory=list)
    _opened: list[SerialTransport] = field(default_factory=list)

    #: In real time the chains answer while the runtime sleeps to its next deadline.
    request_ahead = True

    def clock(self, config: AppConfig) -> Clock:
        return WallClock(config.run.period_ns, round(config.run.spin_s * 1e9))

    def enter_realtime(self, config: AppConfig) -> str | None:
        """The ``[realtime]`` settings for the calling thread (the loop's), just before the
        loop: scheduling policy and CPU affinity are per thread on Linux and inherited by the
        threads started later, so the telemetry publisher's thread and Zenoh's own, started
        before, stay ordinary threads that the loop preempts (they inherited SCHED_FIFO and
        the loop's CPU before: a subscriber connecting made the loop 37 ms late). The
        operator's line."""
        return configure_realtime(config.realtime).message

    def open(self, config: AppConfig, chains: Sequence[str]) -> tuple[list[Transport], float]:
        """Open every port; the reply margin widened for slow USB adapters [s].

        A latency timer above ``bus.max_latency_timer_ms`` is a start-up problem (named with
        its fix) unless the run is read-only.
        """
        baud = config.bus.baud_bps or DEFAULT_PORT_BAUD_BPS
        margin = config.bus.reply_margin_s
        for chain, port in zip(chains, self.ports, strict=True):
            transport = SerialTransport(port, baud)
            self._opened.append(transport)
            low = transport.try_low_latency()
            try:
                timer = read_latency_timer(port)
            except BusError as exc:
                self.problems.append(MotorProblem(chain, None, "", str(exc)))
                continue
            if timer is None:
                self.lines.append(f"chain {chain}: {port} (no FTDI latency timer: pty or socket)")
                continue
            self.lines.append(f"chain {chain}: {latency_report(timer)}; low latency {low}")
            margin = max(margin, reply_margin_s(timer, config.bus.reply_margin_s))
            limit = config.bus.max_latency_timer_ms
            if timer.latency_ms > limit and not config.run.read_only:
                self.problems.append(
                    MotorProblem(
                        chain,
                        None,
                        "",
                        f"{port}: FTDI latency timer {timer.latency_ms} ms > {limit} ms: "
                        f"echo 1 > {timer.path} (closed-loop control refused)",
                    )
                )
        return list(self._opened), margin

    def close(self) -> None:
        """Close every port opened."""
        for transport in self._opened:
            transport.close()
        self._opened.clear()
