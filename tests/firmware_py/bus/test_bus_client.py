"""DxlClient against a scripted Transport: replies, garbage, corruption, device errors, items."""

from __future__ import annotations

import pytest
from bus_fakes import ScriptedTransport, TableMotor, motor_transport

from firmware_py.bus import (
    CorruptReplyError,
    DeviceStatusError,
    DxlClient,
    ItemAccessError,
    NoReplyError,
    ReplyTiming,
    UnknownItemError,
    UnknownModelError,
    ValueRangeError,
    WrongModelError,
)
from protocol import dxl, tables

PING_3 = dxl.build_status(3, 0, bytes((0x08, 0xD3, 26)))  # H54-200-S500-R, firmware 26


def test_ping_decodes_model_and_firmware() -> None:
    transport = ScriptedTransport(PING_3)
    reply = DxlClient(transport).ping(3)
    assert transport.written == [dxl.build_ping(3)]
    assert (reply.dxl_id, reply.model_number, reply.firmware_version) == (3, 54024, 26)
    assert reply.model_name == "H54-200-S500-R"


def test_unknown_model_number_is_reported_by_number() -> None:
    transport = ScriptedTransport(dxl.build_status(3, 0, bytes((0x39, 0x30, 1))))
    client = DxlClient(transport)
    assert client.ping(3).model_name == "unknown model 12345"
    transport.replies.append(dxl.build_status(3, 0, bytes((0x39, 0x30, 1))))
    with pytest.raises(UnknownModelError, match="ID 3: unknown model 12345"):
        client.model_of(3)


def test_garbage_and_unrelated_packets_before_the_reply_are_dropped() -> None:
    other = dxl.build_status(7, 0, b"\x01\x02")
    transport = ScriptedTransport(b"\x00\x13\xff\xfe garbage" + other + PING_3)
    assert DxlClient(transport).ping(3).model_number == 54024


def test_silence_is_no_reply_naming_the_id() -> None:
    with pytest.raises(NoReplyError, match="ID 3: no reply") as exc:
        DxlClient(ScriptedTransport(b"")).ping(3)
    assert exc.value.dxl_id == 3


def test_echo_of_the_request_alone_is_no_reply() -> None:
    with pytest.raises(NoReplyError, match="unrelated"):
        DxlClient(ScriptedTransport(lambda request: request)).ping(3)


def test_bad_crc_is_a_corrupt_reply_naming_id_and_bytes() -> None:
    bad = bytearray(PING_3)
    bad[-1] ^= 0x5A
    with pytest.raises(CorruptReplyError, match=r"ID 3: corrupt reply: .*CRC") as exc:
        DxlClient(ScriptedTransport(bytes(bad))).ping(3)
    assert exc.value.dxl_id == 3
    assert exc.value.data == bytes(bad)
    assert bytes(bad)[:8].hex(" ") in str(exc.value)


def test_truncated_reply_is_corrupt_not_silent() -> None:
    with pytest.raises(CorruptReplyError, match="ID 3: corrupt reply: truncated"):
        DxlClient(ScriptedTransport(PING_3[:9])).ping(3)


def test_garbage_only_is_corrupt() -> None:
    with pytest.raises(CorruptReplyError, match="garbage"):
        DxlClient(ScriptedTransport(b"\x12\x34" * 8)).ping(3)


def test_wrong_parameter_count_is_corrupt() -> None:
    transport = ScriptedTransport(dxl.build_status(3, 0, b"\x08\xd3"))
    with pytest.raises(CorruptReplyError, match="2 parameter bytes, expected 3"):
        DxlClient(transport).ping(3)


def test_read_with_error_and_no_data_is_the_device_error_in_words() -> None:
    transport = ScriptedTransport(dxl.build_status(3, dxl.ErrorNumber.ACCESS))
    with pytest.raises(DeviceStatusError, match=r"ID 3: Access Error \(undefined") as exc:
        DxlClient(transport).read(3, 619, 2)
    assert isinstance(exc.value.status, dxl.AccessError)
    assert exc.value.error_number == 7


def test_short_read_reply_is_corrupt() -> None:
    transport = ScriptedTransport(dxl.build_status(3, 0, b"\x01\x02"))
    with pytest.raises(CorruptReplyError, match="2 data bytes, expected 4"):
        DxlClient(transport).read(3, 611, 4)


def test_alert_bit_alone_succeeds_and_is_remembered() -> None:
    transport = ScriptedTransport(dxl.build_status(3, 0x80, b"\x10\x00\x00\x00"))
    client = DxlClient(transport)
    assert client.read(3, 611, 4) == b"\x10\x00\x00\x00"
    assert client.alerts == {3}


def test_timeouts_follow_the_wire_time_model() -> None:
    timing = ReplyTiming(return_delay_s=0.0, turnaround_s=0.0, margin_s=0.001)
    transport = ScriptedTransport(PING_3)
    DxlClient(transport, baud_bps=57_600, timing=timing).ping(3)
    first, rest = transport.timeouts[:2]
    assert first == pytest.approx((10 + 14) * 10 / 57_600 + 0.001)  # request + whole reply
    assert rest == pytest.approx(3 * 10 / 57_600 + 0.001)  # the 3 bytes LEN still announced


def test_items_by_name_with_si_and_raw() -> None:
    motor = TableMotor(3)
    motor.set("present_position", 39945)
    client = DxlClient(motor_transport(motor))
    assert client.read_item(3, "present_position") == pytest.approx(
        39945 * 2 * 3.141592653589793 / 501923
    )
    assert client.read_items_raw(3, ["present_current", "present_position"]) == {
        "present_current": 0,
        "present_position": 39945,
    }
    raw = client.write_item(3, "goal_position", 0.5)
    assert raw == round(0.5 / tables.model(54024).si_scale("goal_position"))
    assert motor.get("goal_position") == raw


def test_neighbouring_items_share_one_read_but_not_across_the_gap() -> None:
    motor = TableMotor(3)
    transport = motor_transport(motor)
    client = DxlClient(transport)
    client.model_of(3)
    transport.written.clear()
    client.read_items_raw(3, ["present_position", "present_velocity", "present_current"])
    # 611..618 in one Read, then 621 (619-620 is undefined on PRO-R)
    assert transport.written == [dxl.build_read(3, 611, 8), dxl.build_read(3, 621, 2)]


def test_out_of_range_is_refused_before_sending() -> None:
    motor = TableMotor(3)
    transport = motor_transport(motor)
    client = DxlClient(transport)
    with pytest.raises(ValueRangeError, match=r"outside -3.1416..3.1416 rad") as exc:
        client.write_item(3, "goal_position", 3.5)
    assert exc.value.limits == ("min_position_limit", "max_position_limit")
    assert not any(p[7] == dxl.Instruction.WRITE for p in transport.written)
    with pytest.raises(ValueRangeError, match="not one of 0, 1, 3, 4"):
        client.write_item_raw(3, "operating_mode", 2)
    with pytest.raises(ValueRangeError, match=r"outside 0\.\.252"):
        client.write_item_raw(3, "id", 253)


def test_torque_limit_bounds_goal_torque_both_ways() -> None:
    motor = TableMotor(3)
    motor.set("torque_limit", 100)
    client = DxlClient(motor_transport(motor))
    client.write_item_raw(3, "goal_torque", -100)
    with pytest.raises(ValueRangeError, match="-torque_limit/torque_limit"):
        client.write_item_raw(3, "goal_torque", -101)


def test_extended_position_mode_ignores_the_position_limits() -> None:
    motor = TableMotor(3)
    motor.set("operating_mode", 4)
    client = DxlClient(motor_transport(motor))
    client.write_item(3, "goal_position", 10.0)
    assert motor.get("goal_position") == client.to_raw(3, "goal_position", 10.0)


def test_eeprom_write_with_torque_on_is_access_error_in_words() -> None:
    motor = TableMotor(3)
    client = DxlClient(motor_transport(motor))
    client.torque(3, True)
    with pytest.raises(DeviceStatusError) as exc:
        client.write_item_raw(3, "return_delay_time", 0)
    assert str(exc.value).startswith("ID 3: Access Error (write to EEPROM while torque is on?)")
    client.torque(3, False)
    client.write_item_raw(3, "return_delay_time", 0)
    assert motor.get("return_delay_time") == 0


def test_unknown_and_read_only_items_fail_before_sending() -> None:
    motor = TableMotor(3)
    client = DxlClient(motor_transport(motor))
    with pytest.raises(UnknownItemError, match="did you mean present_position"):
        client.read_item(3, "present_positon")
    with pytest.raises(ItemAccessError, match="present_position is read-only"):
        client.write_item_raw(3, "present_position", 0)


def test_expected_model_is_checked() -> None:
    client = DxlClient(ScriptedTransport(PING_3, PING_3))
    assert client.expect_model(3, "H54-200-S500-R").number == 54024
    with pytest.raises(WrongModelError, match=r"expected model M54-40-S250-R .* H54-200-S500-R"):
        client.expect_model(3, "M54-40-S250-R")


def test_change_id_moves_the_model() -> None:
    motor = TableMotor(3)
    client = DxlClient(motor_transport(motor))
    client.change_id(3, 9)
    motor.dxl_id = 9  # the fake does not move itself
    assert client.model_of(9).number == 54024
    assert motor.get("id") == 9


def test_broadcast_ping_collects_every_reply_by_id() -> None:
    replies = dxl.build_status(5, 0, b"\x08\xd3\x1a") + dxl.build_status(2, 0, b"\x10\xb4\x1a")
    client = DxlClient(ScriptedTransport(replies), timing=ReplyTiming(window_s=0.01))
    found = client.broadcast_ping()
    assert [(r.dxl_id, r.model_name) for r in found] == [
        (2, "M54-40-S250-R"),
        (5, "H54-200-S500-R"),
    ]


def test_scan_skips_silent_ids_and_keeps_bad_answers() -> None:
    bad = bytearray(PING_3)
    bad[-2] ^= 1
    transport = ScriptedTransport(b"", PING_3, bytes(bad).replace(b"\x03", b"\x04", 1))
    result = DxlClient(transport).scan([2, 3, 4])
    assert [r.dxl_id for r in result.found] == [3]
    assert [e.dxl_id for e in result.errors] == [4]


def test_sync_read_takes_replies_in_list_order() -> None:
    replies = dxl.build_status(1, 0, b"\x01\x00") + dxl.build_status(2, 0, b"\x02\x00")
    transport = ScriptedTransport(replies)
    assert DxlClient(transport).sync_read(621, 2, [1, 2]) == {1: b"\x01\x00", 2: b"\x02\x00"}
    with pytest.raises(NoReplyError, match="ID 2"):
        DxlClient(ScriptedTransport(dxl.build_status(1, 0, b"\x01\x00"))).sync_read(621, 2, [1, 2])


def test_broadcast_write_and_sync_write_wait_for_nothing() -> None:
    transport = ScriptedTransport()
    client = DxlClient(transport)
    client.write(dxl.BROADCAST_ID, 562, b"\x00")
    client.sync_write(604, 2, {1: b"\x64\x00", 2: b"\x9c\xff"})
    assert transport.timeouts == []
    assert transport.written[1] == dxl.build_sync_write(
        604, 2, [(1, b"\x64\x00"), (2, b"\x9c\xff")]
    )


def test_reboot_and_factory_reset_send_the_instructions() -> None:
    ok = dxl.build_status(3)
    transport = ScriptedTransport(ok, ok)
    client = DxlClient(transport)
    client.reboot(3)
    client.factory_reset(3, dxl.FactoryResetOption.ALL_EXCEPT_ID_AND_BAUD)
    assert transport.written == [dxl.build_reboot(3), dxl.build_factory_reset(3, 0x02)]


def test_a_flood_of_bytes_is_bounded() -> None:
    transport = ScriptedTransport(b"\x00" * 20_000)
    with pytest.raises(CorruptReplyError, match="ID 3: corrupt reply: more than 512 bytes"):
        DxlClient(transport, rx_capacity=512).ping(3)
