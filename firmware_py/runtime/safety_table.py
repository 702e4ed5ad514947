"""The safety state machine as a data table, and its pure transition function.

States and events are the telemetry codes (:mod:`protocol.telemetry.codes`). The rules:

- BOOT: OPERATOR_START begins the checks (CHECK); measurement faults are ignored (nothing runs
  yet); OPERATOR_STOP or a CYCLE_EXCEPTION ends the run with torque off (OFF).
- CHECK: CHECKS_PASSED -> READY; CHECKS_FAILED, OPERATOR_STOP, CYCLE_EXCEPTION -> OFF. The
  check procedure judges the measurements itself, so monitor faults are ignored here.
- READY (torque off): OPERATOR_STAND enables torque (STAND); any fault or stop -> OFF: nothing
  to damp, and a fault seen before torque is on means "fix it and restart".
- STAND / WALK (torque on): OPERATOR_WALK (STAND -> WALK), OPERATOR_STAND (WALK -> STAND: stop
  walking); any fault or OPERATOR_STOP -> SAFE with DAMP.
- SAFE: only SAFE_SEQUENCE_DONE leaves, to OFF with TORQUE_OFF; everything else is ignored so
  the damping cycles always complete.
- OFF: terminal.

Anything not listed keeps the state with no action. An unknown event (a corrupted value) is
taken as a CYCLE_EXCEPTION; an unknown state goes to SAFE with DAMP (torque may be on). The
function never raises.
"""

from __future__ import annotations

from protocol.telemetry.codes import RuntimeState as S
from protocol.telemetry.codes import SafetyAction as A
from protocol.telemetry.codes import SafetyEvent as E

MEASUREMENT_FAULTS: tuple[E, ...] = (
    E.MOTOR_SILENT,
    E.HARDWARE_ALERT,
    E.JOINT_LIMIT,
    E.CURRENT_LIMIT,
    E.FALL,
    E.NON_FINITE_COMMAND,
    E.STALE_SENSORS,
    E.OVERRUN_STORM,
)
"""Faults found by the fault monitor from the cycle's measurements and command."""

FAULTS: tuple[E, ...] = (*MEASUREMENT_FAULTS, E.CYCLE_EXCEPTION)
"""Every event that means something went wrong."""


def _rules() -> dict[tuple[S, E], tuple[S, A]]:
    table: dict[tuple[S, E], tuple[S, A]] = {
        (S.BOOT, E.OPERATOR_START): (S.CHECK, A.NONE),
        (S.BOOT, E.OPERATOR_STOP): (S.OFF, A.TORQUE_OFF),
        (S.BOOT, E.CYCLE_EXCEPTION): (S.OFF, A.TORQUE_OFF),
        (S.CHECK, E.CHECKS_PASSED): (S.READY, A.NONE),
        (S.CHECK, E.CHECKS_FAILED): (S.OFF, A.TORQUE_OFF),
        (S.CHECK, E.OPERATOR_STOP): (S.OFF, A.TORQUE_OFF),
        (S.CHECK, E.CYCLE_EXCEPTION): (S.OFF, A.TORQUE_OFF),
        (S.READY, E.OPERATOR_STAND): (S.STAND, A.ENABLE_TORQUE),
        (S.READY, E.OPERATOR_STOP): (S.OFF, A.TORQUE_OFF),
        (S.STAND, E.OPERATOR_WALK): (S.WALK, A.NONE),
        (S.STAND, E.OPERATOR_STOP): (S.SAFE, A.DAMP),
        (S.WALK, E.OPERATOR_STAND): (S.STAND, A.NONE),
        (S.WALK, E.OPERATOR_STOP): (S.SAFE, A.DAMP),
        (S.SAFE, E.SAFE_SEQUENCE_DONE): (S.OFF, A.TORQUE_OFF),
    }
    for fault in FAULTS:
        table[(S.READY, fault)] = (S.OFF, A.TORQUE_OFF)
        table[(S.STAND, fault)] = (S.SAFE, A.DAMP)
        table[(S.WALK, fault)] = (S.SAFE, A.DAMP)
    return table


TRANSITIONS: dict[tuple[S, E], tuple[S, A]] = _rules()
"""(state, event) -> (next state, action) for every pair that does something."""

_STAY = {s: (s, A.NONE) for s in S}
_CORRUPT = (S.SAFE, A.DAMP)


def transition(state: object, event: object) -> tuple[S, A]:
    """The next state and the action for ``event`` in ``state``. Pure; never raises."""
    try:
        current = S(state)  # type: ignore[call-overload]
    except Exception:  # any value at all: a corrupted state must not raise
        return _CORRUPT
    try:
        key = (current, E(event))  # type: ignore[call-overload]
    except Exception:
        key = (current, E.CYCLE_EXCEPTION)
    found = TRANSITIONS.get(key)
    return found if found is not None else _STAY[current]
