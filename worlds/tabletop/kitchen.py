"""The ground truth of a kitchen episode (DAHLIA Table V): the tabletop world plus fixtures and a kettle.

`KitchenWorld` owns the blocks (a `World`, so pick-and-place behaves exactly as on
the tabletop), the articulated fixtures, the kettle and the block held by a lift.
Actuations are seeded like puts: the gripper slips now and then (nothing moves)
and reaches the commanded position only up to a small relative error; the joint
limits stop it. Plans never see this object; `KitchenAPI` wraps it.
"""

from __future__ import annotations

import math

from . import articulated
from .articulated import PRISMATIC, REVOLUTE, TOGGLE, Fixture, Kettle
from .errors import TabletopError
from .seeding import stream
from .world import World, rounded, state_hash

SLIP_RATE = 0.02  # like World's GRASP_FAILURE_RATE: the gripper loses the handle, the fixture stays
ACTUATION_ERROR = 0.02  # relative, standard deviation, clipped at 3 sigma
KETTLE_NOISE = 0.002  # m per axis


class KitchenWorld:
    """Blocks (a tabletop `World`), fixtures by obj_id, an optional kettle, and the lifted block."""

    def __init__(self, world: World, fixtures: list[Fixture], kettle: Kettle | None = None, task: str = ""):
        self.world = world
        self.task = task  # names the actuation streams, so one seed's slips differ between subtasks
        self.fixtures: dict[int, Fixture] = {f.oid: f for f in sorted(fixtures, key=lambda f: f.oid)}
        self.kettle = kettle
        self.held: tuple[int, float] | None = None  # (block obj_id, height of its bottom above the table)
        self.act_count = 0  # actuations so far: the index of each one's random stream

    @property
    def seed(self) -> int:
        return self.world.seed

    def fixture(self, name: str) -> Fixture | None:
        for f in self.fixtures.values():
            if f.name == name:
                return f
        return None

    # -- actuation --------------------------------------------------------------
    def _next_rng(self):
        rng = stream(self.seed, f"kitchen-act/{self.task}/{self.act_count}")
        self.act_count += 1
        return rng

    def actuate(self, fixture: Fixture, delta: float) -> bool:
        """Move a prismatic or revolute fixture's joint by `delta` (with seeded error); False if the grip slipped."""
        rng = self._next_rng()
        if rng.random() < SLIP_RATE:
            return False
        error = max(-3 * ACTUATION_ERROR, min(3 * ACTUATION_ERROR, rng.gauss(0.0, ACTUATION_ERROR)))
        fixture.q = articulated.drive(fixture, fixture.q + delta * (1.0 + error))
        return True

    def press(self, fixture: Fixture) -> bool:
        rng = self._next_rng()
        if rng.random() < SLIP_RATE:
            return False
        fixture.on = not fixture.on
        return True

    def move_kettle(self, x: float, y: float) -> bool:
        rng = self._next_rng()
        if rng.random() < SLIP_RATE:
            return False
        self.kettle.x = x + max(-3 * KETTLE_NOISE, min(3 * KETTLE_NOISE, rng.gauss(0.0, KETTLE_NOISE)))
        self.kettle.y = y + max(-3 * KETTLE_NOISE, min(3 * KETTLE_NOISE, rng.gauss(0.0, KETTLE_NOISE)))
        return True

    def lift(self, oid: int, height: float) -> bool:
        rng = self._next_rng()
        if rng.random() < SLIP_RATE:
            return False
        self.held = (oid, height)
        return True

    def release(self, oid: int) -> None:
        """A held block is set down where it is (it never left its place in the plane)."""
        if self.held is not None and self.held[0] == oid:
            self.held = None

    def block_z(self, oid: int) -> float:
        obj = self.world.objects[oid]
        if self.held is not None and self.held[0] == oid:
            return self.held[1] + obj.height / 2.0
        return self.world.z(obj)

    # -- ground truth -----------------------------------------------------------
    def state(self) -> dict:
        """Plain-data ground truth: the blocks' records (z counting a lift), fixtures, kettle, held block."""
        state = self.world.state()
        for rec in state["objects"]:
            rec["pos"][2] = rounded(self.block_z(rec["id"]))
        state["fixtures"] = [fixture_record(f) for f in self.fixtures.values()]
        state["kettle"] = kettle_record(self.kettle) if self.kettle else None
        state["held"] = self.held[0] if self.held else None
        return state

    def state_hash(self) -> str:
        return state_hash(self.state())

    def observe(self) -> list[dict]:
        """The camera's view of the fixtures and the kettle (joint readings included, as a state estimator gives)."""
        records = [{**fixture_record(f), "position": [rounded(v) for v in f.handle()] + [0.0]}
                   for f in self.fixtures.values()]
        if self.kettle:
            records.append({**kettle_record(self.kettle), "position": [rounded(self.kettle.x),
                                                                        rounded(self.kettle.y), 0.06]})
        return records


def fixture_record(f: Fixture) -> dict:
    record = {"id": f.oid, "name": f.name, "kind": f.kind, "joint": f.joint, "anchor": [rounded(f.x), rounded(f.y)]}
    if f.joint in (PRISMATIC, REVOLUTE):
        record.update(q=rounded(f.q), limits=[rounded(f.lower), rounded(f.upper)])
    if f.joint == TOGGLE or f.kind == "switch":
        record["on"] = f.is_on()
    return record


def kettle_record(k: Kettle) -> dict:
    return {"id": k.oid, "name": k.name, "kind": "kettle", "pos": [rounded(k.x), rounded(k.y)]}


def check_amount(value, what: str, limit: float) -> float:
    """A finite number with |value| <= limit, else TabletopError (nothing changes)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise TabletopError(f"{what} must be a finite number, got {value!r}")
    if abs(value) > limit:
        raise TabletopError(f"{what} must lie within [-{limit}, {limit}], got {value!r}")
    return float(value)
