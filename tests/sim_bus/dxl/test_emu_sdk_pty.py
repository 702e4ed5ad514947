"""ROBOTIS's own SDK (``dynamixel_sdk`` 4.1.0) against the emulator's ptys.

A :class:`sim_bus.dxl.BusServer` thread serves two chains (PRO-R IDs 1-3, P series IDs 4-6);
the SDK opens each pty as a serial port, exactly as it would ``/dev/ttyUSB0``. The expected
values come from the control tables: initial values, and Present Position =
round(angle * resolution / 2 pi) for joints placed at known angles (torque off, at rest, no
current noise).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import dynamixel_sdk as sdk
import pytest

from protocol import tables
from sim_bus.dxl import BusServer, DeviceConfig, build_chains, parse_motors

ANGLES = {1: 0.5, 2: -1.25, 3: 2.0, 4: -0.75, 5: 1.5, 6: 0.1}
NEG = -131073  # 0xFFFDFFFF: little-endian FF FF FD FF needs byte stuffing
OK = sdk.COMM_SUCCESS


def u32(value: int) -> int:
    return value & 0xFFFFFFFF


def s32(value: int) -> int:
    return value - (1 << 32) if value & 0x80000000 else value


def ticks(model: str, dxl_id: int) -> int:
    return round(ANGLES[dxl_id] * tables.model(model).resolution / (2 * math.pi))


class Sdk:
    def __init__(self, path: str) -> None:
        self.port = sdk.PortHandler(path)
        assert self.port.openPort()
        assert self.port.setBaudRate(1_000_000)
        self.ph = sdk.PacketHandler(2.0)


@pytest.fixture(scope="module")
def ports() -> Iterator[tuple[Sdk, Sdk]]:
    spec = parse_motors("H54-200-S500-R:1-3;PH54-200-S500-R:4-6")
    chains = build_chains(spec, seed=3, config=DeviceConfig(current_noise_a=0.0))
    for chain in chains:
        for device in chain.devices:
            device.joint.reset(ANGLES[device.dxl_id])
            device.boot()  # Goal Position = Present Position, as at power-on
    server = BusServer(chains, poll_s=0.002).start()
    pro, p = Sdk(server.addresses[0]), Sdk(server.addresses[1])
    yield pro, p
    pro.port.closePort()
    p.port.closePort()
    server.stop()


def test_ping_every_motor(ports: tuple[Sdk, Sdk]) -> None:
    pro, p = ports
    for bus, ids, number in ((pro, (1, 2, 3), 54024), (p, (4, 5, 6), 2020)):
        for dxl_id in ids:
            assert bus.ph.ping(bus.port, dxl_id) == (number, OK, 0)
    assert pro.ph.ping(pro.port, 9)[1] == sdk.COMM_RX_TIMEOUT


def test_read_and_write_items_of_every_size(ports: tuple[Sdk, Sdk]) -> None:
    pro, _ = ports
    ph, port = pro.ph, pro.port
    assert ph.read1ByteTxRx(port, 1, 9) == (250, OK, 0)  # Return Delay Time
    assert ph.read2ByteTxRx(port, 1, 30) == (620, OK, 0)  # Torque Limit
    assert ph.read4ByteTxRx(port, 1, 32) == (17000, OK, 0)  # Velocity Limit
    assert ph.write1ByteTxRx(port, 1, 563, 77) == (OK, 0)  # LED Red
    assert ph.write2ByteTxRx(port, 1, 604, 0xFF9C) == (OK, 0)  # Goal Torque -100
    assert ph.write4ByteTxRx(port, 1, 596, u32(NEG)) == (OK, 0)  # sent unstuffed by the SDK
    assert ph.read1ByteTxRx(port, 1, 563) == (77, OK, 0)
    assert ph.read2ByteTxRx(port, 1, 604) == (0xFF9C, OK, 0)
    assert ph.read4ByteTxRx(port, 1, 596) == (u32(NEG), OK, 0)  # reply stuffed, SDK unstuffs
    assert ph.read4ByteTxRx(port, 1, 611) == (u32(ticks("H54-200-S500-R", 1)), OK, 0)
    assert ph.write2ByteTxRx(port, 1, 604, 621) == (OK, 6)  # Data Limit: Torque Limit 620


def test_group_sync_write_and_sync_read(ports: tuple[Sdk, Sdk]) -> None:
    pro, _ = ports
    goals = {1: NEG, 2: 100000, 3: -5}
    write = sdk.GroupSyncWrite(pro.port, pro.ph, 596, 4)
    for dxl_id, goal in goals.items():
        assert write.addParam(dxl_id, list(u32(goal).to_bytes(4, "little")))
    assert write.txPacket() == OK
    read = sdk.GroupSyncRead(pro.port, pro.ph, 596, 4)
    for dxl_id in goals:
        read.addParam(dxl_id)
    assert read.txRxPacket() == OK
    assert {i: s32(read.getData(i, 596, 4)) for i in goals} == goals
    block = sdk.GroupSyncRead(pro.port, pro.ph, 611, 12)
    for dxl_id in (1, 2, 3):
        block.addParam(dxl_id)
    assert block.txRxPacket() == OK
    for dxl_id in (1, 2, 3):
        assert s32(block.getData(dxl_id, 611, 4)) == ticks("H54-200-S500-R", dxl_id)
        assert block.getData(dxl_id, 615, 4) == 0  # at rest
        assert block.getData(dxl_id, 621, 2) == 0  # torque off: no current


def test_group_bulk_write_and_bulk_read(ports: tuple[Sdk, Sdk]) -> None:
    pro, _ = ports
    write = sdk.GroupBulkWrite(pro.port, pro.ph)
    assert write.addParam(1, 563, 1, [201])
    assert write.addParam(2, 596, 4, list(u32(NEG).to_bytes(4, "little")))
    assert write.addParam(3, 604, 2, [0x38, 0xFF])  # Goal Torque -200
    assert write.txPacket() == OK
    read = sdk.GroupBulkRead(pro.port, pro.ph)
    assert read.addParam(1, 563, 1)
    assert read.addParam(2, 596, 4)
    assert read.addParam(3, 604, 2)
    assert read.txRxPacket() == OK
    assert read.getData(1, 563, 1) == 201
    assert s32(read.getData(2, 596, 4)) == NEG
    assert read.getData(3, 604, 2) == 0xFF38
    present = sdk.GroupBulkRead(pro.port, pro.ph)
    assert present.addParam(1, 611, 4) and present.addParam(2, 625, 1)
    assert present.txRxPacket() == OK
    assert s32(present.getData(1, 611, 4)) == ticks("H54-200-S500-R", 1)
    assert present.getData(2, 625, 1) == 25  # Present Temperature at ambient


def test_fast_sync_read_on_p_series(ports: tuple[Sdk, Sdk]) -> None:
    _, p = ports
    read = sdk.GroupSyncRead(p.port, p.ph, 574, 10)
    for dxl_id in (4, 5, 6):
        read.addParam(dxl_id)
    assert read.fastSyncRead() == OK
    for dxl_id in (4, 5, 6):
        assert read.getData(dxl_id, 574, 2) == 0
        assert read.getData(dxl_id, 576, 4) == 0
        assert s32(read.getData(dxl_id, 580, 4)) == ticks("PH54-200-S500-R", dxl_id)
    assert read.txRxPacket() == OK  # the ordinary Sync Read agrees
    assert s32(read.getData(6, 580, 4)) == ticks("PH54-200-S500-R", 6)
