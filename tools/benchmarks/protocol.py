"""The DYNAMIXEL codec benchmark behind ``strider bench protocol``.

One simulated 200 Hz bus cycle of the 20-motor robot on three RS-485 chains (6 + 6 + 8 motors:
legs on two chains, arms on the third), H54-200-S500-R control table:

* encode the three Sync Writes of goal current (Goal Torque, 604, int16),
* take the three prebuilt Sync Read requests (Present block, 611, 12 bytes),
* decode the 20 status replies (12 data bytes each, CRC-checked; two of them need stuffing),
  built beforehand by :func:`protocol.dxl.build_status` from realistic values.

Figures: per-cycle median and p99 in microseconds (``time.perf_counter_ns`` around each cycle,
garbage collector off), the growth of ``sys.getallocatedblocks()`` over 1 000 and 10 000 cycles
(after warm-up, ``gc.collect()``, ``gc.freeze()``, collector off), and a baseline measured in
the same run (:mod:`tools.benchmarks.protocol_baselines`): the same work through the ROBOTIS
``dynamixel_sdk`` when it is installed, and always through the general-purpose allocating API of
:mod:`protocol.dxl` (builders + stream parser).
"""

from __future__ import annotations

import gc
import itertools
import struct
import sys
import time
from collections.abc import Callable

import numpy as np

from protocol import tables
from protocol.dxl import MotorStatus, SyncReadRequest, SyncWriteEncoder, build_status
from tools.benchmarks.protocol_baselines import GenericCycle, SdkCycle

MODEL = "H54-200-S500-R"
CHAINS: tuple[tuple[int, ...], ...] = (
    tuple(range(1, 7)),
    tuple(range(7, 13)),
    tuple(range(13, 21)),
)
GOAL_MEDIAN_US = 150.0
GROWTH_CYCLES = (1_000, 10_000)
WARMUP_CYCLES = 200
SEED = 20


class Workload:
    """Everything a cycle needs, prebuilt: goals, replies, expected decoded values."""

    def __init__(self, seed: int = SEED) -> None:
        model = tables.model(MODEL)
        self.goal = model.item("goal_torque")
        self.block = model.present_block
        rng = np.random.default_rng(seed)
        self.goals = [rng.integers(-300, 301, len(ids)).astype(np.int64) for ids in CHAINS]
        self.rows: list[list[tuple[int, int, int]]] = []
        self.replies: list[bytes] = []
        for ids in CHAINS:
            rows = [
                (
                    int(rng.integers(-250961, 250962)),
                    int(rng.integers(-3000, 3001)),
                    int(rng.integers(-300, 301)),
                )
                for _ in ids
            ]
            if 3 in ids:
                rows[ids.index(3)] = (-131073, 12, -40)  # position FF FF FD FF: stuffed
            if 15 in ids:
                rows[ids.index(15)] = (-100, 253, 5)  # ... FF FF | FD 00 ...: stuffed
            self.rows.append(rows)
            self.replies.append(
                b"".join(build_status(i, 0, self.pack(r)) for i, r in zip(ids, rows, strict=True))
            )
        self.stuffing_bytes = sum(len(r) for r in self.replies) - sum(
            len(ids) * (11 + self.block.length) for ids in CHAINS
        )

    def pack(self, row: tuple[int, int, int]) -> bytes:
        """A present block (position, velocity, current) as the device sends it."""
        data = bytearray(self.block.length)
        for field, value in zip(self.block.fields, row, strict=True):
            fmt = {1: "b", 2: "h", 4: "i"}[field.size]
            struct.pack_into(
                "<" + (fmt if field.signed else fmt.upper()), data, field.offset, value
            )
        return bytes(data)


class HotPathCycle:
    """The allocation-free path: preallocated encoders, requests and decoders."""

    name = "protocol.dxl hot path"

    def __init__(self, work: Workload) -> None:
        self.work = work
        g, b = work.goal, work.block
        self.encoders = [
            SyncWriteEncoder(g.address, g.size, ids, signed=g.signed) for ids in CHAINS
        ]
        self.requests = [SyncReadRequest(b.address, b.length, ids) for ids in CHAINS]
        self.decoders = [r.decoder(b.fields) for r in self.requests]

    def __call__(self) -> None:
        work = self.work
        for k in range(len(CHAINS)):
            self.encoders[k].encode(work.goals[k])
            self.requests[k].packet  # noqa: B018 - prebuilt, sent as is
            self.decoders[k].decode(work.replies[k])

    def check(self) -> int:
        """Motors decoded correctly (raises if any value is wrong)."""
        ok = 0
        for decoder, rows in zip(self.decoders, self.work.rows, strict=True):
            if decoder.status.tolist() != [MotorStatus.OK] * len(rows):
                raise RuntimeError(f"decoder status {decoder.status.tolist()} for {decoder.ids}")
            for column, field in enumerate(self.work.block.fields):
                if decoder.values[field.name].tolist() != [row[column] for row in rows]:
                    raise RuntimeError(f"wrong {field.name} decoded for {decoder.ids}")
            ok += len(rows)
        return ok


def time_cycles(cycle: Callable[[], None], cycles: int) -> np.ndarray:
    """Nanoseconds of each of ``cycles`` calls, collector off, after a short warm-up."""
    times = np.zeros(cycles, dtype=np.int64)
    for _ in range(min(WARMUP_CYCLES, cycles)):
        cycle()
    clock = time.perf_counter_ns
    gc.disable()
    try:
        for n in range(cycles):
            start = clock()
            cycle()
            times[n] = clock() - start
    finally:
        gc.enable()
    return times


def allocation_growth(cycle: Callable[[], None], cycles: int) -> int:
    """Growth of ``sys.getallocatedblocks()`` over ``cycles`` cycles, collector frozen and off.

    The counts go into a preallocated array and the loop iterates over ``None`` (no loop-variable
    int alive at the second count), so the measurement adds no block: a clean hot path reads 0.
    """
    for _ in range(WARMUP_CYCLES):
        cycle()
    counts = np.zeros(2, dtype=np.int64)
    gc.collect()
    gc.freeze()
    gc.disable()
    try:
        for _ in range(WARMUP_CYCLES):  # refill the free lists gc.collect() emptied
            cycle()
        loop = itertools.repeat(None, cycles)
        counts[0] = sys.getallocatedblocks()
        for _ in loop:
            cycle()
        counts[1] = sys.getallocatedblocks()
    finally:
        gc.enable()
        gc.unfreeze()
    return int(counts[1] - counts[0])


def _us(times: np.ndarray, q: float) -> float:
    return round(float(np.percentile(times, q)) / 1e3, 2)


def run_benchmark(cycles: int = 10_000, baseline_cycles: int | None = None) -> dict[str, object]:
    """Run everything; return the JSON-ready result (keys carry units)."""
    work = Workload()
    hot = HotPathCycle(work)
    hot()
    motors_ok = hot.check()
    times = time_cycles(hot, cycles)
    growth = {n: allocation_growth(hot, n) for n in GROWTH_CYCLES}
    if baseline_cycles is None:
        baseline_cycles = max(10, cycles // 10)
    generic = time_cycles(GenericCycle(CHAINS, work), baseline_cycles)
    try:
        sdk_cycle = SdkCycle(CHAINS, work)
    except ImportError:  # the SDK is a dev dependency; fall back to the generic API
        baseline_name, baseline = GenericCycle.name, generic
    else:
        baseline_name, baseline = sdk_cycle.name, time_cycles(sdk_cycle, baseline_cycles)
    median = _us(times, 50)
    baseline_median = _us(baseline, 50)
    tx = sum(e.length for e in hot.encoders) + sum(len(r.packet) for r in hot.requests)
    return {
        "motors": sum(len(ids) for ids in CHAINS),
        "chains": len(CHAINS),
        "motors_ok": motors_ok,
        "cycles": cycles,
        "cycle_median_us": median,
        "cycle_p99_us": _us(times, 99),
        "cycle_min_us": round(float(times.min()) / 1e3, 2),
        "goal_median_us": GOAL_MEDIAN_US,
        "within_goal": median <= GOAL_MEDIAN_US,
        "allocated_blocks_growth_1000": growth[1_000],
        "allocated_blocks_growth_10000": growth[10_000],
        "tx_bytes_per_cycle": tx,
        "rx_bytes_per_cycle": sum(len(r) for r in work.replies),
        "stuffing_bytes_per_cycle": work.stuffing_bytes,
        "baseline_name": baseline_name,
        "baseline_cycles": baseline_cycles,
        "baseline_cycle_median_us": baseline_median,
        "baseline_cycle_p99_us": _us(baseline, 99),
        "speedup_vs_baseline": round(baseline_median / median, 2) if median else 0.0,
        "generic_api_cycle_median_us": _us(generic, 50),
    }


def format_report(result: dict[str, object]) -> str:
    """Human-readable lines of a :func:`run_benchmark` result."""
    return (
        f"DYNAMIXEL codec, one 200 Hz cycle: {result['motors']} motors on {result['chains']} "
        f"chains ({MODEL}; Sync Write 604 int16, Sync Read 611 x 12 bytes)\n"
        f"  hot path      median {result['cycle_median_us']:8.1f} us   "
        f"p99 {result['cycle_p99_us']:8.1f} us   ({result['cycles']} cycles; "
        f"goal <= {result['goal_median_us']:g} us median)\n"
        f"  allocated blocks growth: {result['allocated_blocks_growth_1000']} over 1000 cycles, "
        f"{result['allocated_blocks_growth_10000']} over 10000 cycles\n"
        f"  baseline      median {result['baseline_cycle_median_us']:8.1f} us   "
        f"p99 {result['baseline_cycle_p99_us']:8.1f} us   ({result['baseline_name']}, "
        f"{result['baseline_cycles']} cycles) -> {result['speedup_vs_baseline']}x\n"
        f"  generic API   median {result['generic_api_cycle_median_us']:8.1f} us   "
        f"(builders + StreamParser)\n"
        f"  wire: {result['tx_bytes_per_cycle']} B out, {result['rx_bytes_per_cycle']} B in "
        f"({result['stuffing_bytes_per_cycle']} stuffing bytes)"
    )
