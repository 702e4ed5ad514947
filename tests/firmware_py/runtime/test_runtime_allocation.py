"""Steady state of the executive (fakes + telemetry record + ring) does not allocate.

Method (runtime.md): warm up, ``gc.collect(); gc.freeze()`` (done by ``Executive.run``), then the
growth of ``sys.getallocatedblocks()`` between N and 10*N cycles must not scale with N, and the
collector must never run inside the loop.
"""

from __future__ import annotations

import gc
import sys

import pytest
from runtime_fakes import CHAINS, JOINTS, FakeBus, Log, make_executive

from firmware_py.runtime.executive import ExecutiveConfig
from firmware_py.telemetry.ring import DropPolicy, Ring
from firmware_py.telemetry.writer import RingTelemetry
from protocol.telemetry.codes import RuntimeState, SafetyEvent, TimeBase
from protocol.telemetry.schema import TelemetrySchema

N = 300
START = 100  # cycle of the first sample, well after the warm-up
WARMUP = 50


class SamplingBus(FakeBus):
    """Samples the allocated block count at three cycles, into preallocated slots."""

    def __init__(self, ring: Ring | None) -> None:
        super().__init__(Log(enabled=False), record_writes=False)
        self.marks = {START: 0, START + N: 1, START + 10 * N: 2}
        self.blocks = [0, 0, 0]
        self.gc_enabled_in_loop = True
        self.in_steady = False
        self.ring = ring
        self.buffer = bytearray(ring.slot_size) if ring is not None else None

    def read(self, joints, chains, cycle: int) -> None:
        super().read(joints, chains, cycle)
        if self.ring is not None:  # the consumer side of the hand-off, drained in lockstep
            while self.ring.pop_into(self.buffer):
                pass
        index = self.marks.get(cycle)
        if index is not None:
            self.blocks[index] = sys.getallocatedblocks()
            if index == 0:
                self.in_steady = True
                self.gc_enabled_in_loop = gc.isenabled()


@pytest.mark.parametrize(
    ("consumer", "in_record"),
    [(False, False), (True, False), (True, True)],
    ids=["ring-overwrites", "ring-drained", "state-in-record"],
)
def test_steady_state_does_not_allocate_and_never_collects(consumer: bool, in_record: bool) -> None:
    schema = TelemetrySchema(JOINTS, CHAINS)
    ring = Ring(schema.record_size, 64, DropPolicy.OLDEST)
    telemetry = RingTelemetry(schema, TimeBase.SIM, ring)
    state, command = telemetry.state_in_record() if in_record else (None, None)
    script = {
        1: SafetyEvent.OPERATOR_START,
        2: SafetyEvent.CHECKS_PASSED,
        3: SafetyEvent.OPERATOR_STAND,
        4: SafetyEvent.OPERATOR_WALK,
    }
    executive = make_executive(
        telemetry=telemetry,
        config=ExecutiveConfig(warmup_cycles=WARMUP),
        record_writes=False,
        script=script,
        state=state,
        command=command,
    )
    bus = SamplingBus(ring if consumer else None)
    executive.bus = bus
    collections = []

    def on_gc(phase: str, info: dict) -> None:
        if phase == "start" and bus.in_steady:
            collections.append(info["generation"])

    gc.callbacks.append(on_gc)
    try:
        ran = executive.run(max_cycles=START + 10 * N + 1)
    finally:
        gc.callbacks.remove(on_gc)
    assert ran == START + 10 * N + 1
    assert executive.safety.state is RuntimeState.WALK and executive.exceptions == 0
    assert ring.pushed == ran
    growth_n = bus.blocks[1] - bus.blocks[0]
    growth_10n = bus.blocks[2] - bus.blocks[0]
    # A loop leaking one block per cycle would grow by 9 * N = 2700 more over 10 N.
    assert growth_10n - growth_n < 30, (growth_n, growth_10n)
    assert not bus.gc_enabled_in_loop
    assert collections == []
