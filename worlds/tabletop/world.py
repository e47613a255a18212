"""The tabletop world of one episode: objects, physics, and pick-and-place.

`World.put` is the effect of DAHLIA's `put_first_on_second` (Table I): a seeded
grasp may fail (nothing moves); otherwise the object is lifted (what rested on
it falls, except a bowl's contents, which it carries), dropped at the target
with seeded placement noise, comes to rest by the rules in `stacking`, and the
physics settles; objects that lost their support afterwards fall or topple.
"""

from __future__ import annotations

import hashlib
import json
import math

from . import frame, stacking
from .errors import TabletopError
from .objects import COLLIDERS, MOVABLE, OCCLUDERS, TableObject
from .physics import Physics
from .seeding import stream

PLACEMENT_NOISE = 0.001  # m, standard deviation per axis, clipped at 3 sigma
YAW_NOISE = math.radians(1.0)
GRASP_FAILURE_RATE = 0.02
MAX_STABILITY_ROUNDS = 4


class World:
    """Ground truth of one episode. The harness and the API wrap it; plans never see it."""

    def __init__(self, objects: list[TableObject], seed: int):
        self.seed = int(seed)
        self.objects: dict[int, TableObject] = {o.oid: o for o in sorted(objects, key=lambda o: o.oid)}
        self.put_count = 0  # valid puts so far: the index of each put's random stream
        self.free_pos_count = 0
        self.physics = Physics(list(self.objects.values()))
        for obj in self.objects.values():
            self.physics.sync(obj)

    # -- queries --------------------------------------------------------------
    def visible(self, obj: TableObject) -> bool:
        return obj.covered_by is None

    def visible_objects(self) -> list[TableObject]:
        return [o for o in self.objects.values() if self.visible(o)]

    def by_name(self, name: str) -> TableObject | None:
        for obj in self.visible_objects():
            if obj.name == name:
                return obj
        return None

    def above(self, oid: int) -> list[TableObject]:
        """Everything resting on `oid`, directly or not, ordered bottom-up (level, id)."""
        found: dict[int, TableObject] = {}
        frontier = [oid]
        while frontier:
            current = frontier.pop()
            for obj in self.objects.values():
                if current in obj.supports and obj.oid not in found:
                    found[obj.oid] = obj
                    frontier.append(obj.oid)
        return sorted(found.values(), key=lambda o: (o.level, o.oid))

    def z(self, obj: TableObject) -> float:
        return stacking.centre_z(obj, self.objects)

    # -- pick and place -------------------------------------------------------
    def check_put(self, obj: TableObject, target: TableObject | None) -> None:
        """Raise TabletopError when the put makes no sense; changes nothing."""
        if obj.kind not in MOVABLE:
            raise TabletopError(f"{obj.name!r} is a {obj.kind} fixed to the table and cannot be picked")
        if target is None:
            return
        if target.oid == obj.oid:
            raise TabletopError(f"cannot put {obj.name!r} onto itself")
        if target.oid in {o.oid for o in self.above(obj.oid)}:
            raise TabletopError(f"cannot put {obj.name!r} onto {target.name!r}, which rests on it")

    def target_pose(self, obj: TableObject, target: TableObject) -> tuple[float, float, float]:
        """Where a put onto `target` aims: its centre (a fixture's slot (0,0)); aligned with a zone,
        a block or a fixture, keeping its own rotation in a bowl or on a round or soft object."""
        if target.kind in ("zone", "fixture", "block"):
            return target.x, target.y, target.yaw
        return target.x, target.y, obj.yaw

    def put(self, obj: TableObject, x: float, y: float, yaw: float) -> bool:
        """Pick `obj` and drop it at (x, y, yaw) with noise; False when the grasp failed."""
        if not frame.finite(x, y, yaw):  # checked before anything changes: no NaN or infinity enters the world
            raise TabletopError(f"put of {obj.name!r}: the pose ({x!r}, {y!r}, {yaw!r}) is not finite")
        rng = stream(self.seed, f"put/{self.put_count}")
        self.put_count += 1
        if rng.random() < GRASP_FAILURE_RATE:
            return False
        x += _clipped_gauss(rng, PLACEMENT_NOISE)
        y += _clipped_gauss(rng, PLACEMENT_NOISE)
        yaw = frame.wrap_angle(yaw + _clipped_gauss(rng, YAW_NOISE))
        fallback_angle = rng.uniform(-math.pi, math.pi)
        x, y = stacking.clamp_to_table(obj, x, y)

        carried = self.above(obj.oid) if obj.kind == "bowl" else []
        falling = [] if obj.kind == "bowl" else self.above(obj.oid)
        lifted = {obj.oid} | {o.oid for o in carried}
        if obj.kind in OCCLUDERS:
            for hidden in self.objects.values():
                if hidden.covered_by == obj.oid:
                    hidden.covered_by = None
        for fallen in falling:
            resting_on_it = {o.oid for o in self.above(fallen.oid)}
            self._rest(fallen, fallen.x, fallen.y, fallen.yaw, lifted | {fallen.oid} | resting_on_it, fallback_angle)
        old_x, old_y, old_level = obj.x, obj.y, obj.level
        self._rest(obj, x, y, yaw, lifted, fallback_angle)
        for item in carried:
            item.x += obj.x - old_x
            item.y += obj.y - old_y
            item.level += obj.level - old_level
        self._settle()
        return True

    def _rest(self, obj: TableObject, x: float, y: float, yaw: float, exclude: set[int],
              fallback_angle: float) -> None:
        """Apply the landing rule, toppling at most twice before settling for the table."""
        for _ in range(3):
            outcome = stacking.landing(obj, x, y, yaw, self.objects, exclude)
            if isinstance(outcome, stacking.Rest):
                obj.x, obj.y, obj.yaw = outcome.x, outcome.y, yaw
                obj.level, obj.supports = outcome.level, outcome.supports
                return
            x, y = stacking.beside(obj, self.objects[outcome.beside], x, y, yaw, fallback_angle)
        x, y = stacking.clear_spot(obj, x, y, yaw, self.objects, exclude)
        obj.x, obj.y, obj.yaw, obj.level, obj.supports = x, y, yaw, 0, ()

    def _settle(self) -> None:
        """Settle the physics, then let unsupported objects fall, until nothing changes.

        Should falls keep cascading for MAX_STABILITY_ROUNDS, what is still unsupported
        goes to the nearest clear spot on the table and the physics settles once more.
        """
        for _ in range(MAX_STABILITY_ROUNDS):
            self._step_physics()
            if not self._drop_unsupported():
                return
        self._drop_unsupported(to_clear_table=True)
        self._step_physics()

    def _step_physics(self) -> None:
        """One fixed settling run; poses flow from the symbolic world into pymunk and back."""
        for obj in self.objects.values():
            self.physics.sync(obj)
        before = {oid: (o.x, o.y) for oid, o in self.objects.items()}
        self.physics.settle()
        for obj in self.objects.values():
            pose = self.physics.pose(obj.oid)
            if pose is not None:
                obj.x, obj.y, obj.yaw = pose[0], pose[1], frame.wrap_angle(pose[2])
        # Bodiless objects (a cloth) move with what they rest on.
        for obj in self.objects.values():
            if obj.kind not in COLLIDERS and obj.supports:
                support = self.objects[obj.supports[0]]
                bx, by = before[support.oid]
                obj.x += support.x - bx
                obj.y += support.y - by
        self._check_finite()

    def _drop_unsupported(self, to_clear_table: bool = False) -> bool:
        changed = False
        for obj in sorted(self.objects.values(), key=lambda o: (o.level, o.oid)):
            if obj.level == 0 or obj.kind not in COLLIDERS:
                continue
            supports = stacking.still_supported(obj, self.objects)
            if supports is None:
                exclude = {obj.oid} | {o.oid for o in self.above(obj.oid)}
                if to_clear_table:
                    obj.x, obj.y = stacking.clear_spot(obj, obj.x, obj.y, obj.yaw, self.objects, exclude)
                    obj.level, obj.supports = 0, ()
                else:
                    self._rest(obj, obj.x, obj.y, obj.yaw, exclude, 0.0)
                changed = True
            elif supports != obj.supports:
                obj.supports = supports
        return changed

    def _check_finite(self) -> None:
        for obj in self.objects.values():
            if not frame.finite(obj.x, obj.y, obj.yaw):
                raise RuntimeError(f"physics produced a non-finite pose for {obj.name!r}")

    # -- ground truth ---------------------------------------------------------
    def state(self) -> dict:
        """Plain-data ground truth (rounded to 1e-6): what checkers score and hashes pin."""
        return {"objects": [object_record(o, self) for o in self.objects.values()]}

    def state_hash(self) -> str:
        return state_hash(self.state())


def object_record(obj: TableObject, world: World) -> dict:
    record = {
        "id": obj.oid, "name": obj.name, "kind": obj.kind, "color": obj.color,
        "size": rounded(obj.size), "size_name": obj.size_name,
        "pos": [rounded(obj.x), rounded(obj.y), rounded(world.z(obj))], "yaw": rounded(obj.yaw),
        "level": obj.level, "supports": list(obj.supports),
        "covered_by": obj.covered_by,
    }
    return record


def state_hash(state: dict) -> str:
    """SHA-256 of the canonical JSON (sorted keys, no spaces) of a state."""
    text = json.dumps(state, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def rounded(v: float) -> float:
    """Round to 1e-6 (a micrometre) and drop the sign of zero, for states and API results."""
    return round(float(v), 6) + 0.0


def _clipped_gauss(rng, sigma: float) -> float:
    return max(-3.0 * sigma, min(3.0 * sigma, rng.gauss(0.0, sigma)))
