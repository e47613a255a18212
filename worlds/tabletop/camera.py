"""What a camera above the table sees (DAHLIA §III-D: the reporter's observations).

Structured and plain: one record per visible object, ordered by obj_id. Objects
under a cloth or a basket are absent until the occluder is moved.
"""

from __future__ import annotations

from .world import World, rounded as _r


def observe(world: World) -> dict:
    """The camera's view as JSON-able data: {"objects": [...]} ordered by obj_id."""
    records = []
    for obj in world.visible_objects():
        records.append({
            "name": obj.name, "kind": obj.kind, "color": obj.color, "size_name": obj.size_name,
            "size": _r(obj.size), "position": [_r(obj.x), _r(obj.y), _r(world.z(obj))],
            "yaw": _r(obj.yaw), "level": obj.level,
            "rests_on": [world.objects[s].name for s in obj.supports if world.visible(world.objects[s])],
        })
    return {"objects": records}
