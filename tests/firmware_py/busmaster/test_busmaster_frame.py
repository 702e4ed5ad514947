"""The joint frame's short paths (every motor fresh, no alert) against its general ones."""

from __future__ import annotations

import numpy as np

from firmware_py.busmaster import BusMasterConfig
from firmware_py.busmaster.frame import JointFrame
from firmware_py.busmaster.layout import chain_layouts
from firmware_py.runtime.state import JointState
from protocol.dxl import MotorStatus
from protocol.robot import load_robot_description

OK, TIMEOUT, CRC, DEVICE, ALERT, MALFORMED = (int(s) for s in MotorStatus)


def _frame() -> JointFrame:
    return JointFrame(chain_layouts(load_robot_description(), BusMasterConfig()))


def _fill(frame: JointFrame, rng: np.random.Generator, statuses: list[int]) -> None:
    n = frame.joint_count
    frame.position_raw[:] = rng.integers(-(2**31), 2**31, n)
    frame.velocity_raw[:] = rng.integers(-(2**20), 2**20, n)
    frame.current_raw[:] = rng.integers(-(2**15), 2**15, n)
    frame.status[:] = statuses


def _joints(state: JointState) -> tuple[bytes, ...]:
    return tuple(a.tobytes() for a in (state.position_rad, state.velocity_rad_s, state.current_a,
                                       state.missing))  # fmt: skip


def test_the_all_fresh_conversion_is_the_general_one() -> None:
    rng = np.random.default_rng(11)
    fast, other, general = _frame(), _frame(), _frame()
    n = fast.joint_count
    a, b, c = JointState.create(n), JointState.create(n), JointState.create(n)
    c.position_rad = np.zeros(2 * n)[::2]  # an array the byte copies cannot take: np.copyto
    for trial in range(300):
        fresh = trial % 3 != 0  # every third cycle with some motor missing or bad
        statuses = rng.choice([OK, ALERT], n).tolist()
        if not fresh:
            statuses[int(rng.integers(0, n))] = int(rng.choice([TIMEOUT, CRC, DEVICE, MALFORMED]))
        for frame in (fast, other, general):
            rng_copy = np.random.default_rng(trial)
            _fill(frame, rng_copy, statuses)
        fast.convert(a, all_fresh=fresh)
        other.convert(c, all_fresh=fresh)
        general.convert(b)
        assert _joints(a) == _joints(b)
        assert c.position_rad.tobytes() == b.position_rad.tobytes()
        assert fast.motor_errors.tolist() == general.motor_errors.tolist()
        assert fast.motor_timeouts.tolist() == general.motor_timeouts.tolist()
        assert fast._fresh.tolist() == general._fresh.tolist()


def _goals_reference(frame: JointFrame, goal_a: np.ndarray) -> list[int]:
    """The straightforward form: scale, non-finite to 0, round, clamp."""
    raw = goal_a * frame._raw_per_a
    raw[~np.isfinite(raw)] = 0.0
    raw = np.clip(np.rint(raw), -frame._limit_raw, frame._limit_raw)
    return raw.astype(np.int64).tolist()


def test_goals_are_the_straightforward_forms() -> None:
    rng = np.random.default_rng(12)
    frame = _frame()
    n = frame.joint_count
    for trial in range(500):
        goal = rng.normal(0.0, 10.0, n) * 10.0 ** rng.integers(-3, 3)
        if trial % 4 == 1:
            goal[rng.integers(0, n, 2)] = rng.choice([np.nan, np.inf, -np.inf], 2)
        if trial % 4 == 2:
            goal[:] = 1e300  # finite, but their sum is not: the look finds nothing
        assert frame.goals(goal).tolist() == _goals_reference(frame, goal)


def test_hardware_error_flags_follow_every_change() -> None:
    frame = _frame()
    joints = JointState.create(frame.joint_count)
    frame.error_flags_into(joints)
    assert not joints.error_flags.any()
    frame.set_hardware_error(3, 0x20, True)
    frame.error_flags_into(joints)
    assert joints.error_flags[3] == 0x20
    frame.clear_hardware_errors()
    frame.error_flags_into(joints)
    assert not joints.error_flags.any()
    other = JointState.create(frame.joint_count)
    other.error_flags[:] = 7  # another state is copied into, not skipped
    frame.error_flags_into(other)
    assert not other.error_flags.any()
