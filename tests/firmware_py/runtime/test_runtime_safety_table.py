"""The safety transition table over every (state, event) pair, against a matrix written here."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from firmware_py.runtime.safety_table import TRANSITIONS, transition
from protocol.telemetry.codes import RuntimeState, SafetyAction, SafetyEvent

# Next state (and action) per event (row) and current state (column).
# "."       stay, no action
# "X"       go to X, no action
# "X/on"    go to X and enable torque; "X/damp" damp; "X/off" torque off
EXPECTED = """
event               BOOT      CHECK     READY     STAND      WALK       SAFE     OFF
NONE                .         .         .         .          .          .        .
CHECKS_PASSED       .         READY     .         .          .          .        .
CHECKS_FAILED       .         OFF/off   .         .          .          .        .
OPERATOR_START      CHECK     .         .         .          .          .        .
OPERATOR_STAND      .         .         STAND/on  .          STAND      .        .
OPERATOR_WALK       .         .         .         WALK       .          .        .
OPERATOR_STOP       OFF/off   OFF/off   OFF/off   SAFE/damp  SAFE/damp  .        .
MOTOR_SILENT        .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
HARDWARE_ALERT      .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
JOINT_LIMIT         .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
CURRENT_LIMIT       .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
FALL                .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
NON_FINITE_COMMAND  .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
STALE_SENSORS       .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
OVERRUN_STORM       .         .         OFF/off   SAFE/damp  SAFE/damp  .        .
CYCLE_EXCEPTION     OFF/off   OFF/off   OFF/off   SAFE/damp  SAFE/damp  .        .
SAFE_SEQUENCE_DONE  .         .         .         .          .          OFF/off  .
"""

ACTIONS = {
    "": SafetyAction.NONE,
    "on": SafetyAction.ENABLE_TORQUE,
    "damp": SafetyAction.DAMP,
    "off": SafetyAction.TORQUE_OFF,
}


def parse_expected() -> dict[tuple[RuntimeState, SafetyEvent], tuple[RuntimeState, SafetyAction]]:
    lines = [line.split() for line in EXPECTED.strip().splitlines()]
    states = [RuntimeState[name] for name in lines[0][1:]]
    table = {}
    for row in lines[1:]:
        event = SafetyEvent[row[0]]
        assert len(row) == 1 + len(states), row
        for state, cell in zip(states, row[1:], strict=True):
            if cell == ".":
                table[(state, event)] = (state, SafetyAction.NONE)
            else:
                target, _, action = cell.partition("/")
                table[(state, event)] = (RuntimeState[target], ACTIONS[action])
    return table


def test_the_matrix_covers_every_state_and_event() -> None:
    expected = parse_expected()
    assert {s for s, _ in expected} == set(RuntimeState)
    assert {e for _, e in expected} == set(SafetyEvent)
    assert len(expected) == len(RuntimeState) * len(SafetyEvent)


def test_every_state_event_pair_matches_the_matrix() -> None:
    expected = parse_expected()
    wrong = []
    for state in RuntimeState:
        for event in SafetyEvent:
            got = transition(state, event)
            if got != expected[(state, event)]:
                wrong.append(f"{state.name} x {event.name}: {got} != {expected[(state, event)]}")
    assert not wrong, "\n".join(wrong)


def test_table_lists_only_pairs_that_do_something() -> None:
    for (state, _event), (next_state, action) in TRANSITIONS.items():
        assert (next_state, action) != (state, SafetyAction.NONE)


def test_transition_accepts_plain_codes() -> None:
    assert transition(int(RuntimeState.WALK), int(SafetyEvent.FALL)) == (
        RuntimeState.SAFE,
        SafetyAction.DAMP,
    )


def test_off_is_terminal_and_safe_only_leaves_when_done() -> None:
    for event in SafetyEvent:
        assert transition(RuntimeState.OFF, event)[0] is RuntimeState.OFF
        if event is not SafetyEvent.SAFE_SEQUENCE_DONE:
            assert transition(RuntimeState.SAFE, event)[0] is RuntimeState.SAFE


class _Hostile:
    def __hash__(self) -> int:
        raise RuntimeError("no hash for you")

    def __eq__(self, other: object) -> bool:
        raise RuntimeError("no comparison either")


junk = st.one_of(
    st.integers(),
    st.floats(allow_nan=True),
    st.text(max_size=5),
    st.none(),
    st.binary(max_size=3),
    st.lists(st.integers(), max_size=2),
    st.just(_Hostile()),
    st.sampled_from(list(RuntimeState)),
    st.sampled_from(list(SafetyEvent)),
)


@given(junk, junk)
def test_transition_never_raises(state: object, event: object) -> None:
    next_state, action = transition(state, event)
    assert isinstance(next_state, RuntimeState)
    assert isinstance(action, SafetyAction)


@given(
    st.sampled_from(list(RuntimeState)), st.integers().filter(lambda v: v not in set(SafetyEvent))
)
def test_unknown_event_counts_as_a_cycle_exception(state: RuntimeState, event: int) -> None:
    assert transition(state, event) == parse_expected()[(state, SafetyEvent.CYCLE_EXCEPTION)]


def _not_a_state(value: object) -> bool:
    try:
        RuntimeState(value)
    except Exception:
        return True
    return False


@given(junk.filter(_not_a_state))
def test_unknown_state_goes_to_safe(state: object) -> None:
    assert transition(state, SafetyEvent.NONE) == (RuntimeState.SAFE, SafetyAction.DAMP)
