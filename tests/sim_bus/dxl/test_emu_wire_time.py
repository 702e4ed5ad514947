"""Simulated wire time: 10 bit times per byte, each responder's Return Delay Time."""

from __future__ import annotations

import pytest

from protocol import dxl
from sim_bus.dxl import Chain, InProcessTransport, build_chains, parse_motors, wire


def chain_of(spec: str, **kwargs: object) -> Chain:
    (chain,) = build_chains(parse_motors(spec), **kwargs)  # type: ignore[arg-type]
    return chain


def test_byte_time_helpers() -> None:
    assert wire.byte_time_s(1_000_000) == pytest.approx(10e-6)
    assert wire.bytes_time_s(74, 3_000_000) == pytest.approx(0.2467e-3, rel=1e-3)
    assert wire.sync_write_size(20, 2) == 74
    assert wire.sync_read_sizes(20, 12) == (34, 460)
    assert wire.sync_read_sizes(20, 10, fast=True) == (34, 288)


@pytest.mark.parametrize(("baud", "rdt"), [(1_000_000, 250), (3_000_000, 0), (4_500_000, 17)])
def test_ping_is_request_plus_delay_plus_reply(baud: int, rdt: int) -> None:
    chain = chain_of("H54-200-S500-R:1", baud_bps=baud, return_delay_raw=rdt)
    chain.receive(dxl.build_ping(1))
    tx = chain.last_transaction
    assert tx is not None
    assert tx.duration_s == pytest.approx((10 + 14) * 10 / baud + rdt * 2e-6)
    (reply,) = tx.replies
    assert reply.start_s == pytest.approx(10 * 10 / baud + rdt * 2e-6)


def test_every_sync_read_responder_waits_its_own_delay() -> None:
    chain = chain_of("H54-200-S500-R:1-3")  # table default 250 = 500 us
    chain.device(3).memory.set("return_delay_time", 0)
    chain.receive(dxl.build_sync_read(611, 12, [1, 2, 3]))
    tx = chain.last_transaction
    assert tx is not None and tx.request_bytes == 17 and tx.reply_bytes == 3 * 23
    assert tx.duration_s == pytest.approx((17 + 69) * 10e-6 + 2 * 500e-6)
    starts = [r.start_s for r in tx.replies]
    assert starts == pytest.approx([170e-6 + 500e-6, 170e-6 + 730e-6 + 500e-6, 170e-6 + 1460e-6])


def test_fast_sync_read_counts_the_first_delay_unless_compounding() -> None:
    plain = chain_of("PH54-200-S500-R:1-3")
    plain.receive(dxl.build_fast_sync_read(574, 10, [1, 2, 3]))
    assert plain.last_transaction is not None
    assert plain.last_transaction.duration_s == pytest.approx((17 + 50) * 10e-6 + 500e-6)
    compounding = chain_of("PH54-200-S500-R:1-3")
    compounding.fast_delay_compounds = True
    compounding.receive(dxl.build_fast_sync_read(574, 10, [1, 2, 3]))
    assert compounding.last_transaction is not None
    assert compounding.last_transaction.duration_s == pytest.approx(67 * 10e-6 + 3 * 500e-6)


def test_writes_cost_only_their_request_and_totals_accumulate() -> None:
    chain = chain_of("H54-200-S500-R:1-3", return_delay_raw=0)
    packet = dxl.build_sync_write(604, 2, [(i, b"\0\0") for i in (1, 2, 3)])
    chain.receive(packet)
    chain.receive(dxl.build_ping(1))
    assert chain.transaction_count == 2
    assert chain.wire_time_total_s == pytest.approx((len(packet) + 24) * 10e-6)


def test_injected_delay_adds_to_the_transaction() -> None:
    chain = chain_of("H54-200-S500-R:1", return_delay_raw=0)
    chain.faults.delay_reply(1, 0.002, next_n=1)
    chain.receive(dxl.build_ping(1))
    assert chain.last_transaction is not None
    assert chain.last_transaction.duration_s == pytest.approx(24 * 10e-6 + 0.002)


def test_transport_reports_the_wire_time_of_its_last_write() -> None:
    chain = chain_of("H54-200-S500-R:1,2", return_delay_raw=0)
    link = InProcessTransport(chain)
    link.write(dxl.build_ping(1) + dxl.build_ping(2))
    assert link.last_wire_time_s == pytest.approx(2 * 24 * 10e-6)
    assert link.last_transaction is chain.last_transaction
