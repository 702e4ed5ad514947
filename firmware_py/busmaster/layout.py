"""Which motor is where: per chain, the motors, their units and the block read every cycle.

Built once from the robot description (joint order, IDs, chains, directions, zero offsets,
limits) and the control tables (addresses, units, blocks). Strider's joint order is the
description's actuated-joint order; :attr:`ChainLayout.joint_indices` maps a chain's motors,
in Sync Read order, into it. All motors of a chain must share the cycle's items (the same
block, goal-current and torque-enable addresses), since one Sync Read / Sync Write serves them.

Joint conventions (robot.md): ``q = direction * (ticks - zero_offset) * 2 pi / resolution``;
velocity and current are multiplied by ``direction`` as well, so a positive goal current
drives the joint in its positive direction and the measured current has the joint's sign.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from firmware_py.busmaster.config import BusMasterConfig
from firmware_py.busmaster.errors import BusMasterConfigError
from protocol import tables
from protocol.dxl import Field
from protocol.robot import RobotDescription
from protocol.tables import BlockLayout, Item, Model

#: Block field names (items of the control table) -> the decoder's field names.
FIELD_NAMES = {
    "present_position": "position",
    "present_velocity": "velocity",
    "present_current": "current",
}


@dataclass(frozen=True)
class MotorEntry:
    """One motor: its joint (index in Strider's order and name), ID, model and mounting.

    ``current_limit_raw`` is the Torque Limit / Current Limit written at start-up (raw);
    ``position_limits_raw`` the (min, max) position limits in ticks, or None.
    """

    joint_index: int
    joint: str
    dxl_id: int
    model: Model
    direction: int
    zero_offset_ticks: int
    current_limit_raw: int
    position_limits_raw: tuple[int, int] | None

    @property
    def current_limit_a(self) -> float:
        """The current limit [A]."""
        return self.current_limit_raw * self.model.current_unit_ma / 1000.0


@dataclass(frozen=True)
class ChainLayout:
    """One RS-485 chain: its motors in Sync Read order and the items of the cycle."""

    name: str
    motors: tuple[MotorEntry, ...]
    block: BlockLayout
    goal_item: Item
    limit_item: Item

    @property
    def ids(self) -> tuple[int, ...]:
        return tuple(m.dxl_id for m in self.motors)

    @property
    def joint_indices(self) -> np.ndarray:
        """Index of each motor's joint in Strider's joint order (intp)."""
        return np.array([m.joint_index for m in self.motors], dtype=np.intp)

    @property
    def fields(self) -> tuple[Field, ...]:
        """The decoder's layout of the block: position, velocity, current."""
        return tuple(
            Field(FIELD_NAMES[f.name], f.offset, f.size, f.signed) for f in self.block.fields
        )

    def motor(self, dxl_id: int) -> MotorEntry:
        for m in self.motors:
            if m.dxl_id == dxl_id:
                return m
        raise BusMasterConfigError(f"chain {self.name}: no motor with ID {dxl_id}")


def _block(model: Model, config: BusMasterConfig) -> BlockLayout:
    if config.read_block == "direct":
        return model.present_block
    name = f"{model.present_block_name}_indirect"
    if name not in model.blocks:
        raise BusMasterConfigError(
            f"read_block 'indirect': model {model.name} has no Indirect Data block "
            f"(only {sorted(model.blocks)}); use read_block = 'direct'"
        )
    return model.block(name)


def _limit_item(model: Model) -> Item:
    spec = model.goal_current_item.limit_max
    if spec is None:
        raise BusMasterConfigError(f"model {model.name}: goal current item has no limit item")
    return model.item(spec.lstrip("-"))


def _current_limit_raw(model: Model, effort_nm: float, scale: float) -> int:
    """Raw limit for ``scale`` times the rated current effort / Kt, capped at the item max."""
    item = _limit_item(model)
    rated_a = effort_nm / model.torque_constant()
    raw = math.floor(scale * rated_a * 1000.0 / model.current_unit_ma)
    return max(1, min(raw, item.max))


def _position_limits(
    model: Model, direction: int, zero: int, lower_rad: float, upper_rad: float
) -> tuple[int, int]:
    """(min, max) ticks of the joint range, within the items' static range."""
    per_rad = model.resolution / (2.0 * math.pi)
    ends = sorted((zero + direction * lower_rad * per_rad, zero + direction * upper_rad * per_rad))
    low_item, high_item = model.item("min_position_limit"), model.item("max_position_limit")
    low = max(low_item.min, math.floor(ends[0]))
    high = min(high_item.max, math.ceil(ends[1]))
    return low, high


def chain_layouts(
    description: RobotDescription, config: BusMasterConfig
) -> tuple[ChainLayout, ...]:
    """One layout per chain of ``description``, in its chain order."""
    entries: dict[str, list[MotorEntry]] = {name: [] for name in description.chains}
    for index, joint in enumerate(description.actuated_joints):
        motor, limits = joint.motor, joint.limits
        if motor is None or limits is None:
            raise BusMasterConfigError(f"joint {joint.name}: actuated but without motor/limits")
        model = tables.model(motor.model.name)
        positions = (
            _position_limits(
                model, motor.direction, motor.zero_offset_ticks, limits.lower_rad, limits.upper_rad
            )
            if config.position_limits
            else None
        )
        entries[motor.chain].append(
            MotorEntry(
                joint_index=index,
                joint=joint.name,
                dxl_id=motor.dxl_id,
                model=model,
                direction=motor.direction,
                zero_offset_ticks=motor.zero_offset_ticks,
                current_limit_raw=_current_limit_raw(
                    model, limits.effort_nm, config.current_limit_scale
                ),
                position_limits_raw=positions,
            )
        )
    return tuple(_layout(name, tuple(motors), config) for name, motors in entries.items())


def _layout(name: str, motors: tuple[MotorEntry, ...], config: BusMasterConfig) -> ChainLayout:
    if not motors:
        raise BusMasterConfigError(f"chain {name}: no motor of the description is on it")
    first = motors[0].model
    block, goal = _block(first, config), first.goal_current_item
    for m in motors[1:]:
        other, other_goal = _block(m.model, config), m.model.goal_current_item
        if (other.address, other.length, other.fields) != (
            block.address,
            block.length,
            block.fields,
        ):
            raise BusMasterConfigError(
                f"chain {name}: ID {m.dxl_id} ({m.model.name}) reads block {other.address}+"
                f"{other.length}, ID {motors[0].dxl_id} ({first.name}) {block.address}+"
                f"{block.length}: one Sync Read cannot serve both"
            )
        same_enable = m.model.item("torque_enable").address == first.item("torque_enable").address
        if (other_goal.address, other_goal.size) != (goal.address, goal.size) or not same_enable:
            raise BusMasterConfigError(
                f"chain {name}: ID {m.dxl_id} ({m.model.name}) takes goal current and torque "
                f"enable at other addresses than ID {motors[0].dxl_id} ({first.name})"
            )
    return ChainLayout(name, motors, block, goal, _limit_item(first))
