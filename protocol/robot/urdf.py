"""Robot description -> URDF text (a pure, deterministic function).

The same text feeds pinocchio (``buildModelFromXML``, with a free-flyer root joint) and
PyBullet (``loadURDF`` with ``URDF_USE_INERTIA_FROM_FILE``). Numbers are written with
``format(x, ".12g")`` (and -0 as 0) so the text is stable; ``data/strider.urdf`` is checked in
and a test keeps it equal to ``urdf_from_description(load_robot_description())``.

Massless frames (soles, IMU) become links with an explicit zero-mass ``<inertial>``: a link
without one gets 1 kg in PyBullet. No ``<dynamics>`` tags are written: joint friction is
applied by the plant as torques from the description, and PyBullet would add its own damping.

The reflected rotor inertia is not in the URDF: the firmware's model puts it in pinocchio's
``armature`` and the plant adds it to the driven links after loading (PyBullet's URDF importer
zeroes any inertia tensor that breaks the triangle inequality, which lumping N^2 J about one
axis does); see :mod:`firmware_py.model` and :mod:`sim_bus.plant`.
"""

from __future__ import annotations

from pathlib import Path

from protocol.robot.schema import Box, Inertia, Joint, Link, RobotDescription, Shape

DEFAULT_URDF_PATH = Path(__file__).resolve().parent / "data" / "strider.urdf"
FRAME_JOINT_SUFFIX = "_frame_joint"


def _f(value: float) -> str:
    """Stable float text: 12 significant digits, no negative zero."""
    text = format(value, ".12g")
    return "0" if text in ("-0", "0") else text


def _v(values: tuple[float, ...]) -> str:
    return " ".join(_f(v) for v in values)


def _origin(xyz: tuple[float, float, float], rpy: tuple[float, float, float]) -> str:
    return f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'


def _geometry(shape: Shape) -> str:
    if isinstance(shape, Box):
        return f'<geometry><box size="{_v(shape.size_m)}"/></geometry>'
    return (
        f'<geometry><cylinder radius="{_f(shape.radius_m)}" '
        f'length="{_f(shape.length_m)}"/></geometry>'
    )


def _inertial(mass_kg: float, com: tuple[float, float, float], inertia: Inertia) -> list[str]:
    return [
        "    <inertial>",
        f"      {_origin(com, (0.0, 0.0, 0.0))}",
        f'      <mass value="{_f(mass_kg)}"/>',
        f'      <inertia ixx="{_f(inertia.ixx)}" ixy="{_f(inertia.ixy)}" ixz="{_f(inertia.ixz)}" '
        f'iyy="{_f(inertia.iyy)}" iyz="{_f(inertia.iyz)}" izz="{_f(inertia.izz)}"/>',
        "    </inertial>",
    ]


def _link(link: Link) -> list[str]:
    lines = [f'  <link name="{link.name}">']
    lines += _inertial(link.mass_kg, link.com_in_link_m, link.inertia)
    for shape in link.shapes:
        origin = _origin(shape.origin_m, shape.rpy_rad)
        lines.append(f"    <visual>{origin}{_geometry(shape)}</visual>")
        if shape.collision:
            lines.append(f"    <collision>{origin}{_geometry(shape)}</collision>")
    lines.append("  </link>")
    return lines


def _joint(joint: Joint) -> list[str]:
    lines = [
        f'  <joint name="{joint.name}" type="{joint.kind}">',
        f'    <parent link="{joint.parent}"/>',
        f'    <child link="{joint.child}"/>',
        f"    {_origin(joint.origin_xyz_m, joint.origin_rpy_rad)}",
    ]
    if joint.kind == "revolute":
        assert joint.limits is not None
        limits = joint.limits
        lines.append(f'    <axis xyz="{_v(joint.axis)}"/>')
        lines.append(
            f'    <limit lower="{_f(limits.lower_rad)}" upper="{_f(limits.upper_rad)}" '
            f'effort="{_f(limits.effort_nm)}" velocity="{_f(limits.velocity_rad_s)}"/>'
        )
    lines.append("  </joint>")
    return lines


def urdf_from_description(description: RobotDescription) -> str:
    """The URDF text of ``description`` (links, massless frames, joints; file order)."""
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- Generated from {description.source} by protocol.robot.urdf; do not edit, run"
        " `strider urdf`. -->",
        f'<robot name="{description.name}">',
    ]
    for link in description.links:
        lines += _link(link)
    zero = Inertia(0.0, 0.0, 0.0)
    for frame in description.frames:
        lines.append(f'  <link name="{frame.name}">')
        lines += _inertial(0.0, (0.0, 0.0, 0.0), zero)
        lines.append("  </link>")
    for joint in description.joints:
        lines += _joint(joint)
    for frame in description.frames:
        lines += _joint(
            Joint(
                frame.name + FRAME_JOINT_SUFFIX,
                "fixed",
                frame.parent,
                frame.name,
                frame.origin_xyz_m,
                frame.origin_rpy_rad,
            )
        )
    lines.append("</robot>")
    return "\n".join(lines) + "\n"
