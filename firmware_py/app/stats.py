"""Per-cycle figures for the run's summary, kept in preallocated arrays.

:meth:`CycleStats.record` is called at the end of every cycle and only writes into arrays made
once (the latest ``capacity`` cycles are kept: a ring). The percentiles are computed after the
loop (:meth:`CycleStats.percentiles_us`, which allocates). Times come from the runtime's clock:
wall time on the robot, sim time in lockstep (where every period is exact and every round trip
and compute time is 0).
"""

from __future__ import annotations

import numpy as np

from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.state import ChainStatus


class CycleStats:
    """Period error, compute time and bus round trips of the latest ``capacity`` cycles."""

    def __init__(self, capacity: int, chain_count: int, period_ns: int) -> None:
        self.capacity = capacity
        self.period_ns = period_ns
        self.period_error_ns = np.zeros(capacity, dtype=np.int64)
        self.compute_ns = np.zeros(capacity, dtype=np.int64)
        self.round_trip_ns = np.zeros((capacity, chain_count), dtype=np.int64)
        self.bus_read_ns = np.zeros(capacity, dtype=np.int64)
        self._chain_count = chain_count
        self._views = tuple(
            memoryview(a.reshape(-1))
            for a in (self.period_error_ns, self.compute_ns, self.round_trip_ns, self.bus_read_ns)
        )
        self._bound_round_trips: np.ndarray | None = None
        self._round_trips: memoryview | None = None
        self.count = 0
        self.overruns = 0
        self.skipped_periods = 0
        self.first_wake_ns = 0
        self.last_wake_ns = 0

    def record(
        self, timing: CycleTiming, chains: ChainStatus, compute_ns: int, bus_read_ns: int = 0
    ) -> None:
        """Keep this cycle's figures (no allocation); ``bus_read_ns``: the cycle's bus read."""
        i = self.count % self.capacity
        if self.count == 0:
            self.first_wake_ns = timing.wake_ns
        views = self._views  # memoryviews: element stores and a byte copy, numpy's values
        views[0][i] = timing.period_ns - self.period_ns
        views[1][i] = compute_ns
        source = chains.round_trip_ns
        if source is not self._bound_round_trips:  # the state's arrays are never rebound
            self._bound_round_trips = source
            usable = source.dtype == np.int64 and source.shape == (self._chain_count,)
            self._round_trips = memoryview(source) if usable and source.flags.c_contiguous else None
        if self._round_trips is not None:
            width = self._chain_count
            views[2][i * width : (i + 1) * width] = self._round_trips
        else:
            self.round_trip_ns[i] = source
        views[3][i] = bus_read_ns
        self.count += 1
        self.overruns = timing.overruns
        self.skipped_periods = timing.skipped_total
        self.last_wake_ns = timing.wake_ns

    @property
    def kept(self) -> int:
        """Cycles whose figures are still held."""
        return min(self.count, self.capacity)

    @staticmethod
    def _percentiles_us(values: np.ndarray) -> tuple[float, float, float]:
        if values.size == 0:
            return 0.0, 0.0, 0.0
        p50, p99 = np.percentile(values, (50.0, 99.0))
        return float(p50) / 1e3, float(p99) / 1e3, float(values.max()) / 1e3

    def period_error_us(self) -> tuple[float, float, float]:
        """p50, p99 and max of |measured period - nominal| [us] (first cycle excluded)."""
        values = np.abs(self.period_error_ns[: self.kept])
        return self._percentiles_us(values[1:] if self.count <= self.capacity else values)

    def compute_us(self) -> tuple[float, float, float]:
        """p50, p99 and max of wake-to-bus-write compute time [us]."""
        return self._percentiles_us(self.compute_ns[: self.kept])

    def bus_read_us(self) -> tuple[float, float, float]:
        """p50, p99 and max of the cycle's bus read stage [us]."""
        return self._percentiles_us(self.bus_read_ns[: self.kept])

    def round_trip_us(self, chain: int) -> tuple[float, float, float]:
        """p50, p99 and max of chain ``chain``'s Sync Read round trip [us]."""
        return self._percentiles_us(self.round_trip_ns[: self.kept, chain])

    @property
    def deadline_miss_percent(self) -> float:
        """Cycles that began after their deadline, in % of all cycles."""
        return 100.0 * self.overruns / self.count if self.count else 0.0

    @property
    def elapsed_s(self) -> float:
        """From the first to the last cycle's wake [s]."""
        return (self.last_wake_ns - self.first_wake_ns) / 1e9
