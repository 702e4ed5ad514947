"""The small interface between an emulated motor and what it drives.

An emulated DYNAMIXEL device turns its coil current into an output-side torque and reads the
joint back through this interface. Two things implement it: the stand-alone joint model
(rotor + load inertia, friction, gear; used until a physics plant is attached) and a joint of
the PyBullet plant. The motor never knows which.
"""

from __future__ import annotations

from typing import Protocol


class Joint(Protocol):
    """One actuated joint, seen from the output side of its gearbox (SI units)."""

    def apply_torque(self, torque_nm: float) -> None:
        """Set the output-side motor torque [N m] held until the next call."""
        ...

    def position(self) -> float:
        """Joint angle [rad]."""
        ...

    def velocity(self) -> float:
        """Joint angular velocity [rad/s]."""
        ...
