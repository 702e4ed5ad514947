"""Foot contact from the F/T vertical force: hysteresis, events, support weights."""

from __future__ import annotations

import pytest

from firmware_py.estimation.config import ContactConfig, EstimatorConfigError
from firmware_py.estimation.contact import LEFT, RIGHT, FootContacts, contact_with_hysteresis


def test_hysteresis_keeps_the_state_between_the_thresholds() -> None:
    on, off = 50.0, 25.0
    forces = [0.0, 40.0, 49.9, 50.1, 40.0, 25.0, 24.9, 40.0, 49.0, 60.0]
    expected = [False, False, False, True, True, True, False, False, False, True]
    state, states = False, []
    for force in forces:
        state = contact_with_hysteresis(state, force, on, off)
        states.append(state)
    assert states == expected


def test_noise_around_one_threshold_does_not_chatter() -> None:
    """A force dithering +-5 N around the touch-down threshold switches once."""
    contacts = FootContacts(ContactConfig(on_force_n=50.0, off_force_n=25.0))
    switches = 0
    for k in range(100):
        force = 50.0 + (5.0 if k % 2 else -5.0)
        contacts.update(force, 0.0)
        switches += contacts.touched_down[LEFT] + contacts.lifted_off[LEFT]
    assert switches == 1 and contacts.in_contact[LEFT]


def test_events_count_and_support_weights() -> None:
    contacts = FootContacts(ContactConfig(on_force_n=50.0, off_force_n=25.0))
    contacts.update(220.0, 10.0)
    assert contacts.in_contact == [True, False] and contacts.count == 1
    assert contacts.touched_down == [True, False] and contacts.lifted_off == [False, False]
    assert contacts.support_weight == [195.0, 0.0]
    contacts.update(200.0, 60.0)
    assert contacts.touched_down == [False, True] and contacts.count == 2
    assert contacts.support_weight == pytest.approx([175.0, 35.0])
    contacts.update(26.0, 400.0)  # the left foot unloads: its weight fades to ~0 first
    assert contacts.in_contact == [True, True] and contacts.support_weight[LEFT] == 1.0
    for _ in range(ContactConfig().lift_off_cycles - 1):
        contacts.update(24.0, 420.0)  # below the lift-off force: weight 0, still standing
        assert contacts.in_contact == [True, True] and contacts.support_weight[LEFT] == 0.0
    contacts.update(24.0, 420.0)
    assert contacts.lifted_off == [True, False] and contacts.support_weight[LEFT] == 0.0
    assert contacts.support_weight[RIGHT] == 395.0 and not contacts.in_contact[LEFT]
    contacts.reset()
    assert contacts.count == 0 and contacts.support_weight == [0.0, 0.0]


def test_a_landing_bounce_of_the_stance_foot_is_not_a_lift_off() -> None:
    """The swing foot's impact unloads the stance foot for a cycle or two (the plant shows
    -24 N, then 400 N again): no events, no weight meanwhile; a real lift-off (below the
    force for ``lift_off_cycles`` in a row) still comes through, and is not counted twice."""
    contacts = FootContacts(ContactConfig(on_force_n=50.0, off_force_n=25.0, lift_off_cycles=3))
    contacts.update(430.0, 0.0)
    events = []
    for left, right in [(-24.0, 3000.0), (-9.0, 500.0), (390.0, 0.0), (340.0, 0.0)]:
        contacts.update(left, right)
        events.append((contacts.touched_down[LEFT], contacts.lifted_off[LEFT]))
        assert contacts.in_contact[LEFT]
        assert contacts.loaded
    assert events == [(False, False)] * 4
    assert contacts.support_weight[LEFT] == 315.0
    lifted = []
    for _ in range(5):
        contacts.update(3.0, 440.0)
        lifted.append(contacts.lifted_off[LEFT])
    assert lifted == [False, False, True, False, False] and not contacts.in_contact[LEFT]
    contacts.update(0.0, 0.0)
    assert not contacts.loaded


def test_lift_off_cycles_must_be_a_positive_int() -> None:
    with pytest.raises(EstimatorConfigError, match="lift_off_cycles"):
        ContactConfig(lift_off_cycles=0)
    with pytest.raises(EstimatorConfigError, match="lift_off_cycles"):
        ContactConfig(lift_off_cycles=2.5)  # type: ignore[arg-type]


def test_thresholds_must_be_ordered() -> None:
    with pytest.raises(EstimatorConfigError, match="off_force_n"):
        ContactConfig(on_force_n=30.0, off_force_n=30.0)
    with pytest.raises(EstimatorConfigError, match=r"ContactConfig.on_force_n"):
        ContactConfig(on_force_n=-1.0, off_force_n=-2.0)
