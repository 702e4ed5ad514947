"""Device rules of an emulated motor, one contract run over both wires (in-process and pty).

Every test body talks bytes through ``Bus`` (protocol.dxl builders + stream parser); the
``bus_factory`` fixture swaps the wire. Error numbers: 1 Result Fail, 2 Instruction, 3 CRC,
4 Data Range, 5 Data Length, 6 Data Limit, 7 Access (dynamixel.md 1.7).
"""

from __future__ import annotations

import pytest
from emu_bus import BusFactory

from protocol import dxl
from protocol.dxl import ErrorNumber as E
from protocol.dxl.instructions import Instruction
from sim_bus.dxl import DeviceConfig

PRO = "H54-200-S500-R:1,2,3"
P = "PH54-200-S500-R:4,5"


def test_ping_reports_model_number_and_firmware(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    reply = bus.status(dxl.build_ping(2))
    assert (reply.dxl_id, reply.error) == (2, 0)
    assert reply.params == (54024).to_bytes(2, "little") + bytes([26])


@pytest.mark.parametrize(
    ("name", "size", "value"),
    [("return_delay_time", 1, 250), ("torque_limit", 2, 620), ("velocity_limit", 4, 17000)],
)
def test_reads_initial_values_of_every_item_size(
    bus_factory: BusFactory, name: str, size: int, value: int
) -> None:
    bus = bus_factory(PRO)
    assert bus.model.item(name).size == size
    assert bus.read(1, name) == value


@pytest.mark.parametrize(
    ("name", "value"),
    [("led_red", 200), ("goal_torque", -100), ("goal_position", -131073), ("goal_torque", -3)],
)
def test_write_then_read_back_including_values_that_need_stuffing(
    bus_factory: BusFactory, name: str, value: int
) -> None:
    bus = bus_factory(PRO)
    item = bus.model.item(name)
    sent = dxl.build_write(1, item.address, item.encode(value), stuff=False)  # as the SDK sends
    assert bus.status(sent).error == 0
    assert bus.read(1, name) == value


def test_access_error_for_read_only_undefined_and_past_the_table(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.write(1, "present_position", 5) == E.ACCESS
    assert bus.status(dxl.build_write(1, 619, b"\x00\x00")).error == E.ACCESS
    past = bus.status(dxl.build_read(1, 892, 2))
    assert (past.error, past.params) == (E.ACCESS, b"")


def test_eeprom_is_writable_only_while_torque_is_off(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.write(1, "return_delay_time", 0) == 0
    assert bus.write(1, "torque_enable", 1) == 0
    assert bus.write(1, "return_delay_time", 10) == E.ACCESS
    assert bus.write(1, "max_position_limit", 1000) == E.ACCESS
    assert bus.read(1, "return_delay_time") == 0
    assert bus.write(1, "torque_enable", 0) == 0
    assert bus.write(1, "return_delay_time", 10) == 0


def test_undefined_gap_reads_as_zeros_or_access_error_as_configured(
    bus_factory: BusFactory,
) -> None:
    bus = bus_factory(PRO)
    reply = bus.status(dxl.build_read(1, 611, 12))
    assert reply.error == 0 and reply.params[8:10] == b"\x00\x00"
    strict = bus_factory(PRO, config=DeviceConfig(undefined_read="access_error"))
    refused = strict.status(dxl.build_read(1, 611, 12))
    assert (refused.error, refused.params) == (E.ACCESS, b"")
    assert strict.status(dxl.build_read(1, 611, 8)).error == 0


def test_data_length_range_and_limit_errors(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    goal = bus.model.item("goal_position")
    assert bus.status(dxl.build_write(1, goal.address, b"\x01\x00")).error == E.DATA_LENGTH
    assert bus.write(1, "operating_mode", 2) == E.DATA_RANGE
    assert bus.write(1, "torque_enable", 2) == E.DATA_RANGE
    assert bus.write(1, "goal_torque", 621) == E.DATA_LIMIT  # Torque Limit 620
    assert bus.write(1, "goal_torque", -620) == 0
    assert bus.write(1, "goal_position", 250962) == E.DATA_LIMIT  # position mode 3
    assert bus.write(1, "operating_mode", 4) == 0  # extended position: no position limits
    assert bus.write(1, "goal_position", 250962) == 0
    assert bus.read(1, "goal_position") == 250962


def test_result_fail_for_clear_while_moving(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.write(1, "operating_mode", 0) == 0
    assert bus.write(1, "torque_enable", 1) == 0
    assert bus.write(1, "goal_torque", 300) == 0
    bus.wait(0.3)
    assert bus.read(1, "moving") == 1
    assert bus.status(dxl.build_clear_multi_turn(1)).error == E.RESULT_FAIL
    assert bus.status(dxl.build_clear_multi_turn(2)).error == 0  # standing still


def test_instruction_errors(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.status(dxl.build_action(1)).error == E.INSTRUCTION  # nothing registered
    assert bus.status(dxl.build_instruction(1, 0x7F)).error == E.INSTRUCTION  # unknown code
    backup = dxl.build_control_table_backup(1)
    assert bus.status(backup).error == E.INSTRUCTION  # PRO-R has no Backup
    assert bus.status(dxl.build_instruction(1, Instruction.READ, b"\x01")).error == E.INSTRUCTION
    bus.silent(dxl.build_instruction(dxl.BROADCAST_ID, 0x7F))


def test_crc_error_reply_or_silence(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    bad = bytearray(dxl.build_ping(1))
    bad[-1] ^= 0x55
    assert bus.status(bytes(bad)).error == E.CRC
    quiet = bus_factory(PRO, config=DeviceConfig(reply_to_bad_crc=False))
    quiet.silent(bytes(bad))
    assert quiet.status(dxl.build_ping(1)).error == 0  # the stream resynchronised


def test_status_return_level(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    srl = bus.model.item("status_return_level")
    bus.silent(dxl.build_write(1, srl.address, b"\x01"))  # the new level applies to its reply
    assert bus.read(1, "status_return_level") == 1
    bus.silent(dxl.build_write(1, srl.address, b"\x01"))
    bus.silent(dxl.build_write(1, srl.address, b"\x00"))
    bus.silent(dxl.build_read(1, srl.address, 1))
    assert bus.status(dxl.build_ping(1)).error == 0  # Ping is always answered


def test_return_delay_time_in_the_transaction_time(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO, return_delay_raw=100)
    bus.status(dxl.build_ping(1))
    with bus.lock:
        tx = bus.chain.last_transaction
    assert tx is not None and (tx.request_bytes, tx.reply_bytes) == (10, 14)
    assert tx.duration_s == pytest.approx(24 * 10e-6 + 100 * 2e-6)


def test_reg_write_then_action(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    goal = bus.model.item("goal_position")
    before = bus.read(1, "goal_position")
    assert bus.status(dxl.build_reg_write(1, goal.address, goal.encode(1234))).error == 0
    assert bus.read(1, "registered_instruction") == 1
    assert bus.read(1, "goal_position") == before
    bus.silent(dxl.build_action(dxl.BROADCAST_ID))
    assert bus.read(1, "goal_position") == 1234
    assert bus.read(1, "registered_instruction") == 0
    bad = goal.encode(300000)  # beyond Max Position Limit: refused at Reg Write time
    assert bus.status(dxl.build_reg_write(2, goal.address, bad)).error == E.DATA_LIMIT


def test_hardware_error_alert_shutdown_and_reboot(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.write(1, "led_red", 9) == 0
    assert bus.write(1, "torque_enable", 1) == 0
    with bus.lock:
        bus.chain.device(1).raise_hardware_error(0x20)  # overload, in the default Shutdown 58
    assert bus.status(dxl.build_ping(1)).error == 0x80
    assert bus.read(1, "hardware_error_status") == 0x20
    assert bus.read(1, "torque_enable") == 0
    assert bus.write(1, "torque_enable", 1) == 0x80 | E.RESULT_FAIL
    assert bus.write(1, "goal_torque", 1000) == 0x80 | E.DATA_LIMIT
    sync = bus.exchange(dxl.build_sync_read(611, 4, [1, 2]), replies=2)
    assert [p.error for p in sync] == [0x80, 0]
    assert bus.status(dxl.build_reboot(1)).error == 0
    assert bus.read(1, "hardware_error_status") == 0
    assert bus.read(1, "led_red") == 0  # RAM back to its initial values
    assert bus.write(1, "torque_enable", 1) == 0


def test_error_outside_the_shutdown_mask_alerts_without_dropping_torque(
    bus_factory: BusFactory,
) -> None:
    bus = bus_factory(PRO)
    assert bus.write(1, "torque_enable", 1) == 0
    with bus.lock:
        bus.chain.device(1).raise_hardware_error(0x04)  # overheating: not in Shutdown 58
    assert bus.read(1, "torque_enable") == 1
    assert bus.status(dxl.build_ping(1)).error == 0x80


def test_factory_reset_options(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO, return_delay_raw=0)
    assert bus.status(dxl.build_factory_reset(1, 0x02)).error == 0
    assert bus.read(1, "return_delay_time") == 250  # reset; ID and baud kept
    assert bus.status(dxl.build_factory_reset(2, 0x01)).error == 0
    bus.silent(dxl.build_ping(2))  # back at 57 600 bps: no longer on this 1 Mbps bus
    refused = dxl.build_instruction(dxl.BROADCAST_ID, Instruction.FACTORY_RESET, b"\xff")
    assert bus.write(3, "return_delay_time", 7) == 0
    bus.silent(refused)
    assert bus.read(3, "return_delay_time") == 7
    assert bus.status(dxl.build_factory_reset(3, 0xFF)).error == 0
    with bus.lock:
        ids = sorted(d.dxl_id for d in bus.chain.devices)
    assert ids == [1, 1, 2]  # ID 3 became 1, at the factory baud rate


def test_clear_brings_position_within_one_turn(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.write(1, "operating_mode", 4) == 0
    with bus.lock:
        bus.chain.device(1).joint.reset(7.0)  # more than one turn (2 pi rad)
    ticks = bus.read(1, "present_position")
    assert ticks > 501923 // 2
    assert bus.status(dxl.build_clear_multi_turn(1)).error == 0
    assert bus.read(1, "present_position") == ticks - 501923
    assert bus.status(dxl.build_instruction(1, Instruction.CLEAR, b"\x02")).error == E.DATA_RANGE


def test_control_table_backup_and_restore_on_p_series(bus_factory: BusFactory) -> None:
    bus = bus_factory(P)
    assert bus.status(dxl.build_control_table_backup(4, restore=True)).error == E.RESULT_FAIL
    assert bus.status(dxl.build_control_table_backup(4)).error == 0
    assert bus.read(4, "backup_ready") == 1
    assert bus.write(4, "return_delay_time", 3) == 0
    assert bus.write(4, "torque_enable", 1) == 0
    assert bus.status(dxl.build_control_table_backup(4)).error == E.RESULT_FAIL  # torque on
    assert bus.write(4, "torque_enable", 0) == 0
    assert bus.status(dxl.build_control_table_backup(4, restore=True)).error == 0
    assert bus.read(4, "return_delay_time") == 250


def test_fast_sync_read_p_series_answers_pro_r_does_not(bus_factory: BusFactory) -> None:
    p = bus_factory(P)
    got = p.exchange(dxl.build_fast_sync_read(574, 10, [4, 5]), fast=(10, 10))
    assert len(got) == 1 and isinstance(got[0], dxl.FastReply)
    assert [(s.dxl_id, s.error, s.crc_ok) for s in got[0].segments] == [(4, 0, True), (5, 0, True)]
    pro = bus_factory(PRO)
    pro.silent(dxl.build_fast_sync_read(611, 12, [1, 2]))
    loud = bus_factory(PRO, config=DeviceConfig(fast_read_unsupported="instruction_error"))
    errors = loud.exchange(dxl.build_fast_sync_read(611, 12, [1, 2]), replies=2)
    assert [(r.dxl_id, r.error) for r in errors] == [(1, E.INSTRUCTION), (2, E.INSTRUCTION)]


def test_indirect_data_maps_the_present_block(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    layout = bus.model.block("present_indirect")
    address, data = layout.indirect_setup()
    assert bus.status(dxl.build_write(1, address, data)).error == 0
    with bus.lock:
        bus.chain.device(1).joint.reset(-0.5)
    direct = bus.status(dxl.build_read(1, 611, 12)).params
    indirect = bus.status(dxl.build_read(1, layout.address, layout.length)).params
    assert indirect == direct[:8] + direct[10:12]
    assert layout.decode(indirect)["present_position"] == round(-0.5 * 501923 / 6.283185307179586)


def test_indirect_data_writes_reach_their_target_items(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    goal = bus.model.item("goal_position")
    targets = b"".join((goal.address + k).to_bytes(2, "little") for k in range(4))
    assert bus.status(dxl.build_write(1, 49, targets)).error == 0  # Indirect Address 1..4
    assert bus.status(dxl.build_write(1, 634, goal.encode(-4321))).error == 0
    assert bus.read(1, "goal_position") == -4321
    assert bus.status(dxl.build_write(1, 634, b"\x00\x00")).error == E.DATA_LENGTH
    assert bus.status(dxl.build_write(1, 634, goal.encode(300000))).error == E.DATA_LIMIT


def test_reboot_turns_torque_off_and_keeps_eeprom(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert bus.write(2, "return_delay_time", 12) == 0
    assert bus.write(2, "torque_enable", 1) == 0
    assert bus.write(2, "status_return_level", 2) == 0
    assert bus.status(dxl.build_reboot(2)).error == 0
    assert bus.read(2, "torque_enable") == 0
    assert bus.read(2, "return_delay_time") == 12


def test_present_voltage_temperature_and_moving(bus_factory: BusFactory) -> None:
    bus = bus_factory(PRO)
    assert 235 <= bus.read(1, "present_input_voltage") <= 245  # 24 V supply, 0.1 V units
    assert bus.read(1, "present_temperature") == 25
    assert bus.read(1, "moving") == 0
