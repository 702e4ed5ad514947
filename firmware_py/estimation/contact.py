"""Contact state of each foot from its ankle F/T vertical force, with hysteresis.

A foot touches down when the vertical force the foot exerts on the leg (the sensor's force z,
+m g per foot standing) rises above the "on" threshold and lifts off when it has stayed below
the lower "off" threshold for ``lift_off_cycles`` cycles in a row; in between it keeps its
state, so noise around one threshold cannot make the contact chatter, and a landing's impact,
which unloads the other foot for a cycle or two, is not a lift-off. The swing foot's own weight
and inertia read a few newtons either way.

The support weights (how much each stance foot counts in the odometry) are the vertical forces
above the "off" threshold: they go to zero continuously as a foot unloads, before it lifts off.
"""

from __future__ import annotations

from firmware_py.estimation.config import ContactConfig

LEFT = 0
RIGHT = 1
SIDES = ("left", "right")  # index -> description side name


def contact_with_hysteresis(
    in_contact: bool, vertical_force_n: float, on_force_n: float, off_force_n: float
) -> bool:
    """The next contact state of one foot from its vertical force [N]."""
    if in_contact:
        return vertical_force_n >= off_force_n
    return vertical_force_n > on_force_n


class FootContacts:
    """Contact flags and events of both feet (index ``LEFT`` = 0, ``RIGHT`` = 1).

    After :meth:`update`: ``in_contact[i]``, ``touched_down[i]`` (this update) and
    ``lifted_off[i]`` (this update), ``support_weight[i]`` (>= 0, zero when not in contact).
    All are Python lists of fixed length 2, updated in place.
    """

    def __init__(self, config: ContactConfig) -> None:
        self.config = config
        self.in_contact = [False, False]
        self.touched_down = [False, False]
        self.lifted_off = [False, False]
        self.support_weight = [0.0, 0.0]
        self._below = [0, 0]  # cycles in a row below the lift-off force, while in contact

    def reset(self) -> None:
        """Both feet out of contact, no events."""
        for i in (LEFT, RIGHT):
            self.in_contact[i] = False
            self.touched_down[i] = False
            self.lifted_off[i] = False
            self.support_weight[i] = 0.0
            self._below[i] = 0

    def update(self, left_vertical_force_n: float, right_vertical_force_n: float) -> None:
        """New contact states from the two vertical forces [N]."""
        c = self.config
        on, off = c.on_force_n, c.off_force_n
        in_contact, below = self.in_contact, self._below
        for i, force in ((LEFT, left_vertical_force_n), (RIGHT, right_vertical_force_n)):
            before = in_contact[i]
            # contact_with_hysteresis, inlined (a call per foot and cycle saved)
            now = force >= off if before else force > on
            if before and not now:
                below[i] += 1
                now = below[i] < c.lift_off_cycles
            if now:
                below[i] = 0 if force >= off else below[i]
            in_contact[i] = now
            self.touched_down[i] = now and not before
            self.lifted_off[i] = before and not now
            # max(0.0, force - off) as the builtin's comparison, without its call
            above = force - off
            self.support_weight[i] = (above if above > 0.0 else 0.0) if now else 0.0

    @property
    def loaded(self) -> bool:
        """Whether some foot carries weight (a force above the lift-off force)."""
        return self.support_weight[LEFT] > 0.0 or self.support_weight[RIGHT] > 0.0

    @property
    def count(self) -> int:
        """How many feet are in contact (0, 1 or 2)."""
        return int(self.in_contact[LEFT]) + int(self.in_contact[RIGHT])
