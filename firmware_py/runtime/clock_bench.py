"""Measure a clock's pacing: period error and wake lateness, from its own timing reports."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from firmware_py.runtime.clock import Clock, ClockError


@dataclass(frozen=True, slots=True)
class ClockBenchResult:
    """Figures of one run (microseconds unless the name says otherwise).

    Period error is ``|measured period - nominal period|``; lateness is wake time minus the
    scheduled deadline.
    """

    cycles: int
    period_ms: float
    period_error_p50_us: float
    period_error_p99_us: float
    period_error_max_us: float
    lateness_p50_us: float
    lateness_p99_us: float
    lateness_max_us: float
    overruns: int
    skipped_cycles: int

    def as_dict(self) -> dict[str, float | int]:
        """The figures as one JSON-ready mapping (keys carry the unit)."""
        return asdict(self)


def bench_clock(clock: Clock, cycles: int) -> ClockBenchResult:
    """Run ``clock`` for ``cycles`` empty cycles (after ``start``) and summarise its timing."""
    if cycles < 2:
        raise ClockError(f"bench_clock: cycles must be >= 2, got {cycles}")
    periods_ns = np.zeros(cycles, dtype=np.int64)
    lateness_ns = np.zeros(cycles, dtype=np.int64)
    clock.start()
    for i in range(cycles):
        t = clock.wait_next()
        periods_ns[i] = t.period_ns
        lateness_ns[i] = t.lateness_ns
    # The first period is measured from start(), not from a wake: leave it out.
    error_us = np.abs(periods_ns[1:] - clock.period_ns) / 1e3
    late_us = lateness_ns / 1e3
    return ClockBenchResult(
        cycles=cycles,
        period_ms=clock.period_ns / 1e6,
        period_error_p50_us=float(np.percentile(error_us, 50)),
        period_error_p99_us=float(np.percentile(error_us, 99)),
        period_error_max_us=float(error_us.max()),
        lateness_p50_us=float(np.percentile(late_us, 50)),
        lateness_p99_us=float(np.percentile(late_us, 99)),
        lateness_max_us=float(late_us.max()),
        overruns=clock.timing.overruns,
        skipped_cycles=clock.timing.skipped_total,
    )
