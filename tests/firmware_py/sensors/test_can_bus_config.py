"""Bus specs of the sensor reader: parsing, the multicast ban, errors naming the spec."""

from __future__ import annotations

import can
import pytest

from firmware_py.errors import FirmwareError
from firmware_py.sensors import (
    CanBusConfig,
    CanSensorReader,
    ReaderConfig,
    SensorBusError,
    open_bus,
    parse_bus_spec,
)


@pytest.mark.parametrize(
    ("spec", "interface", "channel"),
    [
        ("virtual:strider0", "virtual", "strider0"),
        ("slcan:/dev/ttyACM0", "slcan", "/dev/ttyACM0"),
        ("slcan:/dev/ttyACM0@115200", "slcan", "/dev/ttyACM0@115200"),
        (" socketcan:can0 ", "socketcan", "can0"),
    ],
)
def test_specs_split_at_the_first_colon(spec: str, interface: str, channel: str) -> None:
    config = parse_bus_spec(spec, bitrate_bps=500_000)
    assert (config.interface, config.channel, config.bitrate_bps) == (interface, channel, 500_000)
    assert config.spec == f"{interface}:{channel}"


@pytest.mark.parametrize("spec", ["virtual", ":strider0", "virtual:", ""])
def test_incomplete_specs_are_refused(spec: str) -> None:
    with pytest.raises(SensorBusError):
        parse_bus_spec(spec)


def test_udp_multicast_is_refused() -> None:
    with pytest.raises(SensorBusError, match="udp_multicast"):
        parse_bus_spec("udp_multicast:239.74.163.2")


def test_a_bus_that_cannot_open_names_its_spec() -> None:
    with pytest.raises(SensorBusError, match="slcan:/nonexistent/tty") as exc:
        open_bus(CanBusConfig("slcan", "/nonexistent/tty"))
    assert isinstance(exc.value, FirmwareError)
    with pytest.raises(SensorBusError, match="no_such_interface"):
        open_bus(parse_bus_spec("no_such_interface:x"))


def test_reader_config_is_checked() -> None:
    with pytest.raises(SensorBusError, match="stale_after_cycles"):
        ReaderConfig(stale_after_cycles=-1)
    with pytest.raises(SensorBusError, match="max_frames_per_cycle"):
        ReaderConfig(max_frames_per_cycle=0)


def test_reader_opened_from_a_config_owns_and_closes_its_bus() -> None:
    reader = CanSensorReader.open(parse_bus_spec("virtual:test-config-owned"))
    assert reader.update(0) == 0
    reader.close()
    with pytest.raises(can.CanOperationError, match="closed"):
        reader.bus.recv(0)
