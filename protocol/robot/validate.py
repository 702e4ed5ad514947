"""Checks of a robot description that involve several entries.

The kinematic tree (every joint's parent and child are known links, each link but the root
has exactly one parent joint, everything hangs from the root), unique names, unique DYNAMIXEL
IDs per chain, the standing posture inside the limits, sensors and feet that point at real
frames, and the legs laid out for an analytic IK (hip axes meeting in one point, ankle axes
meeting in one point, at the lengths the ``[legs]`` section states).
"""

from __future__ import annotations

import numpy as np

from protocol.errors import ConfigError
from protocol.robot.geometry import transform_from_origin
from protocol.robot.schema import Joint, Leg, RobotDescription

# Tolerance [m] of the leg geometry check (the file's numbers are exact decimals).
LEG_TOLERANCE_M = 1e-9
# The axis each leg joint must have, in the root frame, in the zero configuration.
LEG_AXES = ("z", "x", "y", "y", "y", "x")
_UNIT = {
    "x": np.array([1.0, 0.0, 0.0]),
    "y": np.array([0.0, 1.0, 0.0]),
    "z": np.array([0.0, 0.0, 1.0]),
}


def _fail(description: RobotDescription, key: str, message: str) -> ConfigError:
    return ConfigError(f"{description.source}: {key}: {message}")


def _check_tree(d: RobotDescription) -> None:
    link_names = {link.name for link in d.links}
    if d.root_link not in link_names:
        raise _fail(d, "root_link", f"{d.root_link!r} is not a link")
    names = (
        [link.name for link in d.links] + [j.name for j in d.joints] + [f.name for f in d.frames]
    )
    for name in names:
        if names.count(name) > 1:
            raise _fail(d, name, "name used by more than one link, joint or frame")
    parent_of: dict[str, str] = {}
    for joint in d.joints:
        for role in ("parent", "child"):
            if getattr(joint, role) not in link_names:
                raise _fail(
                    d, f"joints.{joint.name}.{role}", f"{getattr(joint, role)!r} is not a link"
                )
        if joint.child in parent_of:
            raise _fail(d, f"joints.{joint.name}.child", f"{joint.child!r} already has a parent")
        if joint.child == d.root_link:
            raise _fail(d, f"joints.{joint.name}.child", "the root link cannot be a child")
        parent_of[joint.child] = joint.parent
    for link in link_names - {d.root_link}:
        seen = {link}
        current = link
        while current != d.root_link:
            if current not in parent_of:
                raise _fail(d, f"links.{link}", f"not connected to the root link {d.root_link!r}")
            current = parent_of[current]
            if current in seen:
                raise _fail(d, f"links.{link}", "is part of a kinematic loop")
            seen.add(current)
    for frame in d.frames:
        if frame.parent not in link_names:
            raise _fail(d, f"frames.{frame.name}.parent", f"{frame.parent!r} is not a link")


def _check_motors_and_posture(d: RobotDescription) -> None:
    seen: dict[tuple[str, int], str] = {}
    for joint in d.actuated_joints:
        assert joint.motor is not None
        key = (joint.motor.chain, joint.motor.dxl_id)
        if key in seen:
            raise _fail(
                d,
                f"joints.{joint.name}.motor.id",
                f"ID {joint.motor.dxl_id} on chain {joint.motor.chain!r} is already "
                f"used by {seen[key]}",
            )
        seen[key] = joint.name
    actuated = {j.name: j for j in d.actuated_joints}
    for name, angle in d.standing_positions_rad:
        if name not in actuated:
            raise _fail(d, f"standing.{name}", "is not a revolute joint")
        limits = actuated[name].limits
        assert limits is not None
        if not limits.lower_rad <= angle <= limits.upper_rad:
            raise _fail(d, f"standing.{name}", f"{angle} rad is outside the joint limits")


def _check_sensors_and_feet(d: RobotDescription) -> None:
    frame_names = {f.name for f in d.frames} | {link.name for link in d.links}
    if d.imu.frame not in frame_names:
        raise _fail(d, f"sensors.{d.imu.name}.frame", f"{d.imu.frame!r} is not a frame or link")
    sensors = {s.name for s in d.ft_sensors}
    frames = {f.name: f for f in d.frames}
    for foot in d.feet:
        key = f"feet.{foot.side}"
        if foot.link not in {link.name for link in d.links}:
            raise _fail(d, f"{key}.link", f"{foot.link!r} is not a link")
        sole = frames.get(foot.sole_frame)
        if sole is None or sole.parent != foot.link:
            raise _fail(
                d, f"{key}.sole_frame", f"{foot.sole_frame!r} is not a frame of {foot.link}"
            )
        if foot.ft_sensor not in sensors:
            raise _fail(d, f"{key}.ft_sensor", f"{foot.ft_sensor!r} is not a force_torque sensor")


def _transforms_in_root(d: RobotDescription) -> dict[str, np.ndarray]:
    """Zero-configuration pose of every link and frame in the root frame (4x4)."""
    poses = {d.root_link: np.eye(4)}
    pending = list(d.joints)
    while pending:
        joint = next(j for j in pending if j.parent in poses)
        poses[joint.child] = poses[joint.parent] @ transform_from_origin(
            joint.origin_xyz_m, joint.origin_rpy_rad
        )
        pending.remove(joint)
    for frame in d.frames:
        poses[frame.name] = poses[frame.parent] @ transform_from_origin(
            frame.origin_xyz_m, frame.origin_rpy_rad
        )
    return poses


def _check_leg(d: RobotDescription, leg: Leg, poses: dict[str, np.ndarray]) -> None:
    key = f"legs.{leg.side}"
    joints: list[Joint] = []
    for index, name in enumerate(leg.joints):
        try:
            joint = d.joint(name)
        except KeyError:
            raise _fail(d, f"{key}.joints", f"{name!r} is not a joint") from None
        if joint.kind != "revolute":
            raise _fail(d, f"{key}.joints", f"{name!r} is not revolute")
        if index > 0 and joint.parent != joints[-1].child:
            raise _fail(d, f"{key}.joints", f"{name!r} does not follow {joints[-1].name!r}")
        joints.append(joint)
    hip = np.asarray(leg.hip_in_pelvis_m)
    knee = hip - np.array([0.0, 0.0, leg.thigh_length_m])
    ankle = knee - np.array([0.0, 0.0, leg.shank_length_m])
    expected = (hip, hip, hip, knee, ankle, ankle)
    for joint, axis_name, point in zip(joints, LEG_AXES, expected, strict=True):
        pose = poses[joint.child]
        if np.max(np.abs(pose[:3, 3] - point)) > LEG_TOLERANCE_M:
            raise _fail(
                d,
                f"joints.{joint.name}.origin_xyz_m",
                f"puts the joint at {pose[:3, 3]} in {d.root_link}, the {key} geometry "
                f"says {point}",
            )
        axis = pose[:3, :3] @ np.asarray(joint.axis)
        if abs(abs(float(axis @ _UNIT[axis_name])) - 1.0) > LEG_TOLERANCE_M:
            raise _fail(
                d,
                f"joints.{joint.name}.axis",
                f"must be along {axis_name} of "
                f"{d.root_link} in the zero configuration (IK-friendly leg)",
            )
    foot = next((f for f in d.feet if f.side == leg.side), None)
    if foot is None:
        raise _fail(d, key, f"no [feet.{leg.side}]")
    sole = poses[foot.sole_frame][:3, 3]
    if np.max(np.abs(sole - ankle + np.array([0.0, 0.0, leg.ankle_height_m]))) > LEG_TOLERANCE_M:
        raise _fail(
            d,
            f"{key}.ankle_height_m",
            f"the sole frame {foot.sole_frame} is at {sole}, "
            "not directly below the ankle at that height",
        )


def validate_description(d: RobotDescription) -> None:
    """Raise :class:`ConfigError` (file and key named) if the description is inconsistent."""
    _check_tree(d)
    _check_motors_and_posture(d)
    _check_sensors_and_feet(d)
    poses = _transforms_in_root(d)
    for leg in d.legs:
        _check_leg(d, leg, poses)
