"""What the host shows next to the numbers: joint names, motor IDs, chains, and display limits.

Telemetry carries values only; names and limits come from the robot description
(``protocol.robot``) and the motors' control tables (``protocol.tables``), both shared
contracts the host may read. When a stream's joint or chain count differs from the
description, generic labels (``joint 0``, ``chain 0``) and no limits are used instead.

Display limits (values beyond them are highlighted, never acted upon): the joint's position
and speed limits, a current limit equal to the joint's effort limit through the model's
torque constant [A], and the model's temperature limit [degC].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from protocol.robot import RobotDescription, load_robot_description
from protocol.tables import model as table_model


@dataclass(frozen=True)
class JointLabel:
    """One joint as displayed: name, motor, and the limits beyond which a value is flagged."""

    name: str
    motor_id: int | None = None
    chain: str = ""
    lower_rad: float = -math.inf
    upper_rad: float = math.inf
    velocity_limit_rad_s: float = math.inf
    current_limit_a: float = math.inf
    temperature_limit_degc: float = math.inf
    error_bits: tuple[tuple[int, str], ...] = ()

    def error_text(self, flags: int) -> str:
        """The hardware error byte as names (``overheating+overload``), hex if unknown."""
        if flags == 0:
            return "-"
        names = [name for bit, name in self.error_bits if flags & (1 << bit)]
        known = sum(1 << bit for bit, _ in self.error_bits)
        if not names or flags & ~known:
            return f"0x{flags:02x}"
        return "+".join(names)


@dataclass(frozen=True)
class RobotLabels:
    """Labels for a stream of ``len(joints)`` joints on ``len(chains)`` chains."""

    joints: tuple[JointLabel, ...]
    chains: tuple[str, ...]
    foot_length_m: float = 0.22
    foot_width_m: float = 0.12


def generic_labels(joint_count: int, chain_count: int) -> RobotLabels:
    """Numbered joints and chains without limits."""
    joints = tuple(JointLabel(f"joint {i}") for i in range(joint_count))
    return RobotLabels(joints, tuple(f"chain {i}" for i in range(chain_count)))


def labels_from_description(description: RobotDescription) -> RobotLabels:
    """Labels and display limits of every actuated joint of ``description``, in joint order."""
    joints = []
    for joint in description.actuated_joints:
        limits, motor = joint.limits, joint.motor
        if limits is None or motor is None:
            joints.append(JointLabel(joint.name))
            continue
        table = table_model(motor.model.name)
        temperature = table.item("temperature_limit").initial
        joints.append(
            JointLabel(
                name=joint.name,
                motor_id=motor.dxl_id,
                chain=motor.chain,
                lower_rad=limits.lower_rad,
                upper_rad=limits.upper_rad,
                velocity_limit_rad_s=limits.velocity_rad_s,
                current_limit_a=table.torque_to_current_a(limits.effort_nm),
                temperature_limit_degc=float(temperature) if temperature is not None else math.inf,
                error_bits=tuple(table.hardware_error_bits),
            )
        )
    foot = description.feet[0] if description.feet else None
    return RobotLabels(
        tuple(joints),
        description.chains,
        foot.length_m if foot else 0.22,
        foot.width_m if foot else 0.12,
    )


@lru_cache(maxsize=1)
def _default_labels() -> RobotLabels:
    return labels_from_description(load_robot_description())


def robot_labels(joint_count: int, chain_count: int) -> RobotLabels:
    """The robot description's labels if the counts match it, generic labels otherwise."""
    labels = _default_labels()
    if len(labels.joints) == joint_count and len(labels.chains) == chain_count:
        return labels
    return generic_labels(joint_count, chain_count)
