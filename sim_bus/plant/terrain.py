"""What the robot stands on: flat ground, or bricks the size of the foot at fixed footholds.

The paper's experiment: 11 steps of 0.15 m on bricks the size of the foot (0.20 x 0.11 m).
:func:`paper_footholds` gives the two starting footholds (feet side by side, 0.16 m apart)
and then one foothold per step, alternating feet; :func:`brick_terrain` puts one brick of
``brick_height_m`` under each, on a ground that is lower than the brick tops everywhere
else. Bricks that would overlap are one longer brick: the first step of the first swing foot
is half a stride (0.15 m), shorter than the 0.20 m sole, so its brick joins the starting one.
World frame: x forward, y left, z up; the ground plane is z = ``ground_height_m``.
"""

from __future__ import annotations

from dataclasses import dataclass

from sim_bus.errors import SimBusError

Vector2 = tuple[float, float]
Vector3 = tuple[float, float, float]

# The paper's numbers (reference/robot.md).
PAPER_STEP_COUNT = 11
PAPER_STEP_LENGTH_M = 0.15
STEP_WIDTH_M = 0.16
BRICK_SIZE_XY_M: Vector2 = (0.20, 0.11)
BRICK_HEIGHT_M = 0.05


@dataclass(frozen=True)
class Brick:
    """A box resting on the ground: centre of its top face in world [m] and edge lengths [m]."""

    top_center_in_world_m: Vector3
    size_m: Vector3

    @property
    def center_in_world_m(self) -> Vector3:
        """Centre of the box [m]."""
        x, y, z = self.top_center_in_world_m
        return (x, y, z - 0.5 * self.size_m[2])


@dataclass(frozen=True)
class Terrain:
    """Ground plane height, bricks, where the robot starts (midpoint between its soles) and
    the height of the surface under the starting feet [m]."""

    ground_height_m: float = 0.0
    bricks: tuple[Brick, ...] = ()
    start_midpoint_xy_m: Vector2 = (0.0, 0.0)
    start_support_height_m: float = 0.0


def flat_ground(ground_height_m: float = 0.0) -> Terrain:
    """Flat ground, the robot starting at the origin."""
    return Terrain(ground_height_m, (), (0.0, 0.0), ground_height_m)


def paper_footholds(
    step_count: int = PAPER_STEP_COUNT,
    step_length_m: float = PAPER_STEP_LENGTH_M,
    step_width_m: float = STEP_WIDTH_M,
    first_swing: str = "left",
) -> tuple[Vector2, ...]:
    """Sole-centre footholds (x, y) [m]: right and left start side by side at x = 0, then
    ``step_count`` steps of ``step_length_m``, alternating feet from ``first_swing``."""
    if first_swing not in ("left", "right"):
        raise SimBusError(f"first_swing must be 'left' or 'right', not {first_swing!r}")
    half = 0.5 * step_width_m
    footholds: list[Vector2] = [(0.0, -half), (0.0, half)]
    side = 1.0 if first_swing == "left" else -1.0
    for step in range(1, step_count + 1):
        footholds.append((step * step_length_m, side * half))
        side = -side
    return tuple(footholds)


def brick_terrain(
    footholds_xy_m: tuple[Vector2, ...],
    brick_height_m: float = BRICK_HEIGHT_M,
    brick_size_xy_m: Vector2 = BRICK_SIZE_XY_M,
    ground_height_m: float = 0.0,
) -> Terrain:
    """One brick under each foothold; the first two are where the feet start."""
    if len(footholds_xy_m) < 2:
        raise SimBusError("brick_terrain needs at least the two starting footholds")
    if brick_height_m <= 0.0:
        raise SimBusError(f"brick_height_m must be > 0, not {brick_height_m}")
    top = ground_height_m + brick_height_m
    boxes: list[list[float]] = []  # [x_min, x_max, y_min, y_max] of each brick
    for x, y in footholds_xy_m:
        box = [
            x - 0.5 * brick_size_xy_m[0],
            x + 0.5 * brick_size_xy_m[0],
            y - 0.5 * brick_size_xy_m[1],
            y + 0.5 * brick_size_xy_m[1],
        ]
        for other in boxes:
            if box[0] < other[1] and other[0] < box[1] and box[2] < other[3] and other[2] < box[3]:
                other[:] = [
                    min(box[0], other[0]),
                    max(box[1], other[1]),
                    min(box[2], other[2]),
                    max(box[3], other[3]),
                ]
                break
        else:
            boxes.append(box)
    bricks = tuple(
        Brick(
            (0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), top),
            (b[1] - b[0], b[3] - b[2], brick_height_m),
        )
        for b in boxes
    )
    (x0, y0), (x1, y1) = footholds_xy_m[0], footholds_xy_m[1]
    return Terrain(ground_height_m, bricks, (0.5 * (x0 + x1), 0.5 * (y0 + y1)), top)
