"""Convex CoP regions: a foot's CoP box, the hull of two feet in double support.

A region is a convex polygon kept both as counter-clockwise vertices and as half-planes
``n_i . p <= h_i`` with unit outward normals, so that containment, projection (clamping the CoP)
and the support function (used by the oracle's Minkowski sums) are each a few lines.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

Vec2 = tuple[float, float]
Box2 = tuple[tuple[float, float], tuple[float, float]]


@dataclass(frozen=True, slots=True)
class ConvexPolygon:
    """A convex polygon in the world frame [m].

    Attributes:
        vertices: counter-clockwise corners.
        normals: unit outward normal of the edge from vertex i to vertex i+1.
        offsets: ``h_i`` with ``n_i . p <= h_i`` inside.
    """

    vertices: tuple[Vec2, ...]
    normals: tuple[Vec2, ...]
    offsets: tuple[float, ...]

    def violation(self, point: Vec2) -> float:
        """``max_i (n_i . p - h_i)`` [m]: <= 0 inside, the distance outside an edge otherwise."""
        return max(
            n[0] * point[0] + n[1] * point[1] - h
            for n, h in zip(self.normals, self.offsets, strict=True)
        )

    def contains(self, point: Vec2, tolerance_m: float = 1e-9) -> bool:
        """True if ``point`` lies inside or within ``tolerance_m`` of the polygon."""
        return self.violation(point) <= tolerance_m

    def support(self, direction: Vec2) -> float:
        """Support function ``max_{p in P} d . p`` [m * |d|]."""
        return max(direction[0] * v[0] + direction[1] * v[1] for v in self.vertices)

    def project(self, point: Vec2) -> Vec2:
        """The nearest point of the polygon to ``point`` (the point itself if inside)."""
        if self.violation(point) <= 0.0:
            return point
        best, best_d2 = point, math.inf
        count = len(self.vertices)
        for i in range(count):
            a, b = self.vertices[i], self.vertices[(i + 1) % count]
            q = _closest_on_segment(point, a, b)
            d2 = (q[0] - point[0]) ** 2 + (q[1] - point[1]) ** 2
            if d2 < best_d2:
                best, best_d2 = q, d2
        return best


def box_polygon(box: Box2) -> ConvexPolygon:
    """The polygon of an axis-aligned box ``((xmin, xmax), (ymin, ymax))``."""
    (x0, x1), (y0, y1) = box
    return convex_hull([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])


def hull_of_boxes(boxes: Iterable[Box2]) -> ConvexPolygon:
    """The convex hull of the corners of several boxes (e.g. both feet in double support)."""
    corners = [(x, y) for (xs, ys) in boxes for x in xs for y in ys]
    return convex_hull(corners)


def convex_hull(points: Iterable[Vec2]) -> ConvexPolygon:
    """Andrew's monotone chain hull, counter-clockwise, collinear points dropped."""
    pts = sorted(set(points))
    if len(pts) < 3:
        raise ValueError(f"convex_hull: need 3 distinct points, got {len(pts)}")

    def half(seq: list[Vec2]) -> list[Vec2]:
        out: list[Vec2] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 1e-15:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    vertices = tuple(lower[:-1] + upper[:-1])
    normals, offsets = [], []
    for i, a in enumerate(vertices):
        b = vertices[(i + 1) % len(vertices)]
        ex, ey = b[0] - a[0], b[1] - a[1]
        length = math.hypot(ex, ey)
        n = (ey / length, -ex / length)  # outward for a counter-clockwise polygon
        normals.append(n)
        offsets.append(n[0] * a[0] + n[1] * a[1])
    return ConvexPolygon(vertices, tuple(normals), tuple(offsets))


def clamp_to_box(point: Vec2, box: Box2) -> Vec2:
    """Per-axis clamp of ``point`` into ``box`` (the Euclidean projection onto a box)."""
    (x0, x1), (y0, y1) = box
    return (min(max(point[0], x0), x1), min(max(point[1], y0), y1))


def _cross(o: Vec2, a: Vec2, b: Vec2) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2:
    ex, ey = b[0] - a[0], b[1] - a[1]
    s = ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (ex * ex + ey * ey)
    s = min(max(s, 0.0), 1.0)
    return (a[0] + s * ex, a[1] + s * ey)
