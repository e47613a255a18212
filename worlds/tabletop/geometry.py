"""Planar convex-polygon helpers for footprints, supports and overlap checks.

Footprints are convex polygons given as counter-clockwise (x, y) vertex lists.
The stability rule (a support polygon must contain the centre) and the landing
rule (what lies beneath a placed object) are built on these.
"""

from __future__ import annotations

import math

Point = tuple[float, float]
Polygon = list[Point]

CIRCLE_SEGMENTS = 16


def square(cx: float, cy: float, size: float, yaw: float) -> Polygon:
    """The footprint of a square of edge `size` centred at (cx, cy) rotated by `yaw`."""
    h = size / 2.0
    c, s = math.cos(yaw), math.sin(yaw)
    return [(cx + c * dx - s * dy, cy + s * dx + c * dy) for dx, dy in ((-h, -h), (h, -h), (h, h), (-h, h))]


def disc(cx: float, cy: float, radius: float) -> Polygon:
    """A circle approximated by a regular polygon with CIRCLE_SEGMENTS vertices."""
    return [(cx + radius * math.cos(2 * math.pi * k / CIRCLE_SEGMENTS),
             cy + radius * math.sin(2 * math.pi * k / CIRCLE_SEGMENTS)) for k in range(CIRCLE_SEGMENTS)]


def area(poly: Polygon) -> float:
    """Signed shoelace area (positive for counter-clockwise polygons)."""
    n = len(poly)
    return 0.5 * math.fsum(poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n))


def clip(subject: Polygon, clipper: Polygon) -> Polygon:
    """Sutherland-Hodgman: the intersection of `subject` with the convex CCW `clipper`."""
    output = list(subject)
    n = len(clipper)
    for i in range(n):
        if not output:
            break
        ax, ay = clipper[i]
        bx, by = clipper[(i + 1) % n]

        def inside(p: Point) -> bool:
            return (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) >= 0.0

        def cross_point(p: Point, q: Point) -> Point:
            dx1, dy1 = q[0] - p[0], q[1] - p[1]
            dx2, dy2 = bx - ax, by - ay
            denom = dx1 * dy2 - dy1 * dx2
            t = ((ax - p[0]) * dy2 - (ay - p[1]) * dx2) / denom
            return (p[0] + t * dx1, p[1] + t * dy1)

        previous, output = output, []
        for j, current in enumerate(previous):
            prior = previous[j - 1]
            if inside(current):
                if not inside(prior):
                    output.append(cross_point(prior, current))
                output.append(current)
            elif inside(prior):
                output.append(cross_point(prior, current))
    return output


def overlap_area(a: Polygon, b: Polygon) -> float:
    """Area of the intersection of two convex CCW polygons."""
    inter = clip(a, b)
    return area(inter) if len(inter) >= 3 else 0.0


def convex_hull(points: list[Point]) -> Polygon:
    """Andrew's monotone chain; counter-clockwise, no collinear points."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def inside_depth(poly: Polygon, p: Point) -> float:
    """Signed distance from p to the boundary of convex CCW `poly` (> 0 inside)."""
    if len(poly) < 3:
        return -math.inf
    depth = math.inf
    n = len(poly)
    for i in range(n):
        ax, ay = poly[i]
        bx, by = poly[(i + 1) % n]
        length = math.hypot(bx - ax, by - ay)
        if length == 0.0:
            continue
        depth = min(depth, ((bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax)) / length)
    return depth


def bbox(poly: Polygon) -> tuple[float, float, float, float]:
    """Axis-aligned bounds (x_min, y_min, x_max, y_max)."""
    xs = [p[0] for p in poly]
    ys = [p[1] for p in poly]
    return min(xs), min(ys), max(xs), max(ys)
