"""The cyclic executive with fakes: tick order, plan slot, the cycle boundary, signals."""

from __future__ import annotations

import signal
import threading

import numpy as np
import pytest
from runtime_fakes import Log, make_executive

from firmware_py.errors import FirmwareError
from firmware_py.runtime.executive import TICK_SEQUENCE, ExecutiveConfig, install_stop_signals
from firmware_py.runtime.fault_monitor import SafetyConfig
from protocol.telemetry.codes import CommandMode, RuntimeState, SafetyEvent

DAMP = int(CommandMode.DAMP)
OFF = int(CommandMode.TORQUE_OFF)
CURRENT = int(CommandMode.CURRENT)


def test_tick_order_is_exactly_the_documented_sequence() -> None:
    log = Log()
    executive = make_executive(log)
    executive.run(max_cycles=3)
    without_plan = tuple(stage for stage in TICK_SEQUENCE if stage != "plan")
    expected = [(s, 0) for s in TICK_SEQUENCE] + [(s, 1) for s in without_plan]
    expected += [(s, 2) for s in without_plan]
    assert log.calls == expected
    assert TICK_SEQUENCE == (
        "bus_read", "sensors", "estimate", "plan", "control", "safety", "bus_write", "telemetry",
    )  # fmt: skip


def plan_cycles(log: Log) -> list[int]:
    return [cycle for stage, cycle in log.calls if stage == "plan"]


def test_plan_slot_fires_every_20th_cycle() -> None:
    log = Log()
    executive = make_executive(log)
    executive.run(max_cycles=101)
    assert plan_cycles(log) == [0, 20, 40, 60, 80, 100]
    assert executive.plans == 6


def test_plan_runs_on_demand_and_on_a_detected_push() -> None:
    log = Log()
    executive = make_executive(log)
    executive.estimator.push_at = 7
    executive.clock.start()
    for cycle in range(30):
        if cycle == 12:
            executive.request_plan()
        executive.tick(executive.clock.wait_next())
    assert plan_cycles(log) == [0, 7, 12, 20]


def test_plan_slot_is_configurable() -> None:
    log = Log()
    executive = make_executive(log, config=ExecutiveConfig(plan_every_cycles=5, warmup_cycles=0))
    executive.run(max_cycles=12)
    assert plan_cycles(log) == [0, 5, 10]


def modes(executive) -> list[tuple[int, int]]:
    return [(cycle, mode) for cycle, mode, _ in executive.bus.writes]


def test_exception_in_control_goes_to_safe_at_the_boundary_and_sends_the_safe_action() -> None:
    log = Log()
    executive = make_executive(log, safety_config=SafetyConfig(damping_cycles=5))
    executive.controller.raise_at = 10
    ran = executive.run(max_cycles=100)
    # Stand from cycle 3; the exception at cycle 10 skips the rest of the stages, and the
    # boundary writes the damping command in the same cycle.
    cycle_10 = [stage for stage, cycle in log.calls if cycle == 10]
    assert cycle_10 == ["bus_read", "sensors", "estimate", "control", "bus_write", "telemetry"]
    writes = modes(executive)
    assert writes[3:10] == [(c, CURRENT) for c in range(3, 10)]
    assert writes[10:] == [(c, DAMP) for c in range(10, 15)] + [(15, OFF)]
    assert ran == 16 and executive.safety.state is RuntimeState.OFF
    assert executive.safety.fault_event is SafetyEvent.CYCLE_EXCEPTION
    assert executive.exceptions == 1 and "ZeroDivisionError" in executive.last_exception


def test_non_finite_command_triggers_safe_before_any_command_leaves() -> None:
    executive = make_executive(safety_config=SafetyConfig(damping_cycles=3))
    executive.controller.nan_at = 8
    executive.run(max_cycles=100)
    writes = modes(executive)
    assert writes[7] == (7, CURRENT)
    assert writes[8:] == [(8, DAMP), (9, DAMP), (10, DAMP), (11, OFF)]
    assert all(np.isfinite(goal).all() for _, _, goal in executive.bus.writes)
    assert executive.safety.fault_event is SafetyEvent.NON_FINITE_COMMAND
    assert executive.exceptions == 0


def test_failed_bus_write_is_retried_with_the_safe_command() -> None:
    executive = make_executive(safety_config=SafetyConfig(damping_cycles=2))
    executive.bus.fail_write_at = 6
    executive.run(max_cycles=100)
    assert modes(executive)[5:] == [(5, CURRENT), (7, DAMP), (8, OFF)]
    assert executive.exceptions == 2  # the write, then the safe write in the same cycle
    assert "safe write failed" in executive.last_exception


def test_keyboard_interrupt_in_a_stage_is_an_operator_stop() -> None:
    executive = make_executive(safety_config=SafetyConfig(damping_cycles=2))

    def interrupted(state, command_out, dt_s: float) -> None:
        command_out.goal_current_a.fill(0.25)
        if state.cycle == 6:
            raise KeyboardInterrupt

    executive.controller.compute = interrupted
    assert executive.run(max_cycles=100) == 9
    assert modes(executive)[5:] == [(5, CURRENT), (6, DAMP), (7, DAMP), (8, OFF)]
    assert executive.safety.fault_event is SafetyEvent.NONE and executive.exceptions == 0


def test_keyboard_interrupt_while_waiting_stops_from_the_next_cycle() -> None:
    executive = make_executive(safety_config=SafetyConfig(damping_cycles=2))
    clock = executive.clock
    wait_next = clock.wait_next
    calls = [0]

    def wait_or_interrupt():
        calls[0] += 1
        if calls[0] == 7:
            raise KeyboardInterrupt
        return wait_next()

    clock.wait_next = wait_or_interrupt
    assert executive.run(max_cycles=100) == 9
    assert modes(executive)[5:] == [(5, CURRENT), (6, DAMP), (7, DAMP), (8, OFF)]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_stop_signal_means_operator_stop_then_damping_then_torque_off(signum: int) -> None:
    executive = make_executive(safety_config=SafetyConfig(damping_cycles=4))
    original_write = executive.bus.write

    def write_and_signal(command, cycle: int) -> None:
        original_write(command, cycle)
        if cycle == 9:
            signal.raise_signal(signum)

    executive.bus.write = write_and_signal
    restore = install_stop_signals(executive.safety)
    try:
        ran = executive.run(max_cycles=200)
    finally:
        restore()
    assert signal.getsignal(signum) is not None and ran == 15
    writes = modes(executive)
    assert writes[9] == (9, CURRENT)
    assert writes[10:] == [(10, DAMP), (11, DAMP), (12, DAMP), (13, DAMP), (14, OFF)]
    assert executive.safety.last_event is SafetyEvent.SAFE_SEQUENCE_DONE
    assert executive.safety.fault_event is SafetyEvent.NONE


def test_signal_handlers_are_restored() -> None:
    before = signal.getsignal(signal.SIGINT)
    restore = install_stop_signals(make_executive().safety)
    assert signal.getsignal(signal.SIGINT) is not before
    restore()
    assert signal.getsignal(signal.SIGINT) is before


def test_signal_handlers_only_from_the_main_thread() -> None:
    errors: list[BaseException] = []
    safety = make_executive().safety

    def install() -> None:
        try:
            install_stop_signals(safety)
        except FirmwareError as exc:
            errors.append(exc)

    thread = threading.Thread(target=install)
    thread.start()
    thread.join(5.0)
    assert len(errors) == 1 and "main thread" in str(errors[0])


def test_run_restores_the_collector_and_stops_at_max_cycles() -> None:
    import gc

    executive = make_executive(config=ExecutiveConfig(warmup_cycles=2))
    assert gc.isenabled()
    assert executive.run(max_cycles=10) == 10
    assert gc.isenabled() and gc.get_freeze_count() == 0
    assert executive.safety.state is RuntimeState.STAND


class SteppedTime:
    """Fake monotonic time for a WallClock; the test's stages move it to model their cost."""

    def __init__(self) -> None:
        self.now = 10**9

    def time_ns(self) -> int:
        self.now += 1_000
        return self.now

    def sleep_until(self, deadline_ns: int) -> None:
        self.now = max(self.now, deadline_ns)


def test_wall_clock_overruns_reach_timing_and_compute_time_is_measured() -> None:
    from firmware_py.runtime.wall_clock import WallClock

    fake = SteppedTime()
    executive = make_executive(safety_config=SafetyConfig(overrun_storm_count=3))
    executive.clock = WallClock(5_000_000, time_ns=fake.time_ns, sleep_until_ns=fake.sleep_until)
    computes: list[tuple[int, int, int]] = []

    def slow_control(state, command_out, dt_s: float) -> None:
        command_out.goal_current_a.fill(0.25)
        fake.now += 12_000_000 if state.cycle in (10, 12, 14) else 1_000_000

    def record(state, command, timing, safety, compute_ns: int) -> None:
        computes.append((timing.cycle, compute_ns, timing.skipped_total))

    executive.controller.compute = slow_control
    executive.telemetry.publish = record
    executive.run(max_cycles=100)
    assert all(compute_ns >= 1_000_000 for _, compute_ns, _ in computes)
    # Cycle 10 takes 12 ms: deadline 11 (5 ms on) is skipped whole, deadline 12 runs 2 ms late.
    assert computes[10][2] == 0 and computes[11][2] == 1
    assert executive.clock.timing.overruns == 3
    assert executive.safety.fault_event is SafetyEvent.OVERRUN_STORM
    assert executive.safety.state is RuntimeState.OFF
