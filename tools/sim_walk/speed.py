"""How fast the walk drives each joint, against its motor's rated speed.

Without their speed-torque line (``DeviceConfig.speed_torque_limit``) the emulated DYNAMIXEL
PRO motors give the commanded torque at any speed, so a walk can ask more speed than the real
motor has: an H54's Velocity Limit is about 3.5 rad/s at the output, near its no-load speed,
and the real motor's torque falls to zero there. With the line they brake past it, but the
body can still carry a joint beyond its rating. The referee feeds this watch the joint
velocities the robot measured every walking cycle; the summary reports the peak against the
limit and how many cycles were above it, so that a walk which would not run on the robot says
so.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


class JointSpeedWatch:
    """Peak ``|velocity| / limit`` per walk, and the cycles with any joint over its limit."""

    def __init__(self, names: Sequence[str], limits_rad_s: Sequence[float]) -> None:
        """``limits_rad_s`` per joint, in the order of ``names`` [rad/s]; each must be > 0."""
        if len(names) != len(limits_rad_s):
            raise ValueError(f"{len(names)} joint names but {len(limits_rad_s)} speed limits")
        for name, limit in zip(names, limits_rad_s, strict=True):
            if not limit > 0.0:
                raise ValueError(f"joint {name}: speed limit must be > 0 rad/s, got {limit}")
        self.names = tuple(names)
        self._inverse_limit = 1.0 / np.asarray(limits_rad_s, dtype=float)
        self._ratio = np.zeros(len(self.names))
        self.over_limit_cycles = 0
        self.peak_ratio = 0.0
        self.peak_speed_rad_s = 0.0
        self.peak_joint = ""

    def update(self, velocity_rad_s: np.ndarray) -> None:
        """One cycle's joint velocities [rad/s] (the order of ``names``)."""
        ratio = self._ratio
        np.abs(velocity_rad_s, out=ratio)
        ratio *= self._inverse_limit
        k = int(np.argmax(ratio))
        worst = float(ratio[k])
        self.over_limit_cycles += int(worst > 1.0)
        if worst > self.peak_ratio:
            self.peak_ratio = worst
            self.peak_speed_rad_s = abs(float(velocity_rad_s[k]))
            self.peak_joint = self.names[k]
