"""Configuration of the application: frozen dataclasses with SI defaults.

``AppConfig()`` runs Strider: bus master, CAN sensor reader, safety, executive, telemetry and
the run sequence. A TOML file overrides any field (:mod:`firmware_py.app.config_file`, one
table per section: ``[bus]``, ``[safety]``, ``[executive]``, ``[sensors]``, ``[telemetry]``,
``[run]``, ``[realtime]``), then command-line flags override that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from firmware_py.busmaster import BusMasterConfig
from firmware_py.errors import FirmwareError
from firmware_py.runtime.executive import ExecutiveConfig
from firmware_py.runtime.fault_monitor import SafetyConfig
from firmware_py.runtime.realtime import RealtimeConfig
from firmware_py.sensors import ReaderConfig

#: Zenoh's usual port, on loopback: where telemetry listens unless told otherwise.
DEFAULT_ZENOH_LISTEN = "tcp/127.0.0.1:7447"


class AppConfigError(FirmwareError, ValueError):
    """The application's configuration is wrong (names the file, section and key)."""


@dataclass(frozen=True)
class TelemetryConfig:
    """Telemetry records and their publisher.

    Attributes:
        enabled: publish the records on Zenoh (the records are written to the ring anyway).
        listen, connect: Zenoh endpoints, loopback only (``tcp/127.0.0.1:PORT``).
        robot: the robot name in the key ``strider/<robot>/telemetry``.
        ring_slots: records the ring between the loop and the publisher holds.
    """

    enabled: bool = True
    listen: tuple[str, ...] = (DEFAULT_ZENOH_LISTEN,)
    connect: tuple[str, ...] = ()
    robot: str = "strider"
    ring_slots: int = 256

    def __post_init__(self) -> None:
        if self.ring_slots < 2:
            raise AppConfigError(f"telemetry.ring_slots: {self.ring_slots} is not >= 2")


@dataclass(frozen=True)
class RunConfig:
    """The run itself.

    Attributes:
        period_s: control period [s] (200 Hz).
        spin_s: the wall clock's spin before each deadline [s] (real time only).
        duration_s: stop (operator stop: damping, then torque off) after this long [s];
            ``None`` runs until SIGINT / SIGTERM.
        read_only: read the buses, never write a motor (no configuration, never torque).
        check_cycles: consecutive cycles with every motor answering and every sensor fresh
            before CHECK -> READY.
        check_timeout_s: CHECK gives up (CHECKS_FAILED -> OFF) after this long [s].
        current_fault_margin: a measured current beyond this multiple of the motor's current
            limit is a CURRENT_LIMIT fault (the goal is clamped at 1x; noise needs room) [-].
        stats_cycles: cycles whose timing the summary keeps (the latest, for long runs).
        can_bitrate_bps: the CAN sensor bus bit rate [bit/s].
    """

    period_s: float = 0.005
    spin_s: float = 0.0003
    duration_s: float | None = None
    read_only: bool = False
    check_cycles: int = 10
    check_timeout_s: float = 5.0
    current_fault_margin: float = 1.25
    stats_cycles: int = 720_000
    can_bitrate_bps: int = 1_000_000

    def __post_init__(self) -> None:
        positive = ("period_s", "check_timeout_s", "current_fault_margin")
        for name in positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise AppConfigError(f"run.{name}: {value} is not > 0")
        if not 0.0 <= self.spin_s < self.period_s:
            raise AppConfigError(f"run.spin_s: {self.spin_s} not in [0, period_s)")
        if self.duration_s is not None and not (
            math.isfinite(self.duration_s) and self.duration_s > 0.0
        ):
            raise AppConfigError(f"run.duration_s: {self.duration_s} is not > 0")
        for name in ("check_cycles", "stats_cycles", "can_bitrate_bps"):
            if getattr(self, name) < 1:
                raise AppConfigError(f"run.{name}: {getattr(self, name)} is not >= 1")
        if self.current_fault_margin < 1.0:
            raise AppConfigError(f"run.current_fault_margin: {self.current_fault_margin} < 1")

    @property
    def period_ns(self) -> int:
        """The control period [ns]."""
        return round(self.period_s * 1e9)


@dataclass(frozen=True)
class AppConfig:
    """Everything the application is built from (see the module docstring)."""

    bus: BusMasterConfig = field(default_factory=BusMasterConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig)
    executive: ExecutiveConfig = field(default_factory=ExecutiveConfig)
    sensors: ReaderConfig = field(default_factory=ReaderConfig)
    telemetry: TelemetryConfig = field(default_factory=TelemetryConfig)
    run: RunConfig = field(default_factory=RunConfig)
    realtime: RealtimeConfig = field(default_factory=RealtimeConfig)
