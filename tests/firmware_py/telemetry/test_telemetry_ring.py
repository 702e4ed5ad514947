"""The SPSC ring: full, both drop policies, the dropped counter, wrap-around, no torn records."""

from __future__ import annotations

import struct
import sys
import threading

import pytest

from firmware_py.telemetry.ring import DropPolicy, Ring, RingError

SLOT = 16
STAMP = struct.Struct("<QQ")  # the sequence number twice: a torn record shows two values


def record(seq: int) -> bytes:
    return STAMP.pack(seq, seq)


def drain(ring: Ring) -> list[int]:
    out = bytearray(SLOT)
    seqs = []
    while ring.pop_into(out):
        first, second = STAMP.unpack(out)
        assert first == second, "torn record"
        seqs.append(first)
    return seqs


def test_empty_ring_pops_nothing() -> None:
    ring = Ring(SLOT, 4)
    assert drain(ring) == [] and len(ring) == 0 and ring.dropped == 0


def test_drop_newest_refuses_when_full_and_counts() -> None:
    ring = Ring(SLOT, 4, DropPolicy.NEWEST)
    accepted = [ring.push(record(i)) for i in range(7)]
    assert accepted == [True] * 4 + [False] * 3
    assert len(ring) == 4 and ring.dropped == 3
    assert drain(ring) == [0, 1, 2, 3]
    assert ring.push(record(7)) and drain(ring) == [7]
    assert ring.dropped == 3


def test_drop_oldest_keeps_the_newest_and_counts() -> None:
    ring = Ring(SLOT, 4, DropPolicy.OLDEST)
    assert all(ring.push(record(i)) for i in range(11))
    assert len(ring) == 4 and ring.dropped == 7  # counted before the consumer looks
    assert drain(ring) == [7, 8, 9, 10]
    assert ring.dropped == 7 and ring.pushed == 11


def test_default_policy_is_drop_oldest() -> None:
    assert Ring(SLOT, 2).policy is DropPolicy.OLDEST


@pytest.mark.parametrize("policy", list(DropPolicy))
def test_wrap_around_keeps_order_without_loss(policy: DropPolicy) -> None:
    ring = Ring(SLOT, 5, policy)
    seen: list[int] = []
    seq = 0
    for burst in range(200):  # 1..5 records per burst: the indices wrap many times
        for _ in range(burst % 5 + 1):
            assert ring.push(record(seq))
            seq += 1
        seen += drain(ring)
    assert seen == list(range(seq)) and ring.dropped == 0


def test_wrong_sizes_are_refused() -> None:
    with pytest.raises(RingError, match="slot_count"):
        Ring(SLOT, 1)
    ring = Ring(SLOT, 2)
    with pytest.raises(RingError, match="15 B"):
        ring.push(bytes(15))
    assert ring.pushed == 0 and drain(ring) == []


@pytest.mark.parametrize("policy", list(DropPolicy))
def test_concurrent_producer_and_consumer_never_tear(policy: DropPolicy) -> None:
    ring = Ring(SLOT, 8, policy)
    total = 20_000
    seen: list[int] = []
    done = threading.Event()

    def consume() -> None:
        while not done.is_set() or len(ring):
            seen.extend(drain(ring))

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads as often as possible: interleave push and pop
    try:
        consumer = threading.Thread(target=consume)
        consumer.start()
        for seq in range(total):
            ring.push(record(seq))
        done.set()
        consumer.join(30.0)
    finally:
        sys.setswitchinterval(interval)
    assert not consumer.is_alive()
    assert seen == sorted(set(seen))  # in order, no duplicates
    assert len(seen) + ring.dropped == total
    if policy is DropPolicy.OLDEST:
        assert seen[-1] == total - 1  # the newest record always survives
