"""Hostile bytes never break a chain: any framed instruction, any garbage, is survived."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from protocol import dxl
from sim_bus.dxl import Chain, build_chains, parse_motors

CODES = [0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x08, 0x10, 0x20, 0x55, 0x82, 0x83, 0x8A, 0x92]
CODES += [0x93, 0x9A, 0x00, 0x7F]


def fresh() -> Chain:
    (chain,) = build_chains(parse_motors("H54-200-S500-R:1,2+PH54-200-S500-R:3,4"), seed=1)
    return chain


@settings(max_examples=200, derandomize=True, deadline=None)
@given(
    dxl_id=st.sampled_from([0, 1, 2, 3, 4, 9, dxl.BROADCAST_ID]),
    code=st.sampled_from(CODES),
    params=st.binary(max_size=40),
)
def test_any_framed_instruction_is_answered_or_ignored(
    dxl_id: int, code: int, params: bytes
) -> None:
    chain = fresh()
    out = chain.receive(dxl.build_instruction(dxl_id, code, params))
    parser = dxl.StreamParser()
    assert all(not isinstance(p, dxl.Discard) for p in parser.feed(out) + parser.flush())
    assert chain.receive(dxl.build_ping(1))  # still alive and answering


@settings(max_examples=100, derandomize=True, deadline=None)
@given(st.lists(st.binary(max_size=64), max_size=8))
def test_garbage_in_chunks_is_survived(chunks: list[bytes]) -> None:
    chain = fresh()
    for chunk in chunks:
        chain.receive(chunk)
    chain.flush()
    assert chain.receive(dxl.build_ping(2))


def test_oversized_fast_reply_is_not_sent() -> None:
    (chain,) = build_chains(parse_motors("PH54-200-S500-R:1-20"))
    assert chain.receive(dxl.build_fast_sync_read(0, 60, range(1, 21))) == b""  # LEN 1281
    assert len(chain.receive(dxl.build_fast_sync_read(0, 40, range(1, 21)))) == 8 + 20 * 44
