"""Fault injection: dropped frames advance the counter, corrupted bytes break the CRC, freezing."""

from __future__ import annotations

from collections.abc import Iterator

import can
import pytest

from protocol.can import CanCrcError, Sensor, decode
from sim_bus.sensors import (
    ConstantWrench,
    FaultConfig,
    FaultInjector,
    FtNode,
    NodeTiming,
    SensorSimError,
    new_virtual_channel,
)


@pytest.fixture
def sink() -> Iterator[can.BusABC]:
    bus = can.Bus(interface="virtual", channel=new_virtual_channel("test-faults"))
    yield bus
    bus.shutdown()


def _run(sink: can.BusABC, faults: FaultInjector, ticks: int) -> list[tuple[int, bytes]]:
    frames: list[tuple[int, bytes]] = []
    node = FtNode(
        Sensor.FT_LEFT,
        ConstantWrench(),
        sink,
        timing=NodeTiming(1000.0),
        faults=faults,
        tap=lambda aid, payload: frames.append((aid, payload)),
    )
    for tick in range(ticks):
        node.tick(tick)
    return frames


def test_dropped_frames_are_not_sent_but_the_counter_moves_on(sink: can.BusABC) -> None:
    faults = FaultInjector()
    faults.drop_next(2, arbitration_id=0x110)
    frames = _run(sink, faults, 4)
    force_counters = [decode(aid, p).counter for aid, p in frames if aid == 0x110]
    torque_counters = [decode(aid, p).counter for aid, p in frames if aid == 0x111]
    assert force_counters == [2, 3]
    assert torque_counters == [0, 1, 2, 3]
    assert faults.dropped == 2


def test_corrupted_frames_fail_their_crc(sink: can.BusABC) -> None:
    faults = FaultInjector(FaultConfig(seed=3))
    faults.corrupt_next(5)
    frames = _run(sink, faults, 5)
    for aid, payload in frames[:5]:
        with pytest.raises(CanCrcError):
            decode(aid, payload)
    for aid, payload in frames[5:]:
        decode(aid, payload)
    assert faults.corrupted == 5


def test_a_frozen_counter_repeats_until_released(sink: can.BusABC) -> None:
    faults = FaultInjector()
    faults.freeze_counter(arbitration_id=0x111)
    frames = _run(sink, faults, 3)
    assert [decode(a, p).counter for a, p in frames if a == 0x111] == [0, 0, 0]
    assert [decode(a, p).counter for a, p in frames if a == 0x110] == [0, 1, 2]
    faults.freeze_counter(False, arbitration_id=0x111)
    assert not faults.counter_frozen(0x111)


def test_random_faults_are_seeded_and_near_their_probability(sink: can.BusABC) -> None:
    def pattern(seed: int) -> list[tuple[int, bytes]]:
        return _run(sink, FaultInjector(FaultConfig(0.1, 0.1, seed)), 1000)

    first = pattern(42)
    assert first == pattern(42)
    assert first != pattern(43)
    assert 1600 < len(first) < 1990  # about 10 % of 2000 frames dropped
    bad = 0
    for aid, payload in first:
        try:
            decode(aid, payload)
        except CanCrcError:
            bad += 1
    assert 100 < bad < 300  # about 10 % of the sent ones corrupted


@pytest.mark.parametrize("probability", [-0.1, 1.5])
def test_probabilities_must_be_probabilities(probability: float) -> None:
    with pytest.raises(SensorSimError, match="drop_probability"):
        FaultConfig(drop_probability=probability)
