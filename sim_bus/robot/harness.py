"""A harness for the simulated robot: the pelvis pinned to the world until it may stand.

Real motors power up with torque off, so the joints go limp until the bus master has
configured and enabled them; on the real robot a gantry or a person holds it meanwhile. The
:class:`Harness` is a PyBullet fixed constraint between the pelvis and the world at the pose
the pelvis has when it is attached (the standing spawn pose). The constraint acts on the
pelvis only: the legs hang from it and sag under gravity while their torque is off.
"""

from __future__ import annotations

import pybullet

from sim_bus.plant import Plant

#: Force and torque the constraint may use [N] (far above anything 45 kg can produce).
HOLD_MAX_FORCE_N = 1e6


class Harness:
    """Pins ``plant``'s pelvis where it is now; :meth:`release` lets go (for good)."""

    def __init__(self, plant: Plant) -> None:
        self._plant = plant
        client, body = plant.client, plant.body.body_id
        # Constraint frames are PyBullet's base inertial (CoM) frame: pin that one as it is.
        position, orientation = client.getBasePositionAndOrientation(body)
        self._constraint: int | None = client.createConstraint(
            body,
            -1,
            -1,
            -1,
            pybullet.JOINT_FIXED,
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            position,
            childFrameOrientation=orientation,
        )
        client.changeConstraint(self._constraint, maxForce=HOLD_MAX_FORCE_N)

    @property
    def holding(self) -> bool:
        """Whether the pelvis is still pinned."""
        return self._constraint is not None

    def release(self) -> None:
        """Remove the constraint (nothing happens if already released)."""
        if self._constraint is not None:
            if self._plant.client is not None:
                self._plant.client.removeConstraint(self._constraint)
            self._constraint = None
