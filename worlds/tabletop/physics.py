"""Top-down pymunk physics for the table plane (LoHoRavens' PyBullet, flattened).

Gravity is 0; floor friction is a pivot joint and a gear joint from each body to
what it rests on (the static body for level 0, its first support otherwise) with
bounded force, as pymunk's top-down examples do. Stacks are symbolic levels:
a shape collides only with shapes of its own level (category = mask = 1 << level),
and a bowl's rim collides with what lies in it. The space is built fresh per
episode, bodies are added in object-id order, and settling is a fixed number of
fixed-size steps, so a seed always gives the same trajectory on one platform.

Internally lengths are millimetres: pymunk's slop and bias defaults are tuned for
units near 1, far from metre-sized blocks.
"""

from __future__ import annotations

import math

import pymunk

from . import frame
from .objects import BOWL_INNER_RADIUS, COLLIDERS, TableObject, fixture_outline

MM = 1000.0
DT = 1.0 / 120.0
SETTLE_STEPS = 48
ITERATIONS = 20
FRICTION_COEFF = 0.6
DAMPING = 0.01  # fraction of velocity kept per second: a pushed block stops within millimetres
SEPARATION_RATE = 0.3  # fraction of an overlap removed per 1/60 s: gentle pushes, no tunnelling
GRAVITY_MM = 9810.0  # only for the friction bound mu * m * g
DENSITY = 1e-6  # kg per mm^2 of footprint (the mass scale only sets the friction/contact ratio)
WALL_RADIUS = 1.0
FIXTURE_WALL_RADIUS = 8.0  # thick: a block pressed by a neighbour never crosses it
ALL_LEVELS = 0xFFFFFFFF
MAX_LEVEL = 15  # bits 0-15: stack levels; bits 16-31: "inside bowl k" (a rim touches only its contents)
RIM_SEGMENTS = 16


def _level_filter(level: int, bowl_bit: int = 0) -> pymunk.ShapeFilter:
    bits = (1 << min(level, MAX_LEVEL)) | bowl_bit
    return pymunk.ShapeFilter(categories=bits, mask=bits)


class Physics:
    """The pymunk space of one episode: one dynamic body per collider object."""

    def __init__(self, objects: list[TableObject]):
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = ITERATIONS
        self.space.collision_slop = 0.05
        self.space.collision_bias = pow(1.0 - SEPARATION_RATE, 60.0)
        self.space.damping = DAMPING
        self.bodies: dict[int, pymunk.Body] = {}
        self.shapes: dict[int, list[pymunk.Shape]] = {}
        self.rim_shapes: dict[int, list[pymunk.Shape]] = {}
        self.joints: dict[int, list[pymunk.Constraint]] = {}
        bowls = sorted(o.oid for o in objects if o.kind == "bowl")
        self.bowl_bits = {oid: 1 << (MAX_LEVEL + 1 + k) for k, oid in enumerate(bowls[:32 - MAX_LEVEL - 1])}
        self._add_table_walls()
        for obj in sorted(objects, key=lambda o: o.oid):
            if obj.kind == "fixture":
                self._add_fixture(obj)
            elif obj.kind in COLLIDERS:
                self._add_body(obj)

    # -- construction ------------------------------------------------------
    def _add_table_walls(self) -> None:
        corners = [(frame.X_MIN, frame.Y_MIN), (frame.X_MAX, frame.Y_MIN),
                   (frame.X_MAX, frame.Y_MAX), (frame.X_MIN, frame.Y_MAX)]
        static = self.space.static_body
        for i in range(4):
            a, b = corners[i], corners[(i + 1) % 4]
            # Walls sit just outside the table edge so they never overlap an object on it.
            seg = pymunk.Segment(static, _mm_out(a), _mm_out(b), 10.0)
            seg.filter = pymunk.ShapeFilter(categories=ALL_LEVELS, mask=ALL_LEVELS)
            seg.friction = 0.0
            self.space.add(seg)

    def _add_fixture(self, obj: TableObject) -> None:
        # The wall's inner face lies FIXTURE_CLEARANCE outside the slots.
        outline = fixture_outline(obj, FIXTURE_WALL_RADIUS / MM)
        static = self.space.static_body
        for i in range(len(outline)):
            a, b = outline[i], outline[(i + 1) % len(outline)]
            seg = pymunk.Segment(static, _mm(a), _mm(b), FIXTURE_WALL_RADIUS)
            seg.filter = _level_filter(0)
            seg.friction = 0.0
            self.space.add(seg)

    def _add_body(self, obj: TableObject) -> None:
        if obj.kind == "block":
            side = obj.size * MM
            mass = DENSITY * side * side
            body = pymunk.Body(mass, pymunk.moment_for_box(mass, (side, side)))
            shapes: list[pymunk.Shape] = [pymunk.Poly.create_box(body, (side, side), radius=0.0)]
        else:
            radius = obj.size / 2.0 * MM
            mass = DENSITY * math.pi * radius * radius
            body = pymunk.Body(mass, pymunk.moment_for_circle(mass, 0.0, radius))
            shapes = [pymunk.Circle(body, radius)]
        for shape in shapes:
            shape.friction = 0.0
        body.position = (obj.x * MM, obj.y * MM)
        body.angle = obj.yaw
        self.space.add(body, *shapes)
        self.bodies[obj.oid] = body
        self.shapes[obj.oid] = shapes
        self.joints[obj.oid] = []
        if obj.kind == "bowl":
            self.rim_shapes[obj.oid] = self._add_rim(body)

    def _add_rim(self, body: pymunk.Body) -> list[pymunk.Shape]:
        r = (BOWL_INNER_RADIUS * MM) + WALL_RADIUS
        pts = [(r * math.cos(2 * math.pi * k / RIM_SEGMENTS), r * math.sin(2 * math.pi * k / RIM_SEGMENTS))
               for k in range(RIM_SEGMENTS)]
        rim = [pymunk.Segment(body, pts[k], pts[(k + 1) % RIM_SEGMENTS], WALL_RADIUS) for k in range(RIM_SEGMENTS)]
        for seg in rim:
            seg.friction = 0.0
        self.space.add(*rim)
        return rim

    # -- updates from the symbolic world ------------------------------------
    def sync(self, obj: TableObject) -> None:
        """Copy an object's pose, level and support into its body, filters and joints."""
        body = self.bodies.get(obj.oid)
        if body is None:
            return
        body.position = (obj.x * MM, obj.y * MM)
        body.angle = obj.yaw
        body.velocity = (0.0, 0.0)
        body.angular_velocity = 0.0
        inside = self.bowl_bits.get(obj.supports[0], 0) if obj.supports else 0
        for shape in self.shapes[obj.oid]:
            shape.filter = _level_filter(obj.level, inside)
        rim_bit = self.bowl_bits.get(obj.oid, 0)
        for seg in self.rim_shapes.get(obj.oid, []):
            seg.filter = pymunk.ShapeFilter(categories=rim_bit, mask=rim_bit)
        for joint in self.joints[obj.oid]:
            self.space.remove(joint)
        ground = self.bodies[obj.supports[0]] if obj.supports else self.space.static_body
        self.joints[obj.oid] = self._friction_joints(ground, body)
        self.space.add(*self.joints[obj.oid])
        self.space.reindex_shapes_for_body(body)

    def _friction_joints(self, ground: pymunk.Body, body: pymunk.Body) -> list[pymunk.Constraint]:
        pivot = pymunk.PivotJoint(ground, body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0  # no position correction: it only removes velocity (friction)
        pivot.max_force = FRICTION_COEFF * body.mass * GRAVITY_MM
        gear = pymunk.GearJoint(ground, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = FRICTION_COEFF * body.mass * GRAVITY_MM * 10.0
        pivot.collide_bodies = gear.collide_bodies = False
        return [pivot, gear]

    # -- simulation ----------------------------------------------------------
    def settle(self) -> None:
        """Run the fixed settling schedule, then stop every body."""
        for body in self._sorted_bodies():
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
        for _ in range(SETTLE_STEPS):
            self.space.step(DT)
        for body in self._sorted_bodies():
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0

    def pose(self, oid: int) -> tuple[float, float, float] | None:
        body = self.bodies.get(oid)
        if body is None:
            return None
        x, y = body.position
        return x / MM, y / MM, body.angle

    def _sorted_bodies(self) -> list[pymunk.Body]:
        return [self.bodies[k] for k in sorted(self.bodies)]


def _mm(p: tuple[float, float]) -> tuple[float, float]:
    return p[0] * MM, p[1] * MM


def _mm_out(p: tuple[float, float]) -> tuple[float, float]:
    """A table corner pushed outward by the wall radius, in millimetres."""
    cx, cy = (frame.X_MIN + frame.X_MAX) / 2.0, (frame.Y_MIN + frame.Y_MAX) / 2.0
    dx = 10.0 if p[0] > cx else -10.0
    dy = 10.0 if p[1] > cy else -10.0
    return p[0] * MM + dx, p[1] * MM + dy
