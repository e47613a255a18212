"""The kitchen API: DAHLIA's tabletop API wrapped for CALVIN and Franka Kitchen (DAHLIA Sec. IV, Table V).

"We wrapped the underlying interface to make the naming and functionality
consistent with previous APIs." `KitchenAPI` is `TabletopAPI` plus fixtures, a
kettle and the verbs they need, named like the tabletop's (`get_obj_pos`,
`put_first_on_second`): `get_joint_state`, `get_joint_limits`, `is_obj_on`,
`slide_obj`, `rotate_obj`, `press_obj`, `lift_obj`. Plain data in and out; a bad
argument raises `TabletopError` and changes nothing. Deviations from the 3D
benchmarks (docs/spec-notes.md, "Articulated fixtures"): "lift" holds a block at a height above
the table; "rotate" of a block changes its yaw about z+.
"""

from __future__ import annotations

import math

from . import arguments, frame
from .api import TabletopAPI
from .articulated import PRISMATIC, REVOLUTE, TOGGLE, Fixture
from .errors import TabletopError
from .kitchen import KitchenWorld, check_amount
from .world import rounded as _r

MAX_SLIDE = 0.5  # m: any slide command beyond the workspace is a bad argument, not a long pull
MAX_TURN = 2 * math.pi
MAX_LIFT = 0.3  # m above the table
FIXTURE_Z = 0.0


class KitchenAPI(TabletopAPI):
    """The tabletop functions (DAHLIA Table I) and the fixture functions of the kitchen scenes."""

    def __init__(self, kitchen: KitchenWorld):
        super().__init__(kitchen.world)
        self._kitchen = kitchen

    # -- scene queries ---------------------------------------------------------
    def get_obj_names(self):
        """get_obj_names() -> list of str
        Return the names of all objects the camera sees, ordered by obj_id: blocks as on the
        tabletop ('small red block with obj_id 1'), and the fixtures and the kettle, e.g.
        'drawer with obj_id 4', 'top left burner knob with obj_id 9', 'light switch with obj_id 12',
        'left hinge cabinet door with obj_id 7', 'top left burner with obj_id 5', 'kettle with obj_id 3'.
        """
        items = [(o.oid, o.name) for o in self._world.visible_objects()]
        items += [(f.oid, f.name) for f in self._kitchen.fixtures.values()]
        if self._kitchen.kettle is not None:
            items.append((self._kitchen.kettle.oid, self._kitchen.kettle.name))
        return [name for _, name in sorted(items)]

    def get_obj_pos(self, obj):
        """get_obj_pos(obj) -> list
        Return a list of len(obj) 3d positions [x, y, z] (metres), even when obj is just one name:
        a block's centre (z counts a lift), a fixture's handle (where the gripper holds it), the kettle.
        """
        result = []
        for name in arguments.names(obj, "obj"):
            fixture = self._kitchen.fixture(name)
            kettle = self._kitchen.kettle
            if fixture is not None:
                hx, hy = fixture.handle()
                result.append([_r(hx), _r(hy), FIXTURE_Z])
            elif kettle is not None and name == kettle.name:
                result.append([_r(kettle.x), _r(kettle.y), _r(kettle.size / 2)])
            else:
                block = self._objects(name, "obj")[0]
                result.append([_r(block.x), _r(block.y), _r(self._kitchen.block_z(block.oid))])
        return result

    def get_joint_state(self, obj):
        """get_joint_state(obj) -> float
        Return the joint position of one fixture: metres pulled out for a drawer, a sliding door,
        a slider cabinet or a lever switch; radians turned for a hinged door or a knob (positive:
        counter-clockwise seen from above). 0 is closed (off); the limits bound it.
        """
        return _r(self._joint(obj, "get_joint_state").q)

    def get_joint_limits(self, obj):
        """get_joint_limits(obj) -> [lower, upper]
        Return the joint limits of one fixture (metres or radians, as get_joint_state). One limit
        is 0 (closed); the other says how far and which way it opens: a door with limits
        [-1.9, 0] opens clockwise, a knob with [0, 1.57] turns on counter-clockwise.
        """
        f = self._joint(obj, "get_joint_limits")
        return [_r(f.lower), _r(f.upper)]

    def is_obj_on(self, obj):
        """is_obj_on(obj) -> bool
        Return whether a switch, a button or a light switch is on. A lever switch is on once
        slid at least 60% of its travel; a button or a light switch flips with every press.
        """
        f = self._fixture(obj, "is_obj_on")
        if f.joint != TOGGLE and f.kind != "switch":
            raise TabletopError(f"is_obj_on: {f.name!r} is a {f.kind}, not a switch, button or light switch")
        return f.is_on()

    # -- manipulation --------------------------------------------------------------
    def slide_obj(self, obj, distance):
        """slide_obj(obj, distance) -> None
        Grasp the handle of a drawer, a sliding door, a slider cabinet or a lever switch and pull
        it by distance metres along its rail (positive opens, negative closes); it stops at its
        limits. The gripper occasionally slips (nothing moves); the reached position is slightly noisy.
        """
        f = self._fixture(obj, "slide_obj")
        if f.joint != PRISMATIC:
            raise TabletopError(f"slide_obj: {f.name!r} does not slide; use rotate_obj or press_obj")
        self._kitchen.actuate(f, check_amount(distance, "distance", MAX_SLIDE))

    def rotate_obj(self, obj, angle):
        """rotate_obj(obj, angle) -> None
        Turn one object by angle radians about z+ (positive: counter-clockwise seen from above;
        "to the right" is clockwise, negative): a knob or a hinged door about its joint (it stops
        at its limits), or a block in place about its centre (its yaw changes; a held block is set
        down first). Slightly noisy; a grasp occasionally fails (nothing moves).
        """
        amount = check_amount(angle, "angle", MAX_TURN)
        if isinstance(obj, str) and self._kitchen.fixture(obj) is not None:
            f = self._kitchen.fixture(obj)
            if f.joint != REVOLUTE:
                raise TabletopError(f"rotate_obj: {f.name!r} does not turn; use slide_obj or press_obj")
            self._kitchen.actuate(f, amount)
            return
        block = self._block(obj, "rotate_obj")
        self._check_free_top(block, "rotate_obj")
        self._kitchen.release(block.oid)
        self._world.put(block, block.x, block.y, frame.wrap_angle(block.yaw + amount))

    def press_obj(self, obj):
        """press_obj(obj) -> None
        Press a button or a light switch once: it flips between off and on. A press occasionally
        misses (nothing changes).
        """
        f = self._fixture(obj, "press_obj")
        if f.joint != TOGGLE:
            raise TabletopError(f"press_obj: {f.name!r} is not a button or a light switch")
        self._kitchen.press(f)

    def lift_obj(self, obj, height):
        """lift_obj(obj, height) -> None
        Pick the block named obj and hold it with its bottom height metres above the table
        (0 < height <= 0.3); the held block stays in the gripper until another lift, a rotate_obj
        or a put_first_on_second of it. Nothing may rest on it. A grasp occasionally fails.
        """
        block = self._block(obj, "lift_obj")
        amount = check_amount(height, "height", MAX_LIFT)
        if amount <= 0:
            raise TabletopError(f"height must be above the table (> 0), got {height!r}")
        self._check_free_top(block, "lift_obj")
        self._kitchen.lift(block.oid, amount)

    def put_first_on_second(self, obj1, obj2):
        """put_first_on_second(obj1, obj2) -> None
        As on the tabletop for blocks (a held block is set down first). obj1 may also be the kettle:
        it is carried to obj2, a burner's name (onto the burner plate) or a position [x, y] /
        [x, y, z]. Fixtures cannot be picked. Placement is slightly noisy, and a grasp occasionally
        fails (nothing moves).
        """
        kettle = self._kitchen.kettle
        if kettle is not None and obj1 == kettle.name:
            if isinstance(obj2, str):
                target = self._kitchen.fixture(obj2)
                if target is None or target.kind != "burner":
                    raise TabletopError(f"obj2: the kettle goes onto a burner or a position, got {obj2!r}")
                x, y = target.x, target.y
            else:
                x, y, _ = arguments.pose(obj2, "obj2")
            self._kitchen.move_kettle(x, y)
            return
        if isinstance(obj1, str) and self._kitchen.fixture(obj1) is not None:
            raise TabletopError(f"{obj1!r} is a fixture and cannot be picked")
        if isinstance(obj2, str) and (self._kitchen.fixture(obj2) is not None or (kettle and obj2 == kettle.name)):
            raise TabletopError(f"obj2: cannot put anything onto {obj2!r}")
        held = self._kitchen.held
        if held is not None and isinstance(obj2, str) and self._world.by_name(obj2) is not None \
                and self._world.by_name(obj2).oid == held[0]:
            raise TabletopError(f"obj2: {obj2!r} is held in the gripper; put it down first")
        super().put_first_on_second(obj1, obj2)  # validates and raises before anything changes
        if held is not None and isinstance(obj1, str) and self._world.by_name(obj1) is not None \
                and self._world.by_name(obj1).oid == held[0]:
            self._kitchen.release(held[0])

    # -- helpers (not part of the plan-facing API) ---------------------------------
    def _fixture(self, obj, what: str) -> Fixture:
        if not isinstance(obj, str):
            raise TabletopError(f"{what}: obj must be one fixture name (str), got {arguments.short(obj)}")
        f = self._kitchen.fixture(obj)
        if f is None:
            raise TabletopError(f"{what}: no fixture named {obj!r}; get_obj_names() lists them")
        return f

    def _joint(self, obj, what: str) -> Fixture:
        f = self._fixture(obj, what)
        if f.joint not in (PRISMATIC, REVOLUTE):
            hint = " (it is pressed, not moved)" if f.joint == TOGGLE else ""
            raise TabletopError(f"{what}: {f.name!r} has no joint{hint}")
        return f

    def _block(self, obj, what: str):
        if not isinstance(obj, str):
            raise TabletopError(f"{what}: obj must be one object name (str), got {arguments.short(obj)}")
        block = self._objects(obj, "obj")[0]
        if block.kind != "block":
            raise TabletopError(f"{what}: {block.name!r} is not a block")
        return block

    def _check_free_top(self, block, what: str) -> None:
        if self._world.above(block.oid):
            raise TabletopError(f"{what}: something rests on {block.name!r}; move it first")
