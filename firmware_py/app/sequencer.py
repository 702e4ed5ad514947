"""The run sequence inside the loop: CHECK -> READY -> STAND, the duration, the events seen.

Start-up of the buses (ping, verify, configure) happens before the loop, in CHECK; the loop then
starts in CHECK too, and :class:`Sequencer` (called at the end of every cycle) posts:

* CHECKS_PASSED once every motor answered and every sensor (IMU, both F/T) was fresh for
  ``check_cycles`` consecutive cycles, and fewer than half the fault monitor's overrun-storm
  count of cycles overran their deadline within its window (the start-up transient must
  not turn into an overrun storm the moment torque is on); CHECKS_FAILED (with the reason
  kept in ``failure``) if that does not happen within ``check_timeout_s``;
* OPERATOR_STAND in READY, unless read-only (then the run stays in READY, torque off);
* an operator stop once ``duration_s`` has passed (STAND: damping, then torque off).

Events are applied by :class:`~firmware_py.runtime.safety.Safety` at the next cycle's safety
stage. Every state change is recorded (cycle, from, to, event) in preallocated arrays.
"""

from __future__ import annotations

import numpy as np

from firmware_py.app.config import RunConfig
from firmware_py.runtime.clock import CycleTiming
from firmware_py.runtime.fault_monitor import SafetyConfig
from firmware_py.runtime.safety import Safety
from firmware_py.runtime.state import RobotState
from protocol.telemetry.codes import RuntimeState, SafetyEvent

MAX_TRANSITIONS = 64


class Sequencer:
    """Posts the run's operator and check events (see the module docstring)."""

    def __init__(self, config: RunConfig, safety: Safety, limits: SafetyConfig) -> None:
        self.config = config
        self.safety = safety
        self.stale_cycles = limits.sensor_stale_cycles
        self.overrun_window_cycles = window = limits.overrun_window_cycles
        # The cycles of the latest overruns (half the storm count): CHECK is calm when the
        # oldest of them left the window.
        self._overruns = np.full(max(1, limits.overrun_storm_count // 2), -window, dtype=np.int64)
        self._overrun_slot = 0
        self.duration_ns = None if config.duration_s is None else round(config.duration_s * 1e9)
        self.check_timeout_ns = round(config.check_timeout_s * 1e9)
        self._good = 0
        self._posted_check = False
        self._posted_stand = False
        self.stop_requested = False
        self.failure = ""
        self.start_ns: int | None = None
        self._state = safety.state
        self.transition_cycle = np.zeros(MAX_TRANSITIONS, dtype=np.int64)
        self.transition_codes = np.zeros((MAX_TRANSITIONS, 3), dtype=np.uint8)  # from, to, event
        self.transitions = 0

    def step(self, state: RobotState, timing: CycleTiming) -> None:
        """Once per cycle, after the telemetry record: note changes, post what is due."""
        safety = self.safety
        current = safety.state
        if current is not self._state:
            self._note(timing.cycle, current)
        if self.start_ns is None:
            self.start_ns = timing.wake_ns
        elapsed = timing.wake_ns - self.start_ns
        if timing.overran:
            self._overruns[self._overrun_slot] = timing.cycle
            self._overrun_slot = (self._overrun_slot + 1) % self._overruns.shape[0]
        if current is RuntimeState.CHECK and not self._posted_check:
            self._check(state, timing.cycle, elapsed)
        elif current is RuntimeState.READY and not self.config.read_only and not self._posted_stand:
            safety.post(SafetyEvent.OPERATOR_STAND)
            self._posted_stand = True
        if self.duration_ns is not None and elapsed >= self.duration_ns and not self.stop_requested:
            safety.request_stop()
            self.stop_requested = True

    def _note(self, cycle: int, current: RuntimeState) -> None:
        if self.transitions < MAX_TRANSITIONS:
            k = self.transitions
            self.transition_cycle[k] = cycle
            self.transition_codes[k, 0] = self._state
            self.transition_codes[k, 1] = current
            self.transition_codes[k, 2] = self.safety.last_event
            self.transitions += 1
        self._state = current

    def _check(self, state: RobotState, cycle: int, elapsed_ns: int) -> None:
        if self._ready(state):
            self._good += 1
            calm = cycle - int(self._overruns.min()) >= self.overrun_window_cycles
            if self._good >= self.config.check_cycles and calm:
                self.safety.post(SafetyEvent.CHECKS_PASSED)
                self._posted_check = True
            return
        self._good = 0
        if elapsed_ns >= self.check_timeout_ns:
            self.failure = self._why(state)
            self.safety.post(SafetyEvent.CHECKS_FAILED)
            self._posted_check = True

    def _ready(self, state: RobotState) -> bool:
        joints, sensors, cycle = state.joints, state.sensors, state.cycle
        limit = self.stale_cycles
        return (
            not joints.missing.any()
            and not joints.error_flags.any()
            and 0 <= cycle - sensors.imu.last_update_cycle <= limit
            and 0 <= cycle - sensors.ft_left.last_update_cycle <= limit
            and 0 <= cycle - sensors.ft_right.last_update_cycle <= limit
        )

    def _why(self, state: RobotState) -> str:
        """What kept CHECK from passing, in words (once, at the timeout)."""
        joints, sensors, cycle = state.joints, state.sensors, state.cycle
        parts = []
        silent = joints.motor_id[joints.missing != 0].tolist()
        if silent:
            parts.append(f"motors not answering: IDs {silent}")
        faulty = joints.motor_id[joints.error_flags != 0].tolist()
        if faulty:
            parts.append(f"motors with hardware errors: IDs {faulty}")
        for name in ("imu", "ft_left", "ft_right"):
            last = getattr(sensors, name).last_update_cycle
            if not 0 <= cycle - last <= self.stale_cycles:
                parts.append(f"{name} {'never seen' if last < 0 else f'stale since cycle {last}'}")
        recent = int(np.count_nonzero(state.cycle - self._overruns < self.overrun_window_cycles))
        if recent == self._overruns.shape[0]:
            parts.append(
                f"cycles still overrunning their deadline ({recent} or more within the last "
                f"{self.overrun_window_cycles})"
            )
        return "; ".join(parts) or "checks did not pass in time"

    def transition_list(self) -> list[tuple[int, RuntimeState, RuntimeState, SafetyEvent]]:
        """The recorded state changes: (cycle, from, to, event)."""
        return [
            (
                int(self.transition_cycle[k]),
                RuntimeState(int(self.transition_codes[k, 0])),
                RuntimeState(int(self.transition_codes[k, 1])),
                SafetyEvent(int(self.transition_codes[k, 2])),
            )
            for k in range(self.transitions)
        ]
