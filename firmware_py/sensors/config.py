"""Which CAN bus the sensor reader opens, and how it judges its frames.

A bus is named by a spec ``"<interface>:<channel>"``, split at the first colon:
``"virtual:strider0"`` (in-process), ``"slcan:/dev/ttyACM0"`` (a USB-CAN adapter, or the
simulator's pty), ``"socketcan:can0"``. ``udp_multicast`` is refused: it sends to multicast
addresses outside 127.0.0.0/8, which this project never does.
"""

from __future__ import annotations

from dataclasses import dataclass

import can

from firmware_py.errors import FirmwareError

FORBIDDEN_INTERFACES = frozenset({"udp_multicast"})


class SensorBusError(FirmwareError):
    """The sensor bus is misconfigured or cannot be opened (names the spec or interface)."""


@dataclass(frozen=True)
class CanBusConfig:
    """A python-can bus: interface, channel, bit rate [bit/s].

    ``slcan_sleep_after_open_s`` [s]: python-can waits this long after opening the serial port
    (its default, 2 s, is for adapters that reset on open; a CANable or a pty needs none).
    """

    interface: str = "virtual"
    channel: str = "strider0"
    bitrate_bps: int = 1_000_000
    slcan_sleep_after_open_s: float = 0.0

    def __post_init__(self) -> None:
        if not self.interface or not self.channel:
            raise SensorBusError(f"CAN bus {self.spec!r}: interface and channel must be given")
        if self.interface in FORBIDDEN_INTERFACES:
            raise SensorBusError(
                f"CAN interface {self.interface!r} is not allowed: it sends multicast outside "
                "127.0.0.0/8"
            )
        if self.bitrate_bps <= 0:
            raise SensorBusError(f"CAN bus {self.spec!r}: bit rate {self.bitrate_bps} <= 0")

    @property
    def spec(self) -> str:
        """The ``interface:channel`` string of this bus."""
        return f"{self.interface}:{self.channel}"


def parse_bus_spec(spec: str, bitrate_bps: int = 1_000_000) -> CanBusConfig:
    """``"virtual:strider0"`` -> ``CanBusConfig("virtual", "strider0", bitrate_bps)``."""
    interface, colon, channel = spec.strip().partition(":")
    if not colon:
        raise SensorBusError(f"CAN bus spec {spec!r} is not '<interface>:<channel>'")
    return CanBusConfig(interface.strip(), channel.strip(), bitrate_bps)


def open_bus(config: CanBusConfig) -> can.BusABC:
    """Open the python-can bus of ``config``; SensorBusError naming the spec if it fails."""
    options: dict[str, object] = {}
    if config.interface == "slcan":
        # python-can's slcan reads with the serial port's timeout (1 ms by default) even for
        # recv(0): an empty poll would cost a millisecond of every 5 ms cycle. 0 = never wait.
        options = {"sleep_after_open": config.slcan_sleep_after_open_s, "timeout": 0.0}
    try:
        return can.Bus(
            interface=config.interface,
            channel=config.channel,
            bitrate=config.bitrate_bps,
            **options,
        )
    except (can.CanError, OSError, ValueError, ImportError) as exc:
        raise SensorBusError(f"cannot open CAN bus {config.spec!r}: {exc}") from exc


@dataclass(frozen=True)
class ReaderConfig:
    """How the reader judges its frames.

    ``stale_after_cycles``: a frame is stale once its last good copy is more than this many
    control cycles old (2 = 10 ms at 200 Hz = 5 missed samples at 500 Hz).
    ``max_frames_per_cycle``: most frames one drain handles (17.5 arrive per 5 ms cycle at the
    default rates); the rest wait for the next cycle, so a flood cannot stretch a cycle.
    """

    stale_after_cycles: int = 2
    max_frames_per_cycle: int = 128

    def __post_init__(self) -> None:
        if self.stale_after_cycles < 0:
            raise SensorBusError(f"stale_after_cycles is {self.stale_after_cycles}, not >= 0")
        if self.max_frames_per_cycle < 1:
            raise SensorBusError(f"max_frames_per_cycle is {self.max_frames_per_cycle}, not >= 1")
