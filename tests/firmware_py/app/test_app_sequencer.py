"""The run sequence in the loop (CHECK -> READY -> STAND, duration stop) and the cycle figures,
driven cycle by cycle with a real Safety and fake timing."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_py.app.config import RunConfig
from firmware_py.app.sequencer import Sequencer
from firmware_py.app.stats import CycleStats
from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.fault_monitor import JointLimits, SafetyConfig
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import JointCommand, RobotState
from protocol.telemetry.codes import RuntimeState, SafetyEvent

PERIOD_NS = 5_000_000


class Loop:
    """Safety + sequencer stepped like the executive does (safety, then the tail)."""

    def __init__(self, **run: object) -> None:
        self.safety = Safety(JointLimits.uniform(20))
        self.sequencer = Sequencer(RunConfig(**run), self.safety, SafetyConfig())
        self.state = RobotState.create(20, 3)
        self.command = JointCommand.create(20)
        self.timing = CycleTiming()
        self.safety.handle(SafetyEvent.OPERATOR_START)
        self.sensors_fresh = True

    def cycle(self, overran: bool = False) -> RuntimeState:
        t = self.timing
        t.overran = int(overran)
        t.overruns += t.overran
        t.cycle += 1
        t.wake_ns = t.cycle * PERIOD_NS
        self.state.cycle = t.cycle
        if self.sensors_fresh:
            s = self.state.sensors
            s.imu.last_update_cycle = s.ft_left.last_update_cycle = s.ft_right.last_update_cycle = (
                t.cycle
            )
        self.safety.step(self.state, self.command, t)
        self.sequencer.step(self.state, t)
        return self.safety.state


def test_checks_pass_after_the_good_cycles_then_stand_then_stop_after_the_duration() -> None:
    loop = Loop(check_cycles=5, duration_s=0.1)
    states = [loop.cycle() for _ in range(60)]
    assert states[:5] == [RuntimeState.CHECK] * 5
    assert states[5] is RuntimeState.READY and states[6] is RuntimeState.STAND
    stop = states.index(RuntimeState.SAFE)
    assert stop == 21  # the stop posted at 0.1 s (cycle 20) is applied in the next cycle
    assert states[stop + 20] is RuntimeState.OFF  # 20 damping cycles
    changes = [(to.name, event.name) for _, _, to, event in loop.sequencer.transition_list()]
    assert changes == [
        ("CHECK", "OPERATOR_START"),
        ("READY", "CHECKS_PASSED"),
        ("STAND", "OPERATOR_STAND"),
        ("SAFE", "OPERATOR_STOP"),
        ("OFF", "SAFE_SEQUENCE_DONE"),
    ]


def test_a_silent_motor_keeps_check_from_passing_and_the_timeout_names_it() -> None:
    loop = Loop(check_cycles=5, check_timeout_s=0.05)
    loop.state.joints.missing[6] = 1
    loop.sensors_fresh = False
    states = [loop.cycle() for _ in range(15)]
    assert RuntimeState.READY not in states and states[-1] is RuntimeState.OFF
    assert loop.safety.last_event is SafetyEvent.CHECKS_FAILED
    assert "motors not answering: IDs [7]" in loop.sequencer.failure
    assert "imu never seen" in loop.sequencer.failure


def test_start_up_overruns_keep_check_until_few_are_left_in_the_overrun_window() -> None:
    loop = Loop(check_cycles=5)
    states = [loop.cycle(overran=k < 12) for k in range(400)]  # a slow start: 12 overruns
    ready = states.index(RuntimeState.READY)
    window = SafetyConfig().overrun_window_cycles
    # fewer than 5 (half the storm count) left in the window once the one at cycle 8 (of
    # cycles 1..12) has left it: passed at cycle 208, READY from the next (list index 208)
    assert ready == 8 + window
    assert states[ready + 1] is RuntimeState.STAND and states[-1] is RuntimeState.STAND


def test_occasional_overruns_do_not_hold_check() -> None:
    loop = Loop(check_cycles=5)
    states = [loop.cycle(overran=k % 50 == 0) for k in range(60)]  # 2 % of the cycles
    assert RuntimeState.STAND in states


def test_read_only_stays_ready_with_torque_off() -> None:
    loop = Loop(check_cycles=2, read_only=True)
    states = [loop.cycle() for _ in range(30)]
    assert states[-1] is RuntimeState.READY
    assert loop.command.mode == 0  # CommandMode.TORQUE_OFF


def test_cycle_stats_percentiles_and_deadline_misses() -> None:
    stats = CycleStats(capacity=2000, chain_count=3, period_ns=PERIOD_NS)
    state = RobotState.create(20, 3)
    timing = CycleTiming()
    errors = np.r_[np.zeros(899), np.full(100, 100_000), [2_000_000]]  # periods 1..1000
    for k in range(1001):
        timing.cycle = k
        timing.wake_ns = k * PERIOD_NS
        timing.period_ns = PERIOD_NS + int(errors[k - 1]) if k else PERIOD_NS
        timing.overruns = 1 if k >= 1000 else 0
        state.chains.round_trip_ns[:] = (100_000, 200_000, 300_000 + k)
        stats.record(timing, state.chains, 50_000)
    p50, p99, peak = stats.period_error_us()
    assert p50 == 0.0 and p99 == pytest.approx(100.0) and peak == pytest.approx(2000.0)
    assert stats.round_trip_us(1)[0] == pytest.approx(200.0)
    assert stats.round_trip_us(2)[2] == pytest.approx(300.0 + 1.0)
    assert stats.deadline_miss_percent == pytest.approx(100 / 1001)
    assert stats.compute_us() == (50.0, 50.0, 50.0)
