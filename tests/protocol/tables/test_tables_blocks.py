"""Block layouts a bus master reads every cycle, and the goal-current item per family."""

from __future__ import annotations

import struct

import pytest

from protocol.errors import ProtocolError
from protocol.tables import family, model

PRO_R_PRESENT = [
    ("present_position", 0, 4, True),
    ("present_velocity", 4, 4, True),
    ("present_current", 10, 2, True),
]
PRO_R_INDIRECT = [
    ("present_position", 0, 4, True),
    ("present_velocity", 4, 4, True),
    ("present_current", 8, 2, True),
]
P_PRESENT = [
    ("present_current", 0, 2, True),
    ("present_velocity", 2, 4, True),
    ("present_position", 6, 4, True),
]


def test_pro_r_present_block_has_the_gap() -> None:
    for m in family("pro_r").models:
        block = m.present_block
        assert (block.address, block.length, block.indirect) == (611, 12, False)
        assert block.as_tuples() == PRO_R_PRESENT
        assert block.struct.size == 12
        for name, offset, _, _ in PRO_R_PRESENT:
            assert m.item(name).address == 611 + offset
    raw = struct.pack("<iiHh", -131073, 4793, 0xAAAA, -100)  # gap bytes are ignored
    block = model("H54-200-S500-R").present_block
    assert block.unpack_from(raw) == (-131073, 4793, -100)
    assert block.decode(b"\x00" + raw, 1) == {
        "present_position": -131073,
        "present_velocity": 4793,
        "present_current": -100,
    }
    assert block.decode(bytes(12)) == dict.fromkeys(block.names(), 0)  # section 2, packet 12
    assert block.encode(block.decode(raw)) == raw[:8] + b"\x00\x00" + raw[10:]


def test_pro_r_indirect_block() -> None:
    m = model("H54-200-S500-R")
    block = m.block("present_indirect")
    assert (block.address, block.length, block.indirect) == (634, 10, True)
    assert block.address == m.item("indirect_data_1").address
    assert block.as_tuples() == PRO_R_INDIRECT
    assert block.indirect_targets == (611, 612, 613, 614, 615, 616, 617, 618, 621, 622)
    address, data = block.indirect_setup()
    assert address == m.item("indirect_address_1").address == 49
    assert data == struct.pack("<10H", 611, 612, 613, 614, 615, 616, 617, 618, 621, 622)
    assert 49 + len(data) == m.item("indirect_address_11").address
    assert block.unpack_from(struct.pack("<iih", 1, -2, 3)) == (1, -2, 3)


def test_p_series_present_block() -> None:
    for m in family("p_series").models:
        block = m.present_block
        assert (block.address, block.length) == (574, 10)
        assert block.as_tuples() == P_PRESENT
        assert "present_indirect" not in m.blocks
    block = model("PH54-200-S500-R").present_block
    # dynamixel.md section 2, packet 14: the data of ID 1 and ID 2 of a Fast Sync Read reply.
    assert block.unpack_from(bytes.fromhex("640000000000e8030000")) == (100, 0, 1000)
    assert block.decode(bytes.fromhex("ceff0a00000030f8ffff")) == {
        "present_current": -50,
        "present_velocity": 10,
        "present_position": -2000,
    }
    with pytest.raises(ProtocolError, match="block present is read directly"):
        block.indirect_setup()


def test_block_errors() -> None:
    block = model("PH54-200-S500-R").present_block
    with pytest.raises(ProtocolError, match="need 10 bytes at offset 0, got 9"):
        block.unpack_from(bytes(9))
    with pytest.raises(ProtocolError, match="missing fields"):
        block.encode({"present_current": 1})
    with pytest.raises(ProtocolError, match="does not fit"):
        block.encode({"present_current": 40000, "present_velocity": 0, "present_position": 0})
    assert block.field("present_velocity").offset == 2
    with pytest.raises(LookupError, match="did you mean present_current"):
        block.field("present_curent")


def test_goal_current_item_per_family() -> None:
    h54 = model("H54-200-S500-R").goal_current_item
    assert (h54.name, h54.address, h54.size, h54.signed) == ("goal_torque", 604, 2, True)
    assert h54.limit_min == "-torque_limit" and h54.limit_max == "torque_limit"
    assert model("H54-200-S500-R").si_scale(h54) * 1000 == pytest.approx(16.11328)
    assert model("H42-20-S300-R").si_scale("goal_torque") * 1000 == pytest.approx(4.02832)
    p = model("PH54-200-S500-R").goal_current_item
    assert (p.name, p.address, p.size, p.signed) == ("goal_current", 550, 2, True)
    assert model("PH54-200-S500-R").si_scale(p) == 0.001
    assert p.limit_max == "current_limit"
