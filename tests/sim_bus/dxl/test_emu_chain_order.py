"""Chain behaviour: group-read order, the stall behind a missing motor, broadcast rules."""

from __future__ import annotations

import pytest

from protocol import dxl
from protocol.dxl.instructions import Instruction
from sim_bus.dxl import Chain, DeviceConfig, build_chains, parse_motors


def chain_of(spec: str, **kwargs: object) -> Chain:
    kwargs.setdefault("config", DeviceConfig(current_noise_a=0.0))
    (chain,) = build_chains(parse_motors(spec), **kwargs)  # type: ignore[arg-type]
    return chain


def replies(chain: Chain, packet: bytes, fast: tuple[int, ...] | None = None) -> list:
    parser = dxl.StreamParser()
    if fast is not None:
        parser.expect_fast_reply(fast)
    items = parser.feed(chain.receive(packet)) + parser.flush()
    return items


def ids(items: list) -> list[int]:
    return [p.dxl_id for p in items if isinstance(p, dxl.Packet)]


def test_sync_read_answers_in_list_order() -> None:
    chain = chain_of("H54-200-S500-R:1-4")
    assert ids(replies(chain, dxl.build_sync_read(611, 12, [3, 1, 4, 2]))) == [3, 1, 4, 2]
    tx = chain.last_transaction
    assert tx is not None and tx.responders == (3, 1, 4, 2)


@pytest.mark.parametrize("how", ["unplugged", "not_on_chain", "silent", "dropped"])
def test_missing_middle_motor_stalls_the_ones_after_it(how: str) -> None:
    chain = chain_of("H54-200-S500-R:1-4")
    listed = [1, 2, 3, 4]
    if how == "unplugged":
        chain.remove_motor(2)
    elif how == "not_on_chain":
        listed = [1, 9, 3, 4]
    elif how == "silent":
        chain.device(2).memory.set("status_return_level", 0)
    else:
        chain.faults.drop_reply(2, next_n=1)
    assert ids(replies(chain, dxl.build_sync_read(611, 4, listed))) == [1]
    bulk = [(i, 611, 4) for i in listed]
    assert ids(replies(chain, dxl.build_bulk_read(bulk))) == ([1] if how != "dropped" else listed)
    chain.restore_motor(2)


def test_missing_last_motor_costs_only_itself() -> None:
    chain = chain_of("H54-200-S500-R:1-3")
    assert ids(replies(chain, dxl.build_sync_read(611, 4, [1, 2, 9]))) == [1, 2]


def test_fast_sync_read_is_truncated_at_a_missing_middle_motor() -> None:
    chain = chain_of("PH54-200-S500-R:4-6")
    whole = chain.receive(dxl.build_fast_sync_read(574, 10, [4, 5, 6]))
    assert len(whole) == 8 + 3 * 14
    chain.remove_motor(5)
    cut = chain.receive(dxl.build_fast_sync_read(574, 10, [4, 5, 6]))
    assert cut == whole[: 8 + 14]  # the header still promises three segments
    got = replies(chain, dxl.build_fast_sync_read(574, 10, [4, 5, 6]), fast=(10, 10, 10))
    assert [d.reason for d in got] == [dxl.DiscardReason.TRUNCATED]


def test_bulk_read_answers_each_item_in_order() -> None:
    chain = chain_of("H54-200-S500-R:1-3")
    got = replies(chain, dxl.build_bulk_read([(2, 625, 1), (1, 611, 4), (3, 604, 2)]))
    assert [(p.dxl_id, len(p.params)) for p in got] == [(2, 1), (1, 4), (3, 2)]


def test_broadcast_write_executes_everywhere_without_reply() -> None:
    chain = chain_of("H54-200-S500-R:1-3")
    assert chain.receive(dxl.build_write(dxl.BROADCAST_ID, 563, b"\x07")) == b""
    assert [d.memory.get("led_red") for d in chain.devices] == [7, 7, 7]
    assert chain.receive(dxl.build_sync_write(604, 2, [(1, b"\x05\x00"), (3, b"\x06\x00")])) == b""
    assert [d.memory.get("goal_torque") for d in chain.devices] == [5, 0, 6]
    bulk = dxl.build_bulk_write([(2, 563, b"\x09"), (3, 604, b"\x01\x00")])
    assert chain.receive(bulk) == b""
    assert chain.device(2).memory.get("led_red") == 9


def test_broadcast_read_reg_write_action_reboot_are_silent() -> None:
    chain = chain_of("H54-200-S500-R:1-3")
    read = dxl.build_instruction(dxl.BROADCAST_ID, Instruction.READ, b"\x63\x02\x04\x00")
    assert chain.receive(read) == b""
    assert chain.receive(dxl.build_reg_write(dxl.BROADCAST_ID, 563, b"\x03")) == b""
    assert chain.receive(dxl.build_action(dxl.BROADCAST_ID)) == b""
    assert [d.memory.get("led_red") for d in chain.devices] == [3, 3, 3]
    assert chain.receive(dxl.build_reboot(dxl.BROADCAST_ID)) == b""
    assert [d.memory.get("led_red") for d in chain.devices] == [0, 0, 0]


def test_broadcast_ping_every_motor_answers_in_id_order() -> None:
    chain = chain_of("H54-200-S500-R:5+PH54-200-S500-R:2+H42-20-S300-R:9")
    got = replies(chain, dxl.build_ping(dxl.BROADCAST_ID))
    assert [(p.dxl_id, p.params[:2]) for p in got] == [
        (2, (2020).to_bytes(2, "little")),
        (5, (54024).to_bytes(2, "little")),
        (9, (51200).to_bytes(2, "little")),
    ]


def test_unicast_action_is_answered() -> None:
    chain = chain_of("H54-200-S500-R:1")
    chain.receive(dxl.build_reg_write(1, 563, b"\x02"))
    assert ids(replies(chain, dxl.build_action(1))) == [1]


def test_id_and_baud_changes_take_effect_at_once() -> None:
    chain = chain_of("H54-200-S500-R:1,2")
    assert ids(replies(chain, dxl.build_write(1, 7, b"\x0a"))) == [1]  # reply from the old ID
    assert ids(replies(chain, dxl.build_ping(10))) == [10]
    assert replies(chain, dxl.build_ping(1)) == []
    assert ids(replies(chain, dxl.build_write(2, 8, b"\x05"))) == [2]  # 3 Mbps from now on
    assert replies(chain, dxl.build_ping(2)) == []
    chain.baud_bps = 3_000_000
    assert ids(replies(chain, dxl.build_ping(2))) == [2]


def test_status_packets_on_the_bus_are_ignored_and_partial_packets_flushed() -> None:
    chain = chain_of("H54-200-S500-R:1")
    assert chain.receive(dxl.build_status(1, 0, b"\x01")) == b""
    ping = dxl.build_ping(1)
    assert chain.receive(ping[:5]) == b""
    chain.flush()
    assert chain.discards[-1].reason is dxl.DiscardReason.TRUNCATED
    assert ids(replies(chain, ping)) == [1]
    assert chain.transaction_count == 1


def test_sdk_style_unstuffed_instruction_is_accepted() -> None:
    chain = chain_of("H54-200-S500-R:1")
    raw = dxl.build_write(1, 596, (-131073).to_bytes(4, "little", signed=True), stuff=False)
    assert raw == bytes.fromhex("FF FF FD 00 01 09 00 03 54 02 FF FF FD FF 19 05")
    assert ids(replies(chain, raw)) == [1]
    assert chain.device(1).memory.get("goal_position") == -131073
    reply = replies(chain, dxl.build_read(1, 596, 4))[0]
    assert b"\xff\xff\xfd\xfd" in reply.raw and reply.params == b"\xff\xff\xfd\xff"
