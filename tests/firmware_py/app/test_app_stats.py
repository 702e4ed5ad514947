"""The run's per-cycle figures: written into their ring as numpy's element assignment would."""

from __future__ import annotations

import numpy as np

from firmware_py.app.stats import CycleStats
from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.state import ChainStatus


def test_record_keeps_the_latest_cycles_exactly() -> None:
    rng = np.random.default_rng(1)
    stats = CycleStats(capacity=7, chain_count=3, period_ns=5_000_000)
    chains = ChainStatus.create(3)
    other = ChainStatus.create(3)  # a state whose round trips the byte copy cannot take
    other.round_trip_ns = np.zeros(3, dtype=np.int32)
    period = np.zeros(7, np.int64)
    compute, trips, reads = period.copy(), np.zeros((7, 3), np.int64), period.copy()
    timing = CycleTiming()
    for k in range(30):
        state = other if k % 10 == 9 else chains
        state.round_trip_ns[:] = rng.integers(0, 2**20, 3)
        timing.period_ns, timing.wake_ns = int(rng.integers(4_000_000, 6_000_000)), k
        busy, read = int(rng.integers(0, 10**6)), int(rng.integers(0, 10**5))
        stats.record(timing, state, busy, read)
        i = k % 7
        period[i], compute[i], reads[i] = timing.period_ns - 5_000_000, busy, read
        trips[i] = state.round_trip_ns
        assert stats.period_error_ns.tolist() == period.tolist()
        assert stats.compute_ns.tolist() == compute.tolist()
        assert stats.round_trip_ns.tolist() == trips.tolist()
        assert stats.bus_read_ns.tolist() == reads.tolist()
    assert stats.count == 30 and stats.kept == 7
