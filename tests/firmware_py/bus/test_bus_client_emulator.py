"""DxlClient against the emulator's in-process wire (lockstep, virtual time: no real waiting)."""

from __future__ import annotations

import pytest

from firmware_py.bus import (
    CorruptReplyError,
    DeviceStatusError,
    DxlClient,
    NoReplyError,
    ReplyTiming,
    ValueRangeError,
)
from protocol import dxl, tables
from sim_bus.dxl import Chain, DeviceConfig, InProcessTransport, build_chains, parse_motors

MOTORS = "H54-200-S500-R:1,2,3+PH54-200-S500-R:7"


def make(motors: str = MOTORS, **kwargs: object) -> tuple[Chain, DxlClient]:
    (chain,) = build_chains(parse_motors(motors), seed=1, **kwargs)
    return chain, DxlClient(InProcessTransport(chain), baud_bps=chain.baud_bps)


def test_scan_finds_exactly_the_emulated_motors() -> None:
    _, client = make()
    result = client.scan()
    assert [(r.dxl_id, r.model_name) for r in result.found] == [
        (1, "H54-200-S500-R"),
        (2, "H54-200-S500-R"),
        (3, "H54-200-S500-R"),
        (7, "PH54-200-S500-R"),
    ]
    assert result.errors == []
    assert [r.dxl_id for r in client.broadcast_ping()] == [1, 2, 3, 7]


def test_si_round_trip_on_both_families() -> None:
    chain, client = make()
    raw = client.write_item(1, "goal_position", 0.5)
    assert client.read_item_raw(1, "goal_position") == raw
    assert client.read_item(1, "goal_position") == pytest.approx(0.5, abs=1e-5)
    assert client.write_item(7, "goal_current", 1.2) == 1200  # P series: 1 mA per LSB
    assert client.read_item(7, "goal_current") == pytest.approx(1.2)
    chain.advance(0.01)
    assert client.read_item(2, "present_temperature") == pytest.approx(25.0, abs=5.0)


def test_eeprom_write_with_torque_on_is_the_devices_access_error() -> None:
    _, client = make()
    client.torque(2, True)
    with pytest.raises(DeviceStatusError) as exc:
        client.write_item(2, "return_delay_time", 0.0)
    assert str(exc.value).startswith("ID 2: Access Error (write to EEPROM while torque is on?)")
    assert isinstance(exc.value.status, dxl.AccessError)
    client.torque(2, False)
    client.write_item_raw(2, "return_delay_time", 0)
    assert client.read_item_raw(2, "return_delay_time") == 0


def test_limits_come_from_the_motor() -> None:
    _, client = make()
    client.write_item(1, "max_position_limit", 1.0)
    with pytest.raises(ValueRangeError, match=r"outside -3\.1416\.\.1\.0000 rad"):
        client.write_item(1, "goal_position", 1.5)
    client.write_item(1, "goal_position", 0.9)


def test_corrupted_reply_names_the_id_and_the_bytes() -> None:
    chain, client = make()
    chain.faults.corrupt_reply(3, next_n=1)
    with pytest.raises(CorruptReplyError, match="ID 3: corrupt reply") as exc:
        client.ping(3)
    assert exc.value.dxl_id == 3
    assert exc.value.data  # the received bytes, shown in the message
    assert exc.value.data[:4].hex(" ") in str(exc.value)
    assert client.ping(3).model_number == 54024  # one-shot fault: the bus recovers


def test_dropped_and_late_replies() -> None:
    chain, client = make()
    chain.faults.drop_reply(1, next_n=1)
    with pytest.raises(NoReplyError, match="ID 1: no reply"):
        client.read_item(1, "present_position")
    client.model_of(2)
    chain.faults.delay_reply(2, 0.2, next_n=1)
    with pytest.raises(NoReplyError, match="ID 2"):
        client.read_item_raw(2, "present_position")
    client.transport.advance(0.3)  # the late reply has arrived meanwhile: a stale reply
    assert client.read_item_raw(2, "id") == 2  # not taken for the answer to this request


def test_hardware_alert_is_reported_and_reboot_clears_it() -> None:
    chain, client = make()
    chain.faults.hardware_error(2, 0x20)
    client.ping(2)
    assert 2 in client.alerts
    assert client.hardware_errors(2) == ("overload",)
    with pytest.raises(DeviceStatusError, match="reboot it first"):
        client.torque(2, True)
    client.reboot(2)
    chain.advance(0.01)
    client.torque(2, True)
    assert 2 not in client.alerts


def test_sync_read_in_list_order_and_a_stalled_chain() -> None:
    chain, client = make("H54-200-S500-R:1-3")
    replies = client.sync_read(611, 12, [3, 1, 2])
    assert list(replies) == [3, 1, 2]
    assert all(len(data) == 12 for data in replies.values())
    chain.faults.drop_reply(1, next_n=1)
    with pytest.raises(NoReplyError, match="ID 1"):
        client.sync_read(611, 12, [3, 1, 2])


def test_undefined_read_as_access_error_in_words() -> None:
    config = DeviceConfig(undefined_read="access_error")
    _, client = make("H54-200-S500-R:1", config=config)
    with pytest.raises(DeviceStatusError, match=r"ID 1: Access Error \(undefined"):
        client.read(1, 611, 12)
    # Items by name never span the gap.
    assert set(client.read_items_raw(1, ["present_position", "present_current"])) == {
        "present_position",
        "present_current",
    }


def test_timeouts_match_the_emulated_wire_time() -> None:
    """With no margin the model's timeout is exactly when the emulated reply arrives."""
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1"), seed=1, baud_bps=57_600)
    timing = ReplyTiming(return_delay_s=500e-6, turnaround_s=0.0, margin_s=1e-7)
    client = DxlClient(InProcessTransport(chain), baud_bps=57_600, timing=timing)
    assert client.ping(1).model_number == 54024
    assert client.read_item_raw(1, "id") == 1
    early = ReplyTiming(return_delay_s=400e-6, turnaround_s=0.0, margin_s=0.0)
    slow = DxlClient(client.transport, baud_bps=57_600, timing=early)
    with pytest.raises(NoReplyError):
        slow.ping(1)  # 100 us too early: the emulator's Return Delay Time is 500 us


def test_set_id_and_factory_reset_keeping_id_and_baud() -> None:
    _, client = make("H54-200-S500-R:1")
    client.change_id(1, 5)
    assert client.ping(5).dxl_id == 5
    client.write_item_raw(5, "return_delay_time", 0)
    client.factory_reset(5, dxl.FactoryResetOption.ALL_EXCEPT_ID_AND_BAUD)
    initial = tables.model(54024).item("return_delay_time").initial
    assert client.read_item_raw(5, "return_delay_time") == initial
