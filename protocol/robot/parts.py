"""Readers for the sections of ``strider.toml``: one function per kind of entry.

Each takes a :class:`TableReader` (which names the file and key in its errors), checks the
entry on its own (types, signs, limits ordered, inertia positive definite) and returns the
schema dataclass. Checks that need several entries live in :mod:`protocol.robot.validate`.
"""

from __future__ import annotations

from protocol.robot.geometry import inertia_from_shapes, principal_moments
from protocol.robot.reader import TableReader
from protocol.robot.schema import (
    KNOWN_MOTOR_MODELS,
    Box,
    Cylinder,
    Foot,
    ForceTorqueSensor,
    Frame,
    Imu,
    Inertia,
    Joint,
    JointLimits,
    Leg,
    Link,
    Motor,
    MotorModel,
    Shape,
)

ZERO3 = (0.0, 0.0, 0.0)


def read_motor_models(table: TableReader) -> tuple[MotorModel, ...]:
    """``[motor_models."MODEL"]`` entries; MODEL must be a known DYNAMIXEL model name."""
    models = []
    for name, reader in table.items():
        if name not in KNOWN_MOTOR_MODELS:
            raise table.error(name, f"unknown motor model (known: {', '.join(KNOWN_MOTOR_MODELS)})")
        models.append(
            MotorModel(
                name=name,
                gear_ratio=reader.number("gear_ratio", positive=True),
                rotor_inertia_kgm2=reader.number("rotor_inertia_kgm2", non_negative=True),
                viscous_friction_nms_per_rad=reader.number(
                    "viscous_friction_nms_per_rad", non_negative=True
                ),
                coulomb_friction_nm=reader.number("coulomb_friction_nm", non_negative=True),
            )
        )
        reader.finish()
    return tuple(models)


def _read_shape(reader: TableReader) -> Shape:
    kind = reader.string("type")
    origin = reader.vector3("origin_m", ZERO3)
    rpy = reader.vector3("rpy_rad", ZERO3)
    collision = reader.boolean("collision", True)
    if kind == "box":
        size = reader.vector3("size_m")
        if min(size) <= 0.0:
            raise reader.error("size_m", "every edge must be > 0")
        shape: Shape = Box(size, origin, rpy, collision)
    elif kind == "cylinder":
        radius = reader.number("radius_m", positive=True)
        length = reader.number("length_m", positive=True)
        shape = Cylinder(radius, length, origin, rpy, collision)
    else:
        raise reader.error("type", f"must be 'box' or 'cylinder', not {kind!r}")
    reader.finish()
    return shape


def _check_inertia(reader: TableReader, key: str, inertia: Inertia) -> None:
    moments = principal_moments(inertia)
    if moments[0] <= 0.0:
        raise reader.error(key, f"must be positive definite (principal moments {moments})")
    if moments[2] > moments[0] + moments[1] + 1e-12:
        raise reader.error(key, f"principal moments {moments} violate the triangle inequality")


def read_link(name: str, reader: TableReader) -> Link:
    """``[links.NAME]``: mass, CoM, shapes and the inertia (given, or from the shapes)."""
    mass = reader.number("mass_kg", positive=True)
    com = reader.vector3("com_m")
    raw_shapes = reader.raw("shapes")
    if not isinstance(raw_shapes, list) or not raw_shapes:
        raise reader.error("shapes", "must be a non-empty list of shape tables")
    shapes = []
    for index, raw in enumerate(raw_shapes):
        if not isinstance(raw, dict):
            raise reader.error(f"shapes[{index}]", "must be a table")
        shapes.append(
            _read_shape(TableReader(raw, reader.source, reader.key_path(f"shapes[{index}]")))
        )
    given = reader.optional_table_at("inertia_kgm2")
    if given is None:
        inertia = inertia_from_shapes(tuple(shapes), mass, com)
    else:
        inertia = Inertia(
            ixx=given.number("ixx", positive=True),
            iyy=given.number("iyy", positive=True),
            izz=given.number("izz", positive=True),
            ixy=given.number("ixy", 0.0),
            ixz=given.number("ixz", 0.0),
            iyz=given.number("iyz", 0.0),
        )
        given.finish()
    _check_inertia(reader, "inertia_kgm2", inertia)
    reader.finish()
    return Link(name, mass, com, inertia, tuple(shapes), given is None)


def _read_limits(reader: TableReader) -> JointLimits:
    lower = reader.number("lower_rad")
    upper = reader.number("upper_rad")
    if not lower < upper:
        raise reader.error("lower_rad", "must be < upper_rad")
    limits = JointLimits(
        lower_rad=lower,
        upper_rad=upper,
        velocity_rad_s=reader.number("velocity_rad_s", positive=True),
        effort_nm=reader.number("effort_nm", positive=True),
    )
    reader.finish()
    return limits


def _read_motor(
    reader: TableReader, models: dict[str, MotorModel], chains: tuple[str, ...]
) -> Motor:
    model = reader.string("model")
    if model not in models:
        raise reader.error("model", f"{model!r} is not in [motor_models]")
    dxl_id = reader.integer("id")
    if not 0 <= dxl_id <= 252:
        raise reader.error("id", f"{dxl_id} is not a DYNAMIXEL ID (0-252)")
    chain = reader.string("chain")
    if chain not in chains:
        raise reader.error("chain", f"{chain!r} is not one of chains {list(chains)}")
    direction = reader.integer("direction")
    if direction not in (1, -1):
        raise reader.error("direction", "must be +1 or -1")
    motor = Motor(models[model], dxl_id, chain, direction, reader.integer("zero_offset_ticks"))
    reader.finish()
    return motor


def read_joint(
    name: str, reader: TableReader, models: dict[str, MotorModel], chains: tuple[str, ...]
) -> Joint:
    """``[joints.NAME]``: a revolute joint (axis, limits, motor) or a fixed joint."""
    kind = reader.string("type")
    parent = reader.string("parent")
    child = reader.string("child")
    xyz = reader.vector3("origin_xyz_m")
    rpy = reader.vector3("origin_rpy_rad", ZERO3)
    if kind == "fixed":
        reader.finish()
        return Joint(name, kind, parent, child, xyz, rpy)
    if kind != "revolute":
        raise reader.error("type", f"must be 'revolute' or 'fixed', not {kind!r}")
    axis = reader.vector3("axis")
    norm = sum(a * a for a in axis) ** 0.5
    if abs(norm - 1.0) > 1e-9:
        raise reader.error("axis", f"must be a unit vector (norm {norm})")
    limits = _read_limits(reader.table_at("limits"))
    motor = _read_motor(reader.table_at("motor"), models, chains)
    reader.finish()
    return Joint(name, kind, parent, child, xyz, rpy, axis, limits, motor)


def read_frames(table: TableReader) -> tuple[Frame, ...]:
    """``[frames.NAME]``: massless frames fixed to a link."""
    frames = []
    for name, reader in table.items():
        frames.append(
            Frame(
                name,
                reader.string("parent"),
                reader.vector3("origin_xyz_m"),
                reader.vector3("origin_rpy_rad", ZERO3),
            )
        )
        reader.finish()
    return tuple(frames)


def read_sensors(
    table: TableReader, joints: tuple[Joint, ...]
) -> tuple[Imu, tuple[ForceTorqueSensor, ...]]:
    """``[sensors.NAME]``: exactly one IMU and any number of F/T sensors.

    An F/T sensor's joint must be a fixed joint; its frame is that joint's child link.
    """
    joints_by_name = {j.name: j for j in joints}
    imus: list[Imu] = []
    fts: list[ForceTorqueSensor] = []
    for name, reader in table.items():
        kind = reader.string("type")
        if kind == "imu":
            imus.append(Imu(name, reader.string("frame")))
        elif kind == "force_torque":
            joint_name = reader.string("joint")
            joint = joints_by_name.get(joint_name)
            if joint is None or joint.kind != "fixed":
                raise reader.error("joint", f"{joint_name!r} is not a fixed joint")
            fts.append(ForceTorqueSensor(name, joint_name, joint.child))
        else:
            raise reader.error("type", f"must be 'imu' or 'force_torque', not {kind!r}")
        reader.finish()
    if len(imus) != 1:
        raise table.error("", f"needs exactly one sensor of type 'imu' (found {len(imus)})")
    return imus[0], tuple(fts)


def read_feet(table: TableReader) -> tuple[Foot, ...]:
    """``[feet.SIDE]``: foot link, sole frame, sole size and F/T sensor."""
    feet = []
    for side, reader in table.items():
        feet.append(
            Foot(
                side=side,
                link=reader.string("link"),
                sole_frame=reader.string("sole_frame"),
                length_m=reader.number("length_m", positive=True),
                width_m=reader.number("width_m", positive=True),
                ft_sensor=reader.string("ft_sensor"),
            )
        )
        reader.finish()
    return tuple(feet)


def read_legs(table: TableReader) -> tuple[Leg, ...]:
    """``[legs.SIDE]``: the six leg joints and the lengths an analytic IK uses."""
    legs = []
    for side, reader in table.items():
        joints = reader.string_list("joints")
        if len(joints) != 6:
            raise reader.error(
                "joints", "must name 6 joints (hip yaw, roll, pitch, knee, ankle pitch, roll)"
            )
        legs.append(
            Leg(
                side=side,
                joints=(joints[0], joints[1], joints[2], joints[3], joints[4], joints[5]),
                hip_in_pelvis_m=reader.vector3("hip_in_pelvis_m"),
                thigh_length_m=reader.number("thigh_length_m", positive=True),
                shank_length_m=reader.number("shank_length_m", positive=True),
                ankle_height_m=reader.number("ankle_height_m", positive=True),
            )
        )
        reader.finish()
    return tuple(legs)
