"""Fault injection: seeded, by probability or for the next N transactions of an ID."""

from __future__ import annotations

import pytest

from protocol import dxl
from sim_bus.dxl import Chain, DeviceConfig, DxlSimError, FaultInjector, build_chains, parse_motors


def chain_of(spec: str = "H54-200-S500-R:1-3", seed: int = 0) -> Chain:
    config = DeviceConfig(current_noise_a=0.0)
    (chain,) = build_chains(parse_motors(spec), seed=seed, config=config)
    return chain


def parsed(chain: Chain, packet: bytes) -> list:
    parser = dxl.StreamParser()
    return parser.feed(chain.receive(packet)) + parser.flush()


def test_drop_next_reply_only() -> None:
    chain = chain_of()
    chain.faults.drop_reply(2, next_n=1)
    assert parsed(chain, dxl.build_ping(2)) == []
    assert [p.dxl_id for p in parsed(chain, dxl.build_ping(2))] == [2]
    assert chain.faults.rules(2) == ()


def test_corrupted_reply_fails_its_crc_and_is_reproducible() -> None:
    outputs = []
    for _ in range(2):
        chain = chain_of(seed=7)
        chain.faults.corrupt_reply(1, next_n=1)
        outputs.append(chain.receive(dxl.build_read(1, 611, 12)))
    assert outputs[0] == outputs[1]
    chain = chain_of(seed=7)
    good = chain.receive(dxl.build_read(1, 611, 12))
    assert len(outputs[0]) == len(good) and outputs[0] != good
    parser = dxl.StreamParser()
    items = parser.feed(outputs[0]) + parser.flush()
    assert not any(isinstance(p, dxl.Packet) for p in items)  # a header, LEN or CRC broke


def test_probability_is_seeded() -> None:
    def drops(seed: int) -> list[bool]:
        chain = chain_of(seed=seed)
        chain.faults.drop_reply(1, probability=0.3)
        return [not parsed(chain, dxl.build_ping(1)) for _ in range(200)]

    first = drops(1)
    assert first == drops(1)
    assert first != drops(2)
    assert 30 <= sum(first) <= 90


def test_remove_for_the_next_transactions_then_back() -> None:
    chain = chain_of()
    chain.faults.remove_motor(3, next_n=2)
    assert chain.receive(dxl.build_write(3, 563, b"\x05")) == b""  # not even executed
    assert chain.device(3).memory.get("led_red") == 0
    assert parsed(chain, dxl.build_ping(3)) == []
    assert [p.dxl_id for p in parsed(chain, dxl.build_ping(3))] == [3]


def test_hardware_error_fault_raises_the_alert() -> None:
    chain = chain_of()
    chain.faults.hardware_error(1, 0x08)  # motor encoder, in the default Shutdown mask
    (reply,) = parsed(chain, dxl.build_ping(1))
    assert reply.error == 0x80
    assert chain.device(1).hardware_error_status == 0x08


def test_corrupted_segment_of_a_fast_reply() -> None:
    chain = chain_of("PH54-200-S500-R:1-3")
    chain.faults.corrupt_reply(2, next_n=1)
    raw = chain.receive(dxl.build_fast_sync_read(574, 10, [1, 2, 3]))
    segments = dxl.split_fast_reply(raw, [10, 10, 10])
    assert segments[0].crc_ok
    assert not all(s.crc_ok for s in segments[1:])


def test_delay_and_drop_in_a_fast_reply() -> None:
    chain = chain_of("PH54-200-S500-R:1-3")
    chain.faults.drop_reply(3, next_n=1)
    raw = chain.receive(dxl.build_fast_sync_read(574, 10, [1, 2, 3]))
    assert len(raw) == 8 + 2 * 14  # cut before the dropped motor's segment
    chain.faults.delay_reply(2, 0.001, next_n=1)
    chain.receive(dxl.build_fast_sync_read(574, 10, [1, 2, 3]))
    assert chain.last_transaction is not None
    assert chain.last_transaction.duration_s == pytest.approx((17 + 50) * 10e-6 + 500e-6 + 1e-3)


@pytest.mark.parametrize(
    "kwargs", [{"probability": 1.5}, {"next_n": 0}, {"delay_s": -1.0, "kind": "delay"}]
)
def test_bad_rules_are_refused(kwargs: dict) -> None:
    kind = kwargs.pop("kind", "drop")
    with pytest.raises(DxlSimError, match="ID 4"):
        FaultInjector(0).add(kind, 4, **kwargs)


def test_clear_removes_rules() -> None:
    faults = FaultInjector(0)
    faults.drop_reply(1)
    faults.corrupt_reply(2)
    faults.clear(1)
    assert faults.rules(1) == () and len(faults.rules(2)) == 1
    faults.clear()
    assert faults.rules(2) == ()
