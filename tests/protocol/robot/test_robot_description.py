"""The robot description file: contents, derived figures, and validation errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from protocol.errors import ConfigError
from protocol.robot import (
    DEFAULT_DESCRIPTION_PATH,
    RobotDescription,
    load_robot_description,
    parse_robot_description,
)
from protocol.robot.geometry import rotation_from_rpy, transform_from_origin
from protocol.robot.schema import Box

TEXT = DEFAULT_DESCRIPTION_PATH.read_text(encoding="utf-8")

LEG = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow")
EXPECTED_ORDER = tuple(
    [f"right_{j}" for j in LEG]
    + [f"left_{j}" for j in LEG]
    + [f"right_{j}" for j in ARM]
    + [f"left_{j}" for j in ARM]
)
EXPECTED_MODEL = {
    "hip_yaw": "H54-100-S500-R",
    "hip_roll": "H54-100-S500-R",
    "hip_pitch": "H54-200-S500-R",
    "knee": "H54-200-S500-R",
    "ankle_pitch": "H54-200-S500-R",
    "ankle_roll": "H54-100-S500-R",
    "shoulder_pitch": "H42-20-S300-R",
    "shoulder_roll": "H42-20-S300-R",
    "shoulder_yaw": "M42-10-S260-R",
    "elbow": "M42-10-S260-R",
}


@pytest.fixture(scope="module")
def robot() -> RobotDescription:
    return load_robot_description()


def link_poses(robot: RobotDescription, positions: dict[str, float]) -> dict[str, np.ndarray]:
    """Independent forward kinematics over the description (pelvis at the origin)."""
    poses = {robot.root_link: np.eye(4)}
    pending = list(robot.joints)
    while pending:
        joint = next(j for j in pending if j.parent in poses)
        motion = np.eye(4)
        if joint.kind == "revolute":
            axis = np.asarray(joint.axis)
            angle = positions.get(joint.name, 0.0)
            skew = np.array(
                [[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]]
            )
            motion[:3, :3] = (
                np.eye(3) + math.sin(angle) * skew + (1 - math.cos(angle)) * skew @ skew
            )
        poses[joint.child] = (
            poses[joint.parent]
            @ transform_from_origin(joint.origin_xyz_m, joint.origin_rpy_rad)
            @ motion
        )
        pending.remove(joint)
    for frame in robot.frames:
        poses[frame.name] = poses[frame.parent] @ transform_from_origin(
            frame.origin_xyz_m, frame.origin_rpy_rad
        )
    return poses


def test_twenty_joints_in_strider_order(robot: RobotDescription) -> None:
    assert robot.joint_names == EXPECTED_ORDER
    for joint in robot.actuated_joints:
        kind = joint.name.split("_", 1)[1]
        assert joint.motor is not None and joint.motor.model.name == EXPECTED_MODEL[kind]


def test_chains_and_ids(robot: RobotDescription) -> None:
    by_chain: dict[str, list[int]] = {}
    for joint in robot.actuated_joints:
        assert joint.motor is not None
        by_chain.setdefault(joint.motor.chain, []).append(joint.motor.dxl_id)
        assert joint.motor.direction in (1, -1)
    assert by_chain == {
        "right_leg": [1, 2, 3, 4, 5, 6],
        "left_leg": [7, 8, 9, 10, 11, 12],
        "arms": [13, 14, 15, 16, 17, 18, 19, 20],
    }


def test_mass_and_inertias(robot: RobotDescription) -> None:
    assert robot.total_mass_kg == pytest.approx(45.0, abs=1e-9)
    for link in robot.links:
        assert math.isfinite(link.mass_kg) and link.mass_kg > 0
        assert np.all(np.linalg.eigvalsh(np.array(link.inertia.matrix())) > 0)
    pelvis = robot.link("pelvis")
    assert pelvis.inertia_from_geometry and not robot.link("torso").inertia_from_geometry
    box = pelvis.shapes[0]
    assert isinstance(box, Box)
    x, y, z = box.size_m
    offset = box.origin_m[2] - pelvis.com_in_link_m[2]
    assert pelvis.inertia.ixx == pytest.approx(pelvis.mass_kg * ((y * y + z * z) / 12 + offset**2))
    assert pelvis.inertia.izz == pytest.approx(pelvis.mass_kg * (x * x + y * y) / 12)


def test_reflected_inertia_of_the_h54_is_what_makes_a_200hz_loop_stable(
    robot: RobotDescription,
) -> None:
    knee = robot.joint("right_knee").motor
    assert knee is not None
    assert 0.5 <= knee.model.reflected_inertia_kgm2 <= 1.0
    assert knee.model.reflected_inertia_kgm2 == pytest.approx(501.923**2 * 3.0e-6)


def test_standing_posture_height_and_com(robot: RobotDescription) -> None:
    """Standing: CoM about 0.65 m above the soles, over their midpoint; zero pose 1.30 m tall."""
    standing = dict(zip(robot.joint_names, robot.standing_positions(), strict=True))
    poses = link_poses(robot, standing)
    soles = np.array([poses[f.sole_frame][:3, 3] for f in robot.feet])
    com = (
        sum(
            link.mass_kg * (poses[link.name] @ np.append(link.com_in_link_m, 1.0))[:3]
            for link in robot.links
        )
        / robot.total_mass_kg
    )
    assert soles[0, 2] == pytest.approx(soles[1, 2])
    assert com[2] - soles[0, 2] == pytest.approx(0.65, abs=0.005)
    assert np.abs(com[:2] - soles.mean(axis=0)[:2]).max() < 0.001
    zero = link_poses(robot, {})
    top = max(
        (zero[link.name] @ np.append(np.add(s.origin_m, (0, 0, s.size_m[2] / 2)), 1))[2]
        for link in robot.links
        for s in link.shapes
        if isinstance(s, Box)
    )
    assert top - zero["right_sole"][2, 3] == pytest.approx(1.30, abs=1e-9)


def test_leg_geometry_and_feet(robot: RobotDescription) -> None:
    for leg in robot.legs:
        assert (leg.thigh_length_m, leg.shank_length_m, leg.ankle_height_m) == (0.30, 0.30, 0.08)
        assert abs(leg.hip_in_pelvis_m[1]) == 0.08
    for foot in robot.feet:
        assert (foot.length_m, foot.width_m) == (0.20, 0.11)
        sensor = robot.ft_sensor(foot.ft_sensor)
        assert sensor.frame == foot.link and robot.joint(sensor.joint).kind == "fixed"
    assert robot.imu.frame == "imu"
    assert next(f for f in robot.frames if f.name == "imu").parent == "pelvis"
    assert np.allclose(rotation_from_rpy((0.0, 0.0, 0.0)), np.eye(3))


def test_load_from_a_path_and_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "other.toml"
    path.write_text(TEXT, encoding="utf-8")
    assert load_robot_description(path).source == "other.toml"
    with pytest.raises(ConfigError, match="cannot read"):
        load_robot_description(tmp_path / "missing.toml")


KNEE_LIMITS = (
    "limits = { lower_rad = 0.0, upper_rad = 2.4, velocity_rad_s = 3.54, "
    'effort_nm = 44.7 }\nmotor = { model = "H54-200-S500-R", id = 4'
)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            KNEE_LIMITS,
            KNEE_LIMITS.replace("upper_rad = 2.4", "upper_rad = -0.1"),
            "strider.toml: joints.right_knee.limits.lower_rad: must be < upper_rad",
        ),
        (
            KNEE_LIMITS,
            KNEE_LIMITS.replace("id = 4", "id = 3"),
            "joints.right_knee.motor.id: ID 3 on chain 'right_leg' is already used by "
            "right_hip_pitch",
        ),
        (
            'parent = "right_thigh"',
            'parent = "right_femur"',
            "joints.right_knee.parent: 'right_femur' is not a link",
        ),
        (
            KNEE_LIMITS,
            KNEE_LIMITS.replace("H54-200-S500-R", "H54-300-S500-R"),
            "joints.right_knee.motor.model: 'H54-300-S500-R' is not in [motor_models]",
        ),
        (
            '[motor_models."H54-200-S500-R"]',
            '[motor_models."XM430-W350"]',
            "motor_models.XM430-W350: unknown motor model",
        ),
        (
            "[links.pelvis]\nmass_kg = 6.5",
            "[links.pelvis]\nmass_kg = -6.5",
            "links.pelvis.mass_kg: must be > 0",
        ),
        (
            "[links.pelvis]\nmass_kg = 6.5",
            "[links.pelvis]\nmass_kg = nan",
            "links.pelvis.mass_kg: must be finite",
        ),
        (
            "ixx = 0.19, iyy = 0.15, izz = 0.12",
            "ixx = 0.19, iyy = 0.15, izz = 0.12, ixy = 0.5",
            "links.torso.inertia_kgm2: must be positive definite",
        ),
        (
            "ixx = 0.19, iyy = 0.15, izz = 0.12",
            "ixx = 0.50, iyy = 0.15, izz = 0.12",
            "links.torso.inertia_kgm2: principal moments",
        ),
        (
            "[links.pelvis]\nmass_kg = 6.5",
            "[links.pelvis]\nmass = 6.5\nmass_kg = 6.5",
            "links.pelvis.mass: unknown key",
        ),
        (
            '[joints.right_knee]\ntype = "revolute"\nparent = "right_thigh"\nchild = '
            '"right_shank"\norigin_xyz_m = [0.0, 0.0, -0.30]',
            '[joints.right_knee]\ntype = "revolute"\nparent = "right_thigh"\nchild = '
            '"right_shank"\norigin_xyz_m = [0.0, 0.0, -0.31]',
            "joints.right_knee.origin_xyz_m: puts the joint at",
        ),
        ("right_knee = 0.5", "right_knee = 2.5", "standing.right_knee: 2.5 rad is outside"),
        ("chains = [", "chains = [[", "strider.toml: not valid TOML"),
        ('type = "imu"', 'type = "gyro"', "sensors.imu.type: must be 'imu' or 'force_torque'"),
        (
            'joint = "right_ankle_ft"',
            'joint = "right_ankle_roll"',
            "sensors.right_ankle_ft.joint: 'right_ankle_roll' is not a fixed joint",
        ),
    ],
)
def test_validation_names_file_and_key(old: str, new: str, message: str) -> None:
    assert old in TEXT
    with pytest.raises(ConfigError) as exc:
        parse_robot_description(TEXT.replace(old, new, 1), "strider.toml")
    assert message in str(exc.value)


def test_an_unconnected_link_is_rejected() -> None:
    text = (
        TEXT + "\n[links.spare]\nmass_kg = 1.0\ncom_m = [0.0, 0.0, 0.0]\nshapes = [{ type = "
        '"box", size_m = [0.1, 0.1, 0.1] }]\n'
    )
    with pytest.raises(ConfigError, match=r"links\.spare: not connected to the root link"):
        parse_robot_description(text)
