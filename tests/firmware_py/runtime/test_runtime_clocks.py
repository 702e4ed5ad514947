"""SimClock (lockstep, deterministic); WallClock (absolute deadlines, overruns) on fake time."""

from __future__ import annotations

import pytest

from firmware_py.runtime.clock import ClockError, SimClock
from firmware_py.runtime.wall_clock import WallClock, absolute_sleeper
from protocol.telemetry.codes import TimeBase

P = 5_000_000


def run_sim(cycles: int) -> list[tuple[int, ...]]:
    advanced: list[int] = []
    clock = SimClock(P, advance=advanced.append)
    clock.start()
    out = []
    for _ in range(cycles):
        t = clock.wait_next()
        out.append((t.cycle, t.scheduled_ns, t.wake_ns, t.slack_ns, t.period_ns, t.skipped))
    assert advanced == [P] * cycles  # time passing is the world being stepped
    return out


def test_sim_clock_is_deterministic_and_exact() -> None:
    first = run_sim(1000)
    assert first == run_sim(1000)
    assert first[0] == (0, P, P, P, P, 0)
    assert first[-1][2] == 1000 * P  # integer ns: no drift after many cycles
    assert SimClock().time_base is TimeBase.SIM


def test_sim_clock_time_moves_only_when_waiting() -> None:
    seen = []
    clock = SimClock(P, advance=lambda dt: seen.append(clock.now_ns()))
    clock.start()
    assert clock.now_ns() == 0
    clock.wait_next()
    clock.wait_next()
    assert seen == [0, P]  # the world is stepped from the previous cycle's time
    assert clock.now_ns() == 2 * P


class FakeTime:
    """A monotonic clock the test moves; each read costs ``read_cost_ns`` (so spins end)."""

    def __init__(self, start_ns: int = 1_000_000_000, read_cost_ns: int = 1_000) -> None:
        self.now = start_ns
        self.read_cost_ns = read_cost_ns
        self.sleeps: list[int] = []
        self.wake_latency_ns = 0

    def time_ns(self) -> int:
        self.now += self.read_cost_ns
        return self.now

    def sleep_until(self, deadline_ns: int) -> None:
        self.sleeps.append(deadline_ns)
        self.now = max(self.now, deadline_ns + self.wake_latency_ns)

    def work(self, ns: int) -> None:
        self.now += ns


def wall(fake: FakeTime, spin_ns: int = 300_000) -> WallClock:
    return WallClock(P, spin_ns, time_ns=fake.time_ns, sleep_until_ns=fake.sleep_until)


def test_wall_clock_sleeps_to_absolute_deadlines_then_spins() -> None:
    fake = FakeTime()
    fake.wake_latency_ns = 40_000  # the sleep wakes late; the deadline grid must not move
    clock = wall(fake)
    clock.start()
    t0 = fake.now
    for k in range(1, 6):
        fake.work(1_234_567)  # whatever the work takes, deadlines stay t0 + k * P
        t = clock.wait_next()
        assert t.scheduled_ns == t0 + k * P
        assert fake.sleeps[-1] == t0 + k * P - 300_000  # sleep until the spin tail starts
        assert t.wake_ns >= t.scheduled_ns
        assert t.overran == 0 and t.skipped == 0
    assert t.overruns == 0 and t.cycle == 4
    assert clock.time_base is TimeBase.MONOTONIC


def test_wall_clock_spins_without_sleeping_inside_the_tail() -> None:
    fake = FakeTime()
    clock = wall(fake)
    clock.start()
    fake.work(P - 200_000)  # 0.2 ms left: less than the 0.3 ms tail
    t = clock.wait_next()
    assert fake.sleeps == []
    assert t.wake_ns >= t.scheduled_ns and t.lateness_ns < 2 * fake.read_cost_ns


def test_slow_cycle_counts_an_overrun_and_skips_whole_periods() -> None:
    fake = FakeTime()
    clock = wall(fake)
    clock.start()
    t0 = fake.now
    t = clock.wait_next()  # cycle 0 due at t0 + P
    assert t.scheduled_ns == t0 + P
    fake.work(3 * P + 1_000_000)  # cycle 0's work runs 3.2 periods
    t = clock.wait_next()
    # Deadlines t0+2P, t0+3P, t0+4P have passed: 2P and 3P are skipped whole, 4P runs late.
    assert t.overran == 1 and t.overruns == 1
    assert t.skipped == 2 and t.skipped_total == 2
    assert t.scheduled_ns == t0 + 4 * P
    assert t.slack_ns < 0 and t.lateness_ns > 0
    t = clock.wait_next()  # back on the grid, no new overrun
    assert t.scheduled_ns == t0 + 5 * P
    assert t.overran == 0 and t.overruns == 1 and t.skipped == 0 and t.skipped_total == 2
    assert t.cycle == 2


def test_slightly_late_cycle_is_an_overrun_without_skipping() -> None:
    fake = FakeTime()
    clock = wall(fake)
    clock.start()
    t0 = fake.now
    clock.wait_next()
    fake.work(P + 100_000)
    t = clock.wait_next()
    assert (t.overran, t.skipped, t.scheduled_ns) == (1, 0, t0 + 2 * P)
    assert t.lateness_ns >= 100_000


def test_measured_period_is_wake_to_wake() -> None:
    fake = FakeTime(read_cost_ns=0)
    fake.wake_latency_ns = 300_000  # wakes exactly at the deadline (the spin tail is 0.3 ms)
    clock = wall(fake)
    clock.start()
    periods = []
    for _ in range(4):
        periods.append(clock.wait_next().period_ns)
    assert periods == [P] * 4


def test_bad_configuration_is_refused() -> None:
    with pytest.raises(ClockError, match="period_ns"):
        WallClock(0)
    with pytest.raises(ClockError, match="spin_ns"):
        WallClock(P, spin_ns=P)
    with pytest.raises(ClockError, match="period_ns"):
        SimClock(2.5)  # type: ignore[arg-type]


def test_absolute_sleeper_returns_for_a_past_deadline() -> None:
    sleep_until = absolute_sleeper()
    sleep_until(0)  # long past: must return at once (no timing asserted)
