"""The robot description as frozen dataclasses (what ``strider.toml`` becomes once loaded).

Conventions (the same everywhere in Strider):

- SI units and radians; every field name carries its unit (``mass_kg``, ``lower_rad``).
- A link's frame is the frame of the joint that carries it (URDF convention); the root link
  (``pelvis``) has no parent joint. World frame: x forward, y left, z up.
- ``origin_rpy_rad`` is URDF roll-pitch-yaw about fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll).
- A link's inertia is about its centre of mass, in axes parallel to the link frame.
- Joint angle from raw motor ticks: q = direction * (ticks - zero_offset_ticks) * 2*pi / resolution
  (the resolution comes from the model's control table, not from here).

The file format itself is documented in :mod:`protocol.robot.loader` and in the comments of
``protocol/robot/data/strider.toml``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, TypeVar

Vector3 = tuple[float, float, float]
_Item = TypeVar("_Item")

# DYNAMIXEL PRO(-R) model names a robot description may use. A plain list, so that this
# package does not depend on ``protocol.tables`` (the control tables, written separately).
KNOWN_MOTOR_MODELS: tuple[str, ...] = (
    "H54-200-S500-R",
    "H54-100-S500-R",
    "H42-20-S300-R",
    "M54-60-S250-R",
    "M54-40-S250-R",
    "M42-10-S260-R",
    "L54-50-S500-R",
    "L54-50-S290-R",
    "L54-30-S500-R",
    "L54-30-S400-R",
    "L42-10-S300-R",
)


@dataclass(frozen=True)
class Box:
    """A box of edge lengths ``size_m`` centred at ``origin_m`` in the link frame."""

    size_m: Vector3
    origin_m: Vector3 = (0.0, 0.0, 0.0)
    rpy_rad: Vector3 = (0.0, 0.0, 0.0)
    collision: bool = True


@dataclass(frozen=True)
class Cylinder:
    """A cylinder along its local z axis, centred at ``origin_m`` in the link frame."""

    radius_m: float
    length_m: float
    origin_m: Vector3 = (0.0, 0.0, 0.0)
    rpy_rad: Vector3 = (0.0, 0.0, 0.0)
    collision: bool = True


Shape = Box | Cylinder


@dataclass(frozen=True)
class Inertia:
    """Rotational inertia [kg m^2] about the link's CoM, in axes parallel to the link frame."""

    ixx: float
    iyy: float
    izz: float
    ixy: float = 0.0
    ixz: float = 0.0
    iyz: float = 0.0

    def matrix(self) -> tuple[Vector3, Vector3, Vector3]:
        """The symmetric 3x3 tensor as nested tuples (row-major)."""
        return (
            (self.ixx, self.ixy, self.ixz),
            (self.ixy, self.iyy, self.iyz),
            (self.ixz, self.iyz, self.izz),
        )


@dataclass(frozen=True)
class Link:
    """A rigid body. ``inertia_from_geometry`` says the inertia was computed from the shapes."""

    name: str
    mass_kg: float
    com_in_link_m: Vector3
    inertia: Inertia
    shapes: tuple[Shape, ...]
    inertia_from_geometry: bool


@dataclass(frozen=True)
class Frame:
    """A massless frame fixed to ``parent`` (a link): sole frames, the IMU frame."""

    name: str
    parent: str
    origin_xyz_m: Vector3
    origin_rpy_rad: Vector3


@dataclass(frozen=True)
class JointLimits:
    """Position limits [rad], speed limit [rad/s] and effort limit [N m] at the joint output."""

    lower_rad: float
    upper_rad: float
    velocity_rad_s: float
    effort_nm: float


@dataclass(frozen=True)
class MotorModel:
    """One DYNAMIXEL model's mechanical parameters (output side of the gearbox).

    ``rotor_inertia_kgm2`` is an ASSUMPTION: ROBOTIS does not publish it. Friction is the
    output-side viscous coefficient [N m s/rad] and Coulomb torque [N m], also assumed.
    """

    name: str
    gear_ratio: float
    rotor_inertia_kgm2: float
    viscous_friction_nms_per_rad: float
    coulomb_friction_nm: float

    @property
    def reflected_inertia_kgm2(self) -> float:
        """Rotor inertia seen at the output: gear_ratio^2 * rotor inertia [kg m^2]."""
        return self.gear_ratio * self.gear_ratio * self.rotor_inertia_kgm2


@dataclass(frozen=True)
class Motor:
    """The motor driving one joint: model, bus address and mounting."""

    model: MotorModel
    dxl_id: int
    chain: str
    direction: int
    zero_offset_ticks: int


@dataclass(frozen=True)
class Joint:
    """A joint; ``kind`` is "revolute" (actuated: has limits and a motor) or "fixed"."""

    name: str
    kind: str
    parent: str
    child: str
    origin_xyz_m: Vector3
    origin_rpy_rad: Vector3
    axis: Vector3 = (0.0, 0.0, 1.0)
    limits: JointLimits | None = None
    motor: Motor | None = None


@dataclass(frozen=True)
class Imu:
    """An IMU whose measurement axes are those of ``frame``."""

    name: str
    frame: str


@dataclass(frozen=True)
class ForceTorqueSensor:
    """A 6-axis F/T sensor cut into the fixed joint ``joint``.

    It reports the wrench that the side below the sensor (``frame``'s side, the foot) exerts
    on the side above it (the leg), at the origin of ``frame`` and in its axes: standing,
    force z is positive (about +m g / 2 per foot).
    """

    name: str
    joint: str
    frame: str


@dataclass(frozen=True)
class Foot:
    """A foot: its link, sole frame (at the sole centre, ankle above it), size and sensor."""

    side: str
    link: str
    sole_frame: str
    length_m: float
    width_m: float
    ft_sensor: str


@dataclass(frozen=True)
class Leg:
    """The leg geometry an analytic 6-DOF IK needs (hip axes meet; ankle axes meet).

    ``hip_in_pelvis_m`` is where the hip yaw, roll and pitch axes meet (pelvis frame);
    the knee is ``thigh_length_m`` below it, the ankle point (pitch and roll axes meet)
    ``shank_length_m`` below the knee and the sole ``ankle_height_m`` below the ankle, all
    in the zero configuration. ``joints`` lists hip yaw, hip roll, hip pitch, knee, ankle
    pitch, ankle roll.
    """

    side: str
    joints: tuple[str, str, str, str, str, str]
    hip_in_pelvis_m: Vector3
    thigh_length_m: float
    shank_length_m: float
    ankle_height_m: float


@dataclass(frozen=True)
class RobotDescription:
    """The whole robot; ``joints`` keeps the file order, and the actuated ones in that order
    are THE joint order of Strider (q vectors, telemetry, motor tables)."""

    name: str
    source: str
    root_link: str
    chains: tuple[str, ...]
    motor_models: tuple[MotorModel, ...]
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    frames: tuple[Frame, ...]
    imu: Imu
    ft_sensors: tuple[ForceTorqueSensor, ...]
    feet: tuple[Foot, ...]
    legs: tuple[Leg, ...]
    standing_positions_rad: tuple[tuple[str, float], ...]

    @property
    def actuated_joints(self) -> tuple[Joint, ...]:
        """The revolute joints, in the file's order."""
        return tuple(j for j in self.joints if j.kind == "revolute")

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the actuated joints, in Strider's joint order."""
        return tuple(j.name for j in self.actuated_joints)

    @property
    def total_mass_kg(self) -> float:
        """Sum of the link masses [kg]."""
        return sum(link.mass_kg for link in self.links)

    def joint(self, name: str) -> Joint:
        """The joint called ``name`` (KeyError if there is none)."""
        return _find(self.joints, "name", name)

    def link(self, name: str) -> Link:
        """The link called ``name`` (KeyError if there is none)."""
        return _find(self.links, "name", name)

    def foot(self, side: str) -> Foot:
        """The foot on ``side`` ("right" or "left")."""
        return _find(self.feet, "side", side)

    def ft_sensor(self, name: str) -> ForceTorqueSensor:
        """The F/T sensor called ``name``."""
        return _find(self.ft_sensors, "name", name)

    def standing_positions(self) -> tuple[float, ...]:
        """The standing posture [rad], one value per actuated joint in joint order."""
        table = dict(self.standing_positions_rad)
        return tuple(table.get(name, 0.0) for name in self.joint_names)


def _find(items: tuple[_Item, ...], attribute: str, value: Any) -> _Item:
    """The first item whose ``attribute`` equals ``value`` (KeyError if none)."""
    for item in items:
        if getattr(item, attribute) == value:
            return item
    raise KeyError(value)
