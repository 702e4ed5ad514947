"""Configuration of the bus master: frozen dataclasses with SI defaults.

Every figure the wire-time model and the start-up use is here, with its unit in its name.
``BusMasterConfig()`` is the configuration for Strider on its three chains.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from firmware_py.busmaster.errors import BusMasterConfigError

ReadBlock = Literal["direct", "indirect"]
READ_BLOCKS: tuple[str, ...] = ("direct", "indirect")


@dataclass(frozen=True)
class BusMasterConfig:
    """How the bus master talks to its chains.

    Attributes:
        baud_bps: line rate for the wire-time model [bit/s]; ``None`` (default): the rate the
            motors' Baud Rate register selects, read at start-up (so timeouts always follow
            the real wire).
        return_delay_s: Return Delay Time written to every motor at start-up [s] (0: reply at
            once; the factory 500 us would add 0.5 ms per motor to every Sync Read).
        read_block: ``"direct"`` reads the model's present block (PRO-R 611..622 with its
            2-byte gap, P series 574..583); ``"indirect"`` maps PRO-R position, velocity and
            current through Indirect Address 1..10 at start-up and reads Indirect Data
            (10 bytes instead of 12; a model without that block is a configuration error).
        reply_margin_s: slack added to every cycle's Sync Read timeout for the adapter, the OS
            and the emulator process [s] (a USB adapter gets at least twice its latency timer).
        turnaround_s: processing time budgeted per responding motor, before its return
            delay [s] (undocumented for PRO).
        current_limit_scale: Torque Limit (PRO-R) / Current Limit (P series) written at
            start-up, as a multiple of the joint's rated current (description effort [N m]
            over the model's torque constant [N m/A]); capped at the item's maximum.
        position_limits: write Min/Max Position Limit from the description's joint limits.
        startup_margin_s: reply slack of the start-up exchanges (ping, read, write) [s].
        startup_attempts: tries of a start-up exchange that got no or a corrupt reply.
        max_latency_timer_ms: highest FTDI latency timer accepted for closed-loop control [ms].
        request_ahead: send each cycle's Sync Read requests right after the previous cycle's
            Sync Write, so the chains answer while the runtime waits for its next deadline and
            the cycle only collects the replies (the measurements are then older by the time
            from the end of one cycle to the start of the next). ``None``: the application
            chooses (on in real time, where the wait would otherwise be spent inside the
            cycle; off in lockstep, where replies are instant).
    """

    baud_bps: int | None = None
    return_delay_s: float = 0.0
    read_block: ReadBlock = "direct"
    reply_margin_s: float = 0.0015
    turnaround_s: float = 50e-6
    current_limit_scale: float = 1.0
    position_limits: bool = True
    startup_margin_s: float = 0.02
    startup_attempts: int = 3
    max_latency_timer_ms: int = 1
    request_ahead: bool | None = None

    def __post_init__(self) -> None:
        if self.baud_bps is not None and (
            isinstance(self.baud_bps, bool)
            or not isinstance(self.baud_bps, int)
            or self.baud_bps <= 0
        ):
            raise BusMasterConfigError(f"BusMasterConfig.baud_bps: {self.baud_bps!r} is not > 0")
        if self.read_block not in READ_BLOCKS:
            raise BusMasterConfigError(
                f"BusMasterConfig.read_block: {self.read_block!r} is not one of {READ_BLOCKS}"
            )
        if not 0.0 <= self.return_delay_s <= 508e-6:
            raise BusMasterConfigError(
                f"BusMasterConfig.return_delay_s: {self.return_delay_s} s outside 0..508e-6"
            )
        for name in ("reply_margin_s", "turnaround_s", "startup_margin_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise BusMasterConfigError(f"BusMasterConfig.{name}: {value} is not >= 0")
        if not (math.isfinite(self.current_limit_scale) and self.current_limit_scale > 0.0):
            raise BusMasterConfigError(
                f"BusMasterConfig.current_limit_scale: {self.current_limit_scale} is not > 0"
            )
        if self.startup_attempts < 1:
            raise BusMasterConfigError(
                f"BusMasterConfig.startup_attempts: {self.startup_attempts} is not >= 1"
            )
        if self.max_latency_timer_ms < 0:
            raise BusMasterConfigError(
                f"BusMasterConfig.max_latency_timer_ms: {self.max_latency_timer_ms} is not >= 0"
            )
