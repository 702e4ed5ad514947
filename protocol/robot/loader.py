"""Load ``strider.toml`` (the robot description) into :class:`RobotDescription`.

File format (TOML; every key is documented again in the comments of
``protocol/robot/data/strider.toml``; unknown keys are errors):

- ``name``, ``root_link`` (the floating-base link), ``chains`` (RS-485 chain names).
- ``[standing]``: ``joint = angle_rad`` for the standing posture; unnamed joints are 0.
- ``[motor_models."MODEL"]``: ``gear_ratio``, ``rotor_inertia_kgm2`` (assumed),
  ``viscous_friction_nms_per_rad``, ``coulomb_friction_nm`` (output side, assumed).
  MODEL must be one of :data:`protocol.robot.schema.KNOWN_MOTOR_MODELS`.
- ``[links.NAME]``: ``mass_kg`` (> 0), ``com_m`` (link frame), optional ``inertia_kgm2 =
  {ixx, iyy, izz, ixy, ixz, iyz}`` about the CoM (else computed from the shapes), ``shapes``:
  a list of ``{type = "box", size_m}`` / ``{type = "cylinder", radius_m, length_m}`` with
  optional ``origin_m``, ``rpy_rad``, ``collision``.
- ``[joints.NAME]``: ``type`` ("revolute" | "fixed"), ``parent``, ``child``, ``origin_xyz_m``,
  optional ``origin_rpy_rad``; revolute joints also ``axis``, ``limits = {lower_rad, upper_rad,
  velocity_rad_s, effort_nm}`` and ``motor = {model, id, chain, direction, zero_offset_ticks}``.
- ``[frames.NAME]``: massless frames: ``parent`` (a link), ``origin_xyz_m``, ``origin_rpy_rad``.
- ``[sensors.NAME]``: ``type = "imu"`` with ``frame``, or ``type = "force_torque"`` with
  ``joint`` (a fixed joint; the wrench is expressed in its child link's frame).
- ``[feet.SIDE]``: ``link``, ``sole_frame``, ``length_m``, ``width_m``, ``ft_sensor``.
- ``[legs.SIDE]``: ``joints`` (6 names), ``hip_in_pelvis_m``, ``thigh_length_m``,
  ``shank_length_m``, ``ankle_height_m``.

Errors are :class:`protocol.errors.ConfigError` naming the file and the key, e.g.
``strider.toml: joints.right_knee.limits.lower_rad: must be < upper_rad``. Cross-reference
checks (tree, IDs, leg geometry) are in :mod:`protocol.robot.validate`.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from protocol.errors import ConfigError
from protocol.robot.parts import (
    read_feet,
    read_frames,
    read_joint,
    read_legs,
    read_link,
    read_motor_models,
    read_sensors,
)
from protocol.robot.reader import TableReader
from protocol.robot.schema import RobotDescription
from protocol.robot.validate import validate_description

DEFAULT_DESCRIPTION_PATH = Path(__file__).resolve().parent / "data" / "strider.toml"


def parse_robot_description(text: str, source: str = "strider.toml") -> RobotDescription:
    """Parse and validate description ``text``; ``source`` names it in error messages."""
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: not valid TOML: {exc}") from exc
    top = TableReader(table, source)
    name = top.string("name")
    root_link = top.string("root_link")
    chains = top.string_list("chains")
    motor_models = read_motor_models(top.table_at("motor_models"))
    models_by_name = {m.name: m for m in motor_models}
    links = tuple(read_link(name, reader) for name, reader in top.table_at("links").items())
    joints = tuple(
        read_joint(name, reader, models_by_name, chains)
        for name, reader in top.table_at("joints").items()
    )
    frames = read_frames(top.table_at("frames"))
    imu, ft_sensors = read_sensors(top.table_at("sensors"), joints)
    feet = read_feet(top.table_at("feet"))
    legs = read_legs(top.table_at("legs"))
    standing_table = top.table_at("standing")
    standing = tuple((key, standing_table.number(key)) for key in list(standing_table.table))
    standing_table.finish()
    top.finish()
    description = RobotDescription(
        name=name,
        source=source,
        root_link=root_link,
        chains=chains,
        motor_models=motor_models,
        links=links,
        joints=joints,
        frames=frames,
        imu=imu,
        ft_sensors=ft_sensors,
        feet=feet,
        legs=legs,
        standing_positions_rad=standing,
    )
    validate_description(description)
    return description


def load_robot_description(path: str | Path | None = None) -> RobotDescription:
    """Load the description at ``path``, or Strider's own ``data/strider.toml`` when None."""
    file_path = Path(path) if path is not None else DEFAULT_DESCRIPTION_PATH
    try:
        text = file_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{file_path}: cannot read: {exc.strerror}") from exc
    return parse_robot_description(text, file_path.name)
