"""Time for the runtime: the ``Clock`` protocol, per-cycle timing and the lockstep ``SimClock``.

Nothing in ``firmware_py`` reads the wall clock or sleeps except through a ``Clock``. A clock
paces cycles on a grid of absolute deadlines ``t0 + k * period`` in integer nanoseconds and
reports each cycle's timing into one preallocated :class:`CycleTiming` (no allocation per cycle).
The wall implementation is :class:`firmware_py.runtime.wall_clock.WallClock`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from firmware_py.errors import FirmwareError
from protocol.telemetry.codes import TimeBase

PERIOD_200HZ_NS = 5_000_000
"""The control period: 5 ms."""


class ClockError(FirmwareError, ValueError):
    """A clock was configured wrongly (names the parameter)."""


class CycleTiming:
    """Timing of the current cycle, updated in place by the clock (integers, ns).

    Attributes:
        cycle: index of this cycle (0 for the first after ``start``), counting executed cycles.
        scheduled_ns: the deadline this cycle was due at.
        wake_ns: when the clock returned.
        slack_ns: deadline minus the time ``wait_next`` was entered (negative: overrun).
        lateness_ns: ``wake_ns - scheduled_ns``.
        period_ns: measured ``wake_ns`` minus the previous ``wake_ns``.
        skipped: whole periods skipped at this wait; ``skipped_total`` since start.
        overran: 1 if this wait began after its deadline; ``overruns`` counts them since start.
    """

    __slots__ = (
        "cycle",
        "lateness_ns",
        "overran",
        "overruns",
        "period_ns",
        "scheduled_ns",
        "skipped",
        "skipped_total",
        "slack_ns",
        "wake_ns",
    )

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Back to the state before the first cycle."""
        self.cycle = -1
        self.scheduled_ns = 0
        self.wake_ns = 0
        self.slack_ns = 0
        self.lateness_ns = 0
        self.period_ns = 0
        self.skipped = 0
        self.skipped_total = 0
        self.overran = 0
        self.overruns = 0


class Clock(Protocol):
    """Paces the cycles. ``wait_next`` returns the shared, updated :class:`CycleTiming`."""

    period_ns: int
    time_base: TimeBase
    timing: CycleTiming

    def start(self) -> None:
        """Anchor the deadline grid: the first deadline is one period from now."""
        ...

    def wait_next(self) -> CycleTiming:
        """Block until the next deadline (skipping whole periods already missed)."""
        ...

    def now_ns(self) -> int:
        """The current time in this clock's time base [ns]."""
        ...


def check_period(period_ns: int) -> int:
    """``period_ns`` if it is a positive int, else :class:`ClockError`."""
    if not isinstance(period_ns, int) or isinstance(period_ns, bool) or period_ns <= 0:
        raise ClockError(f"period_ns must be a positive int of nanoseconds, got {period_ns!r}")
    return period_ns


class SimClock:
    """Lockstep simulated time: waiting for the next period *is* stepping the world.

    ``wait_next`` calls ``advance(dt_ns)`` with the time up to the next deadline (one period),
    which steps the emulated plant, then moves the time forward. Time is an exact integer count
    of nanoseconds since ``start_ns``; work done inside a cycle takes no simulated time, so the
    slack is always one period and nothing ever overruns. Deterministic by construction.
    """

    time_base = TimeBase.SIM

    def __init__(
        self,
        period_ns: int = PERIOD_200HZ_NS,
        advance: Callable[[int], None] | None = None,
        start_ns: int = 0,
    ) -> None:
        self.period_ns = check_period(period_ns)
        self._advance = advance
        self._start_ns = int(start_ns)
        self._now_ns = self._start_ns
        self._next_ns = self._start_ns + period_ns
        self._started = False
        self.timing = CycleTiming()

    def start(self) -> None:
        self._now_ns = self._start_ns
        self._next_ns = self._start_ns + self.period_ns
        self.timing.reset()
        self._started = True

    def now_ns(self) -> int:
        return self._now_ns

    def wait_next(self) -> CycleTiming:
        if not self._started:
            self.start()
        t = self.timing
        dt_ns = self._next_ns - self._now_ns
        if self._advance is not None:
            self._advance(dt_ns)
        previous_wake = t.wake_ns if t.cycle >= 0 else self._now_ns
        self._now_ns = self._next_ns
        self._next_ns += self.period_ns
        t.cycle += 1
        t.scheduled_ns = self._now_ns
        t.wake_ns = self._now_ns
        t.slack_ns = dt_ns
        t.lateness_ns = 0
        t.period_ns = self._now_ns - previous_wake
        t.skipped = 0
        t.overran = 0
        return t
