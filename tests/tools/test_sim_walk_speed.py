"""The joint-speed watch: the peak against each joint's own limit, and the cycles over one."""

from __future__ import annotations

import numpy as np
import pytest

from tools.sim_walk.speed import JointSpeedWatch


def test_the_peak_is_taken_against_each_joints_own_limit() -> None:
    watch = JointSpeedWatch(("knee", "elbow"), (3.5, 1.0))
    watch.update(np.array([3.0, -0.5]))
    assert watch.peak_joint == "knee" and watch.over_limit_cycles == 0
    watch.update(np.array([3.2, -1.5]))  # the elbow is slower, but further over its limit
    assert watch.peak_joint == "elbow" and watch.peak_speed_rad_s == pytest.approx(1.5)
    assert watch.peak_ratio == pytest.approx(1.5) and watch.over_limit_cycles == 1
    watch.update(np.array([-7.0, 0.0]))
    assert watch.peak_joint == "knee" and watch.peak_ratio == pytest.approx(2.0)
    assert watch.over_limit_cycles == 2
    watch.update(np.array([1.0, 0.2]))  # a slower cycle keeps the peak and the count
    assert watch.peak_ratio == pytest.approx(2.0) and watch.over_limit_cycles == 2


def test_a_speed_at_its_limit_is_not_over_it() -> None:
    watch = JointSpeedWatch(("knee",), (3.5,))
    watch.update(np.array([3.5]))
    assert watch.over_limit_cycles == 0 and watch.peak_ratio == pytest.approx(1.0)


def test_bad_limits_name_the_joint() -> None:
    with pytest.raises(ValueError, match="joint elbow: speed limit must be > 0"):
        JointSpeedWatch(("knee", "elbow"), (3.5, 0.0))
    with pytest.raises(ValueError, match="2 joint names but 1 speed limits"):
        JointSpeedWatch(("knee", "elbow"), (3.5,))
