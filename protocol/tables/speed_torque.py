"""A motor's speed-torque line: what the supply voltage leaves against the back-EMF.

A DC (or BLDC with a current-controlled drive) motor at supply voltage ``V`` turns at most at
its no-load speed ``w0``; at output speed ``w`` the coil current a drive can push toward the
motion falls linearly to zero there, while a current against the motion (braking) gets the
back-EMF's help. At the output, with ``g`` the line's gradient [N m s/rad]::

    -g (w0 + w)  <=  tau  <=  g (w0 - w)

ROBOTIS prints two points of the line for each PRO model at 24 V: the no-load speed, and the
continuous speed at the continuous torque, so ``g = torque_c / (w0 - w_c)`` (an H54-200:
44.7 N m over 33.1 - 29.0 rpm, about 104 N m per rad/s). The line is the ideal motor's; the
real one also saturates at its current limit (the Torque Limit register), which the emulator
applies first. In the family files each model may carry
``speed_torque = { no_load_speed_rpm, continuous_speed_rpm, continuous_torque_nm, source }``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from protocol.tables import _schema as s

RPM_TO_RAD_S = 2.0 * math.pi / 60.0
REQUIRED = ("no_load_speed_rpm", "continuous_speed_rpm", "continuous_torque_nm")


@dataclass(frozen=True)
class SpeedTorque:
    """Two points of the line, at the output: no load, and the continuous rating.

    Attributes:
        no_load_speed_rpm: output speed with no load [rev/min].
        continuous_speed_rpm: output speed at the continuous torque [rev/min].
        continuous_torque_nm: the continuous torque [N m].
        source: where the figures come from.
    """

    no_load_speed_rpm: float
    continuous_speed_rpm: float
    continuous_torque_nm: float
    source: str = ""

    @property
    def no_load_speed_rad_s(self) -> float:
        """``w0`` [rad/s]."""
        return self.no_load_speed_rpm * RPM_TO_RAD_S

    @property
    def gradient_nm_s_per_rad(self) -> float:
        """``g``: torque lost per unit of output speed [N m s/rad]."""
        drop = (self.no_load_speed_rpm - self.continuous_speed_rpm) * RPM_TO_RAD_S
        return self.continuous_torque_nm / drop

    def torque_bounds_nm(self, velocity_rad_s: float) -> tuple[float, float]:
        """``(low, high)`` output torque [N m] the supply leaves at ``velocity_rad_s``."""
        g, w0 = self.gradient_nm_s_per_rad, self.no_load_speed_rad_s
        return -g * (w0 + velocity_rad_s), g * (w0 - velocity_rad_s)


def parse_speed_torque(ctx: str, raw: Any) -> SpeedTorque:
    """A model's ``speed_torque`` table, checked (ConfigError naming ``ctx`` and the key)."""
    ctx = f"{ctx}: speed_torque"
    s.check_keys(ctx, raw, frozenset(REQUIRED), {"source"})
    values = [s.get_float(ctx, raw, key) for key in REQUIRED]
    if values[1] >= values[0]:
        s.fail(ctx, f"continuous_speed_rpm {values[1]} must be below no_load_speed_rpm "
                    f"{values[0]}")
    return SpeedTorque(*values, source=s.get_str(ctx, raw, "source", ""))
