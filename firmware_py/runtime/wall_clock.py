"""The wall clock: CLOCK_MONOTONIC, absolute deadlines, a short spin tail, overrun counting.

Deadlines are ``t_next += period`` in integer nanoseconds of ``time.monotonic_ns`` (never a
relative sleep, so errors do not accumulate). The wait sleeps with an absolute
``clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`` (through ctypes: Python 3.11 has none) until
``spin_ns`` before the deadline, then spins on the clock, because a sleeping thread wakes
0.1-0.2 ms late on a stock kernel. A wait entered after its deadline is an overrun: the whole
periods already missed are skipped (counted, never made up) and the cycle runs at once, late but
on the grid. This module is the only place in ``firmware_py`` that reads the wall clock or sleeps.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import time
from collections.abc import Callable

from firmware_py.runtime.clock import PERIOD_200HZ_NS, ClockError, CycleTiming, check_period
from protocol.telemetry.codes import TimeBase

DEFAULT_SPIN_NS = 300_000
_CLOCK_MONOTONIC = 1
_TIMER_ABSTIME = 1
_NS_PER_S = 1_000_000_000


class _Timespec(ctypes.Structure):
    _fields_ = (("tv_sec", ctypes.c_long), ("tv_nsec", ctypes.c_long))


def absolute_sleeper() -> Callable[[int], None]:
    """A function sleeping until an absolute CLOCK_MONOTONIC time [ns].

    ``clock_nanosleep`` with ``TIMER_ABSTIME`` where libc has it (retried on EINTR, which is
    correct for an absolute deadline); otherwise ``time.sleep`` of the remaining time.
    """
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        nanosleep = libc.clock_nanosleep
    except (OSError, AttributeError):
        return _relative_sleep_until
    nanosleep.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.POINTER(_Timespec), ctypes.c_void_p)
    nanosleep.restype = ctypes.c_int
    request = _Timespec()
    request_ref = ctypes.byref(request)

    def sleep_until(deadline_ns: int) -> None:
        request.tv_sec = deadline_ns // _NS_PER_S
        request.tv_nsec = deadline_ns % _NS_PER_S
        while nanosleep(_CLOCK_MONOTONIC, _TIMER_ABSTIME, request_ref, None) == errno.EINTR:
            pass

    return sleep_until


def _relative_sleep_until(deadline_ns: int) -> None:
    remaining_ns = deadline_ns - time.monotonic_ns()
    if remaining_ns > 0:
        time.sleep(remaining_ns / _NS_PER_S)


class WallClock:
    """Real time at a fixed period, for the robot and real-time simulation.

    Args:
        period_ns: the cycle period [ns], 5 ms by default.
        spin_ns: how long before each deadline to stop sleeping and spin [ns].
        time_ns: the time source [ns]; ``time.monotonic_ns`` (inject a fake for tests).
        sleep_until_ns: sleeps until an absolute time of ``time_ns`` [ns]; the ctypes
            ``clock_nanosleep`` by default (inject a fake for tests).
    """

    time_base = TimeBase.MONOTONIC

    def __init__(
        self,
        period_ns: int = PERIOD_200HZ_NS,
        spin_ns: int = DEFAULT_SPIN_NS,
        time_ns: Callable[[], int] = time.monotonic_ns,
        sleep_until_ns: Callable[[int], None] | None = None,
    ) -> None:
        self.period_ns = check_period(period_ns)
        if not isinstance(spin_ns, int) or not 0 <= spin_ns < period_ns:
            raise ClockError(f"spin_ns must be an int in [0, period_ns), got {spin_ns!r}")
        self.spin_ns = spin_ns
        self._time_ns = time_ns
        self._sleep_until = sleep_until_ns if sleep_until_ns is not None else absolute_sleeper()
        self._next_ns = 0
        self._started = False
        self.timing = CycleTiming()

    def start(self) -> None:
        now = self._time_ns()
        self._next_ns = now + self.period_ns
        self.timing.reset()
        self.timing.wake_ns = now  # so that the first measured period is from start()
        self._started = True

    def now_ns(self) -> int:
        return self._time_ns()

    def wait_next(self) -> CycleTiming:
        if not self._started:
            self.start()
        t = self.timing
        period = self.period_ns
        deadline = self._next_ns
        now = self._time_ns()
        slack = deadline - now
        skipped = 0
        if slack < 0:
            # Overrun: drop the periods wholly missed; the deadline stays on the grid, in
            # (now - period, now], and the cycle starts at once.
            skipped = -slack // period
            deadline += skipped * period
            t.overran = 1
            t.overruns += 1
        else:
            t.overran = 0
            if slack > self.spin_ns:
                self._sleep_until(deadline - self.spin_ns)
            while self._time_ns() < deadline:
                pass
        wake = self._time_ns()
        t.cycle += 1
        t.period_ns = wake - t.wake_ns
        t.scheduled_ns = deadline
        t.wake_ns = wake
        t.slack_ns = slack
        t.lateness_ns = wake - deadline
        t.skipped = skipped
        t.skipped_total += skipped
        self._next_ns = deadline + period
        return t
