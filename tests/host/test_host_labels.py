"""Joint names and display limits come from the robot description and the control tables."""

from __future__ import annotations

import math

import pytest

from host.labels import JointLabel, generic_labels, robot_labels
from protocol import tables
from protocol.robot import load_robot_description


def test_labels_follow_the_robot_description() -> None:
    description = load_robot_description()
    labels = robot_labels(20, 3)
    assert tuple(j.name for j in labels.joints) == description.joint_names
    assert labels.chains == description.chains
    knee = labels.joints[description.joint_names.index("right_knee")]
    joint = description.joint("right_knee")
    model = tables.model(joint.motor.model.name)
    assert (knee.lower_rad, knee.upper_rad) == (joint.limits.lower_rad, joint.limits.upper_rad)
    assert knee.current_limit_a == pytest.approx(model.torque_to_current_a(joint.limits.effort_nm))
    assert knee.temperature_limit_degc == 80.0 and knee.motor_id == joint.motor.dxl_id


def test_other_counts_get_generic_labels_without_limits() -> None:
    labels = robot_labels(6, 1)
    assert labels == generic_labels(6, 1)
    assert labels.joints[5].name == "joint 5" and labels.chains == ("chain 0",)
    assert math.isinf(labels.joints[0].upper_rad)


def test_error_flags_are_named_by_the_model_bits() -> None:
    label = robot_labels(20, 3).joints[0]
    assert label.error_text(0) == "-"
    assert label.error_text(0b100100) == "overheating+overload"
    assert label.error_text(0x80) == "0x80"  # a bit the model does not define
    assert JointLabel("j").error_text(0x04) == "0x04"
