"""DAHLIA's scene and manipulation API (Table I; Appendix A's "Existing Method Explanations").

`TabletopAPI`'s public methods are exactly the functions a code plan may call;
their docstrings are the API documentation a planner reads. Arguments and
results are plain data (str, float, lists). A bad argument raises
`TabletopError` and changes nothing. The API sees only what the camera sees:
objects under a cloth or a basket are unknown until the occluder is moved.
"""

from __future__ import annotations

import math

from . import arguments, frame
from .errors import TabletopError
from .geometry import bbox
from .objects import TableObject, footprints
from .seeding import stream
from .world import World, rounded as _r

POSITION_RADIUS = 0.02  # DAHLIA code: is_target_occupied(targ, r=0.02) for a position
FREE_CLEARANCE = 0.04  # a free position keeps every object's box this far away
FREE_POS_TRIES = 4000


class TabletopAPI:
    """The functions a plan may call (DAHLIA Table I). Units are metres and radians."""

    def __init__(self, world: World):
        self._world = world

    # -- scene queries ---------------------------------------------------------
    def get_obj_names(self):
        """get_obj_names() -> list of str
        Return the names of all objects the camera sees, ordered by obj_id, e.g.
        ['small red block with obj_id 1', 'blue bowl with obj_id 2', 'green zone with obj_id 3'].
        A name holds the size (blocks: 'small' 0.04 m or 'big' 0.06 m), the colour, the kind
        (block, bowl, zone, ball, L-shaped fixture, cloth, basket) and a unique obj_id.
        Objects hidden under a cloth or a basket are not listed until the cover is moved away.
        """
        return [o.name for o in self._world.visible_objects()]

    def get_obj_pos(self, obj):
        """get_obj_pos(obj) -> list
        Return a list of len(obj) 3d positions [x, y, z] (metres, centre of the object),
        even when obj is just one object name and not a list of names.
        """
        return [self._position(o) for o in self._objects(obj, "obj")]

    def get_obj_rot(self, obj):
        """get_obj_rot(obj) -> list
        Return a list of len(obj) 4d quaternion orientations [qx, qy, qz, qw], even when
        obj is just one object name and not a list of names. Objects only turn about z+.
        """
        return [frame.yaw_to_quat(o.yaw) for o in self._objects(obj, "obj")]

    def get_bbox(self, obj):
        """get_bbox(obj) -> [x_min, y_min, z_min, x_max, y_max, z_max]
        Return the axis-aligned bounding box of one object (metres). Its size is
        [x_max - x_min, y_max - y_min, z_max - z_min]; a block's edge is its size.
        """
        target = self._objects(obj, "obj")
        if len(target) != 1:
            raise TabletopError(f"get_bbox takes one object name, got {len(target)} names")
        return self._bbox(target[0])

    def denormalize(self, pos):
        """denormalize(pos) -> list
        Convert a normalized position [u, v] (each in [0, 1]) into table coordinates [x, y]:
        u runs from the left edge (y = -0.5) to the right edge (y = 0.5), v from the bottom
        (front) edge (x = 0.75) to the top (rear) edge (x = 0.25). So [0, 1] is the top left
        corner and [0.5, 0.5] the table centre. A third value z is passed through unchanged.
        """
        u, v, *rest = arguments.unit_position(pos, "pos")
        x = frame.X_MAX - v * (frame.X_MAX - frame.X_MIN)
        y = frame.Y_MIN + u * (frame.Y_MAX - frame.Y_MIN)
        return [_r(x), _r(y)] + [_r(z) for z in rest]

    def is_target_occupied(self, targ):
        """is_target_occupied(targ) -> list of str
        Return the names of the objects occupying a target, ordered by obj_id; [] if it is free.
        targ is a position [x, y] / [x, y, z] / [[x, y, z], [qx, qy, qz, qw]]: objects whose
        bounding box comes within 0.02 m of it (zones included); or an object name: the other
        objects (zones excluded) whose bounding box comes within half the target's box diagonal
        of its centre, e.g. the blocks in a zone or a bowl.
        """
        if isinstance(targ, str):
            target = self._objects(targ, "targ")[0]
            lo_x, lo_y, _, hi_x, hi_y, _ = self._bbox(target)
            centre, radius = (target.x, target.y), 0.5 * math.hypot(hi_x - lo_x, hi_y - lo_y)
            candidates = [o for o in self._world.visible_objects() if o.oid != target.oid and o.kind != "zone"]
        else:
            x, y, _ = arguments.pose(targ, "targ")
            centre, radius = (x, y), POSITION_RADIUS
            candidates = self._world.visible_objects()
        return [o.name for o in candidates if _box_distance(self._bbox(o), centre) <= radius]

    def get_random_free_pos(self, targ=None, search_area=None):
        """get_random_free_pos(targ=None, search_area=None) -> [[x, y, z], [qx, qy, qz, qw]]
        Return a random free pose on the table: no object (zones included) within 0.04 m of
        it, and away from targ. targ is None, an object name, a position, or a list of these
        (names keep half their box diagonal away, positions 0.04 m). search_area is
        [x_min, y_min, x_max, y_max] (None: the whole table). Raises an error if the area
        holds no free position.
        """
        keep_away = self._keep_away(targ)
        x_min, y_min, x_max, y_max = (arguments.area(search_area, "search_area") if search_area is not None
                                      else (frame.X_MIN, frame.Y_MIN, frame.X_MAX, frame.Y_MAX))
        inset_x = min(0.03, 0.45 * (x_max - x_min))
        inset_y = min(0.03, 0.45 * (y_max - y_min))
        boxes = [self._bbox(o) for o in self._world.visible_objects()]
        rng = stream(self._world.seed, f"free-pos/{self._world.free_pos_count}")
        for _ in range(FREE_POS_TRIES):
            x = rng.uniform(x_min + inset_x, x_max - inset_x)
            y = rng.uniform(y_min + inset_y, y_max - inset_y)
            if all(_box_distance(b, (x, y)) > FREE_CLEARANCE for b in boxes) and all(
                    math.hypot(x - kx, y - ky) > kr for kx, ky, kr in keep_away):
                self._world.free_pos_count += 1
                return [[_r(x), _r(y), 0.0], [0.0, 0.0, 0.0, 1.0]]
        raise TabletopError(f"no free position in search_area {[x_min, y_min, x_max, y_max]} away from targ")

    # -- manipulation --------------------------------------------------------------
    def put_first_on_second(self, obj1, obj2):
        """put_first_on_second(obj1, obj2) -> bool
        Let the robot pick the object named obj1 and put it on obj2: another object's name
        (onto a block: on top of its stack; into a bowl; into a zone: at its centre, aligned
        with it; onto an L-shaped fixture: into its (0,0) slot), or a pose [x, y] /
        [x, y, z] / [[x, y, z], [qx, qy, qz, qw]] (without a rotation the object is placed
        with rotation [0, 0, 0, 1]). The object lands on whatever lies beneath the target
        point; placed too far from the centre of what is beneath, it topples to the table
        beside it. Placement is slightly noisy, and a grasp occasionally fails: nothing moves and
        the call returns False (True when the object was placed).
        Whatever rested on obj1 falls to the table, except a bowl's contents, which move with it.
        """
        if not isinstance(obj1, str):
            raise TabletopError(f"obj1 must be an object name (str), got {arguments.short(obj1)}")
        source = self._objects(obj1, "obj1")[0]
        if isinstance(obj2, str):
            target = self._objects(obj2, "obj2")[0]
            self._world.check_put(source, target)
            x, y, yaw = self._world.target_pose(source, target)
        else:
            x, y, yaw = arguments.pose(obj2, "obj2")
            self._world.check_put(source, None)
        return self._world.put(source, x, y, yaw)

    # -- helpers (not part of the plan-facing API) ---------------------------------
    def _objects(self, arg, what: str) -> list[TableObject]:
        found = []
        for name in arguments.names(arg, what):
            obj = self._world.by_name(name)
            if obj is None:
                raise TabletopError(f"{what}: no visible object named {name!r}; get_obj_names() lists them")
            found.append(obj)
        return found

    def _position(self, obj: TableObject) -> list[float]:
        return [_r(obj.x), _r(obj.y), _r(self._world.z(obj))]

    def _bbox(self, obj: TableObject) -> list[float]:
        corners = [p for piece in footprints(obj) for p in piece]
        x_min, y_min, x_max, y_max = bbox(corners)
        z = self._world.z(obj)
        return [_r(x_min), _r(y_min), _r(z - obj.height / 2.0), _r(x_max), _r(y_max), _r(z + obj.height / 2.0)]

    def _keep_away(self, targ) -> list[tuple[float, float, float]]:
        if targ is None:
            return []
        items = targ if isinstance(targ, (list, tuple)) and not _looks_like_position(targ) else [targ]
        if len(items) > arguments.MAX_NAMES:  # each one is checked against every try: bound the work
            raise TabletopError(f"targ holds {len(items)} objects or positions; at most {arguments.MAX_NAMES}")
        result = []
        for item in items:
            if isinstance(item, str):
                obj = self._objects(item, "targ")[0]
                lo_x, lo_y, _, hi_x, hi_y, _ = self._bbox(obj)
                result.append((obj.x, obj.y, 0.5 * math.hypot(hi_x - lo_x, hi_y - lo_y)))
            else:
                x, y, _ = arguments.pose(item, "targ")
                result.append((x, y, FREE_CLEARANCE))
        return result


def _looks_like_position(value) -> bool:
    return arguments.is_pose(value) or (
        isinstance(value, (list, tuple)) and 2 <= len(value) <= 3 and all(arguments.is_number(v) for v in value))


def _box_distance(box: list[float], point: tuple[float, float]) -> float:
    """Distance in the table plane from a point to an axis-aligned box [x0, y0, z0, x1, y1, z1]."""
    dx = max(box[0] - point[0], 0.0, point[0] - box[3])
    dy = max(box[1] - point[1], 0.0, point[1] - box[4])
    return math.hypot(dx, dy)

