"""The chain's hot-path shortcuts (sim_bus.dxl.fastpath) give what the general code gives."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from protocol import dxl
from sim_bus.dxl import Device, DeviceConfig, build_chains, parse_motors
from sim_bus.dxl.fastpath import ChainParser, decode_command, status_bytes
from sim_bus.dxl.memory import ControlMemory

PARAMETERS = ("mode", "torque_on", "i_limit", "goal_i", "i_cap", "v_limit", "goal_w", "prof_v")
PARAMETERS += ("prof_a", "v_cap", "homing", "goal_rad", "kvp", "kvi", "kpp", "kpi", "kpd", "pwm")
PARAMETERS += ("pwm_limit", "temp_limit", "volt_range", "moving_threshold")

PACKETS = [
    dxl.build_ping(1),
    dxl.build_read(2, 611, 12),
    dxl.build_write(1, 604, b"\x10\x00"),
    dxl.build_write(3, 604, b"\xff\xff\xfd"),  # stuffed body
    dxl.build_write(3, 604, b"\xff\xff\xfd", stuff=False),  # the Python SDK's raw body
    dxl.build_sync_read(611, 12, [1, 2, 3]),
    dxl.build_sync_write(604, 2, [(1, b"\x01\x00"), (2, b"\xff\xff")]),
    dxl.build_status(1, 0, b"\x01\x02"),
    dxl.build_fast_reply([(1, 0, b"\x01\x02")]),
]


def stream() -> st.SearchStrategy[list[bytes]]:
    """Chunks of packets, corrupted packets and garbage."""
    packet = st.sampled_from(PACKETS)
    corrupt = st.tuples(packet, st.integers(0, 63), st.integers(1, 255)).map(
        lambda t: bytes(b ^ t[2] if i == t[1] % len(t[0]) else b for i, b in enumerate(t[0]))
    )
    piece = st.one_of(packet, packet, corrupt, st.binary(max_size=12))
    return st.lists(st.lists(piece, max_size=4).map(b"".join), max_size=6)


@settings(max_examples=300, derandomize=True, deadline=None)
@given(stream(), st.booleans())
def test_chain_parser_matches_the_stream_parser(chunks: list[bytes], cut: bool) -> None:
    fast, general = ChainParser(), dxl.StreamParser()
    pieces = [half for c in chunks for half in (c[: len(c) // 2], c[len(c) // 2 :])]
    pieces = pieces if cut else chunks
    for chunk in pieces:
        assert fast.feed(chunk) == general.feed(chunk)
        if cut:
            packet = next((p for p in PACKETS if p in chunk), None)
            if packet is not None:  # a remembered packet is recognised by its bytes
                fast.remember(dxl.decode_packet(packet), "command")  # type: ignore[arg-type]
    assert fast.flush() == general.flush()
    assert fast.stats == general.stats and fast.buffered == general.buffered == 0


def test_remembered_packets_are_returned_as_known() -> None:
    parser = ChainParser()
    (packet,) = parser.feed(PACKETS[5])
    parser.remember(packet, "decoded")
    assert parser.feed(PACKETS[5]) == [packet] and parser.known[packet.raw] == (packet, "decoded")
    assert parser.stats.packets == 2


@settings(max_examples=300, derandomize=True, deadline=None)
@given(
    dxl_id=st.sampled_from([1, 7, dxl.BROADCAST_ID]),
    params=st.one_of(
        st.binary(max_size=24),
        st.tuples(st.integers(0, 3), st.lists(st.integers(0, 255), max_size=8)).map(
            lambda t: bytes([0x5C, 0x02, t[0], 0]) + bytes(t[1])
        ),
    ),
)
def test_sync_write_decoding_matches_decode_instruction(dxl_id: int, params: bytes) -> None:
    packet = dxl.decode_packet(dxl.build_instruction(dxl_id, 0x83, params))
    try:
        expected: object = dxl.decode_instruction(packet)
    except dxl.MalformedPacketError as exc:
        with pytest.raises(type(exc)):
            decode_command(packet)
    else:
        assert decode_command(packet) == expected


@settings(max_examples=300, derandomize=True, deadline=None)
@given(st.integers(0, 252), st.integers(0, 255), st.binary(max_size=40))
def test_status_bytes_match_build_status(dxl_id: int, error: int, data: bytes) -> None:
    assert status_bytes(dxl_id, error, data) == dxl.build_status(dxl_id, error, data)
    assert status_bytes(dxl_id, error, b"\xff\xff\xfd" + data) == dxl.build_status(
        dxl_id, error, b"\xff\xff\xfd" + data
    )


def test_status_bytes_refuse_what_build_status_refuses() -> None:
    for args in [(253, 0, b""), (1, 256, b""), (1, 0, bytes(1030))]:
        with pytest.raises(dxl.DxlArgumentError):
            dxl.build_status(*args)
        with pytest.raises(dxl.DxlArgumentError):
            status_bytes(*args)


def general_write(
    device: Device, memory: ControlMemory, address: int, data: bytes
) -> tuple[int, bytes]:
    """What the general rules give (``plan_write``), on ``memory``, a copy of the device's."""
    memory.data[:] = device.memory.data
    before = bytes(device.memory.data)
    error, plan = device._plan(address, data)  # the general path, nothing stored
    assert bytes(device.memory.data) == before
    if not error:
        memory.commit(plan)
    return error, bytes(memory.data)


@pytest.mark.parametrize("model", ["H54-200-S500-R", "PH54-200-S500-R"])
def test_whole_item_writes_match_the_general_rules(model: str) -> None:
    rng = random.Random(4)
    device = Device(model, 1, config=DeviceConfig(current_noise_a=0.0))
    shadow = ControlMemory(device.model, firmware=0, undefined_read="zeros")
    items = [it for it in device.model.table if it.address in device.memory.slots]
    errors = set()
    for _ in range(3000):
        item = rng.choice(items)
        value = rng.choice([item.min, item.max, item.initial or 0, rng.randint(item.min, item.max)])
        if item.name in ("id", "baud_rate", "status_return_level"):
            continue  # keep the device addressable
        data = item.encode(value) if rng.random() < 0.7 else rng.randbytes(item.size)
        expected_error, expected_memory = general_write(device, shadow, item.address, data)
        outcome = device.write(item.address, data)
        assert outcome.error & 0x7F == expected_error, item.name
        assert bytes(device.memory.data) == expected_memory, item.name
        errors.add(expected_error)
        if rng.random() < 0.05:
            device.write(device.model.item("torque_enable").address, b"\x01")
        if rng.random() < 0.01:
            device.raise_hardware_error(0x20)  # a Shutdown bit: torque off, Enable refused
        if rng.random() < 0.01:
            device.reboot()
    assert errors >= {0, 1, 4, 6, 7}  # OK, Result Fail, Data Range, Data Limit, Access


@pytest.mark.parametrize("model", ["H54-200-S500-R", "PH54-200-S500-R"])
def test_parameters_reloaded_after_a_write_equal_a_full_reload(model: str) -> None:
    rng = random.Random(9)
    device = Device(model, 1, config=DeviceConfig(current_noise_a=0.0))
    motor = device.motor
    items = [it for it in device.model.table if it.writable and it.area == "RAM"]
    items += [device.model.item(n) for n in ("operating_mode", "velocity_limit", "homing_offset")]
    for _ in range(2000):
        item = rng.choice(items)
        if item.name in ("id", "baud_rate", "status_return_level"):
            continue
        if rng.random() < 0.2:
            device.write(device.model.item("torque_enable").address, bytes([rng.randint(0, 1)]))
        device.write(item.address, item.encode(rng.randint(item.min, item.max)))
        device.advance(0.001)  # parameters in use now
        assert motor.version == device.memory.version
        seen = {name: getattr(motor, name) for name in PARAMETERS}
        motor._load()
        assert {name: getattr(motor, name) for name in PARAMETERS} == seen, item.name


def test_listeners_follow_id_baud_and_plugging_changes() -> None:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1,2,3"))
    assert sorted(chain.listeners()) == [1, 2, 3]
    chain.receive(dxl.build_write(2, 7, b"\x09"))  # ID 2 -> 9
    assert sorted(chain.listeners()) == [1, 3, 9]
    assert chain.receive(dxl.build_ping(9)) and not chain.receive(dxl.build_ping(2))
    chain.remove_motor(9)
    assert sorted(chain.listeners()) == [1, 3]
    chain.restore_motor(9)
    chain.device(3).memory.set("baud_rate", 1)  # 57600 bit/s: off this bus
    assert sorted(chain.listeners()) == [1, 9]
    chain.baud_bps = 57_600
    assert sorted(chain.listeners()) == [3]


@pytest.mark.parametrize("model", ["H54-200-S500-R", "PH54-200-S500-R"])
def test_read_reply_is_the_status_the_chain_would_send(model: str) -> None:
    config = DeviceConfig(current_noise_a=0.0, voltage_noise_v=0.0)
    (chain,) = build_chains(parse_motors(f"{model}:1"), config=config)
    device = chain.device(1)
    for address, length in [(611, 12), (574, 10), (0, 3), (890, 40), (1, 2000)]:
        expected = dxl.build_status(1, *_outcome(device.read(address, length)))
        assert device.read_reply(address, length, 1) == expected
    device.raise_hardware_error(0x04)
    assert device.read_reply(0, 2, 1) == dxl.build_status(1, 0x80, device.memory.data[0:2])
    device.memory.set("status_return_level", 0)
    assert device.read_reply(0, 2, 1) is None


def _outcome(outcome: object) -> tuple[int, bytes]:
    return outcome.error, outcome.data  # type: ignore[attr-defined]


def test_present_registers_packed_at_once_equal_one_by_one() -> None:
    config = DeviceConfig(current_noise_a=0.01, voltage_noise_v=0.05)
    one, other = (Device("H54-200-S500-R", 1, config=config) for _ in range(2))
    assert one.motor._block is not None
    other.motor._block = None  # the general packing
    for q in (0.3, -2.0, 1e6, -1e6):  # the last two clip Present Position
        for device in (one, other):
            device.joint.reset(q, q * 0.1)  # type: ignore[attr-defined]
            device.motor.refresh()
        assert one.memory.data == other.memory.data
