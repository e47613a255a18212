"""What the scripted kitchen reporter makes of the camera's pictures (DAHLIA Table V), as a VLM would.

The request carries, per snapshot, an RGB image and a depth image of the counter and
one camera line (the pixel grid); the text lists the names perception gives. From
these alone (no joint reading, no limit, no world) this module finds:

- sliders (drawer, sliding door, slider cabinet, lever switch): a gray rail with a
  brown stop bar at its closed end and a handle; how far open = where the handle sits
  between the closed end and the rail's far end; a lever switch is on when its handle
  is gold;
- doors (microwave, hinge cabinet): a steel-blue bar from a black hinge pin and, when
  it is open, the peru frame line where it closes; the swing is the angle between them;
- burner knobs: an olive disc with a white pointer (off = pointing to the rear) and a
  stove pictogram in front (which quarter is filled says which burner it lights);
- the light: a gold ring shines around the light switch while the light is on;
- burner plates (dark-red rings), the kettle (a teal disc) and blocks (raised squares
  in the depth image, named by colour as on the tabletop, lifted by their height).

It knows what each part looks like (one colour word each, `PARTS`) and how furniture
works: drawers pull out to the front, sliding doors and slider cabinets move sideways,
a lever switch is the short rail, doors swing out towards the front, the microwave's
door is the longest, "left" and "right" are image columns, "top" and "bottom" rows.
Positions are pixel centroids, off by up to a pixel (2 mm here); a knob's pointer angle
by a few degrees.
"""

from __future__ import annotations

import math

import numpy as np

from llm_stub.tabletop import vision

PARTS = {"rail": (128, 128, 128), "stop": (139, 69, 19), "handle": (25, 25, 112), "door": (70, 130, 180),
         "frame": (205, 133, 63), "hinge": (0, 0, 0), "knob": (85, 107, 47), "pointer": (255, 255, 255),
         "pictogram": (75, 0, 130), "on": (255, 215, 0), "off": (169, 169, 169), "ring": (139, 0, 0),
         "kettle": (0, 128, 128)}  # CSS gray, saddlebrown, midnightblue, steelblue, peru, black, ...
MATCH = 8.0  # RGB distance within which a pixel is that part (the render has no blur; a blue block is 18 from steelblue)
BLOCK_MM = 35  # a surface this high above the counter that is no part: a block (blocks stand 40 mm)


def label_pixels(rgb: np.ndarray) -> dict[str, np.ndarray]:
    """A boolean mask per part."""
    px = rgb.astype(np.int32)
    return {name: ((px - np.array(colour)) ** 2).sum(2) <= MATCH ** 2 for name, colour in PARTS.items()}


def perceive(rgb: np.ndarray, depth: np.ndarray, camera: vision.Camera, names: list[str]) -> dict:
    masks = label_pixels(rgb)
    heights = np.clip(camera.height_mm - depth.astype(np.int64), 0, None)
    any_part = np.zeros(heights.shape, dtype=bool)
    for mask in masks.values():
        any_part |= mask
    return {"sliders": _sliders(masks, camera), "doors": _doors(masks, camera), "knobs": _knobs(masks, camera),
            "lit": _lit(masks), "rings": _blobs(masks["ring"], camera, 40), "kettle": _blobs(masks["kettle"], camera, 40),
            "toggles": _blobs(masks["on"] | masks["off"], camera, 40),
            "blocks": _blocks(rgb, heights, (heights >= BLOCK_MM) & ~any_part, camera, names)}


def _table(camera, pixels: np.ndarray) -> np.ndarray:
    """(n, 2) pixel (row, col) -> (n, 2) table (x, y)."""
    x, y = camera.to_table(pixels[:, 0].astype(float), pixels[:, 1].astype(float))
    return np.stack([x, y], axis=1)


def _blobs(mask, camera, least: int) -> list[dict]:
    out = []
    for group in vision.components(mask):
        if len(group) >= least:
            xy = _table(camera, group).mean(0)
            rows, cols = group[:, 0], group[:, 1]
            fill = len(group) / ((rows.max() - rows.min() + 1) * (cols.max() - cols.min() + 1))
            out.append({"xy": (float(xy[0]), float(xy[1])), "area": len(group), "fill": float(fill)})
    return sorted(out, key=lambda b: b["xy"])


def _sliders(masks, camera) -> list[dict]:
    out = []
    stops = [_table(camera, g).mean(0) for g in vision.components(masks["stop"]) if len(g) >= 5]
    body = masks["rail"] | masks["handle"] | masks["on"]
    for group in vision.components(body):
        parts = {k: group[masks[k][group[:, 0], group[:, 1]]] for k in ("rail", "handle", "on")}
        if len(parts["rail"]) < 10 or not stops:
            continue
        rail = _table(camera, parts["rail"])
        centre = rail.mean(0)
        _, _, vt = np.linalg.svd(rail - centre, full_matrices=False)
        axis = vt[0]
        stop = min(stops, key=lambda s: float(np.min(np.hypot(*(rail - s).T))))  # the stop behind this rail's end
        if (stop - centre) @ axis > 0:
            axis = -axis  # from the closed end (the stop's side) outwards
        grip = np.concatenate([parts["handle"], parts["on"]])
        if not len(grip):
            continue
        handle = _table(camera, grip).mean(0)
        along = (rail - centre) @ axis
        h = float((handle - centre) @ axis)
        closed, far = min(float(along.min()), h), max(float(along.max()), h)
        length = far - closed
        out.append({"axis": (float(axis[0]), float(axis[1])), "length": length,
                    "fraction": (h - closed) / length if length > 0 else 0.0, "to_go": far - h,
                    "on": len(parts["on"]) > len(parts["handle"]), "xy": (float(handle[0]), float(handle[1]))})
    return out


def _doors(masks, camera) -> list[dict]:
    hinges = [_table(camera, g).mean(0) for g in vision.components(masks["hinge"]) if len(g) >= 5]
    frames = [_table(camera, g) for g in vision.components(masks["frame"])]
    out = []
    for group in vision.components(masks["door"] | masks["hinge"]):
        bar = group[masks["door"][group[:, 0], group[:, 1]]]
        if len(bar) < 20 or not hinges:
            continue
        pts = _table(camera, bar)
        hinge = min(hinges, key=lambda h: float(np.min(np.hypot(*(pts - h).T))))
        reach = np.hypot(*(pts - hinge).T)
        tip = pts[int(np.argmax(reach))]
        length = float(reach.max())
        door = (tip - hinge) / max(length, 1e-9)
        # the frame line that starts at this hinge (its first millimetres lie under the pin)
        touching = [f for f in frames if float(np.min(np.hypot(*(f - hinge).T))) <= 0.012]
        near = np.concatenate(touching) if touching else np.zeros((0, 2))
        closed = door
        if len(near) >= 3:
            far = near[int(np.argmax(np.hypot(*(near - hinge).T)))]
            closed = (far - hinge) / max(float(np.hypot(*(far - hinge))), 1e-9)
        swung = math.degrees(math.acos(max(-1.0, min(1.0, float(door @ closed)))))
        out.append({"hinge": (float(hinge[0]), float(hinge[1])), "length": length, "swung": swung,
                    "opens": 1.0 if closed[1] < 0 else -1.0,  # the turn that moves the free end to the front (+x)
                    "xy": (float(tip[0]), float(tip[1]))})
    return out


def _knobs(masks, camera) -> list[dict]:
    pointer = np.argwhere(masks["pointer"])
    pictogram = vision.components(masks["pictogram"])
    out = []
    for group in vision.components(masks["knob"] | masks["pointer"]):
        disc = group[masks["knob"][group[:, 0], group[:, 1]]]
        if len(disc) < 20:
            continue
        centre = _table(camera, disc).mean(0)
        tips = _table(camera, pointer) if len(pointer) else np.zeros((0, 2))
        tips = tips[np.hypot(*(tips - centre).T) <= 0.03] if len(tips) else tips
        if not len(tips):
            continue
        tip = tips[int(np.argmax(np.hypot(*(tips - centre).T)))]
        # the pointer's direction: its pixels' principal axis (a 2-pixel line is off-centre by half a pixel),
        # pointing towards its tip
        _, _, vt = np.linalg.svd(tips - tips.mean(0), full_matrices=False)
        way = vt[0] if (tip - centre) @ vt[0] >= 0 else -vt[0]
        angle = math.degrees(math.atan2(way[1], way[0]) - math.pi)
        angle = (angle + 180.0) % 360.0 - 180.0  # 0 = pointing to the rear (off)
        out.append({"xy": (float(centre[0]), float(centre[1])), "angle": angle,
                    "burner": _pictogram(pictogram, centre, camera)})
    return out


def _pictogram(groups, centre, camera) -> str | None:
    """The burner a knob's pictogram shows: the filled quarter of the nearest pictogram in front of it."""
    best = None
    for group in groups:
        xy = _table(camera, group).mean(0)
        d = float(np.hypot(*(xy - centre)))
        if xy[0] > centre[0] and d <= 0.06 and (best is None or d < best[0]):
            best = (d, group)
    if best is None:
        return None
    group = best[1]
    rows, cols = group[:, 0], group[:, 1]
    mid_r, mid_c = (rows.min() + rows.max()) / 2, (cols.min() + cols.max()) / 2
    counts = {(tb, lr): int(np.sum(((rows < mid_r) == (tb == "top")) & ((cols < mid_c) == (lr == "left"))))
              for tb in ("top", "bottom") for lr in ("left", "right")}
    tb, lr = max(sorted(counts), key=lambda k: counts[k])
    return f"{tb} {lr}"


def _lit(masks) -> bool:
    """A gold ring (a thin outline, not a filled square) shines around the light switch."""
    for group in vision.components(masks["on"]):
        rows, cols = group[:, 0], group[:, 1]
        if len(group) >= 40 and len(group) / ((rows.max() - rows.min() + 1) * (cols.max() - cols.min() + 1)) < 0.5:
            return True
    return False


def _blocks(rgb, heights, mask, camera, names) -> list[dict]:
    colours = sorted({vision.name_parts(n)[1] for n in names if vision.name_parts(n)[2] == "block"})
    out = []
    for group in vision.components(mask):
        if len(group) < 40:
            continue
        shape = vision.shape_of(group, camera)
        top = float(np.median(heights[group[:, 0], group[:, 1]])) / 1000.0
        colour = vision.colour_name(rgb[group[:, 0], group[:, 1]].mean(0), colours)
        out.append({"color": colour, "xy": (shape["x"], shape["y"]), "yaw": math.degrees(shape["yaw"]),
                    "edge": shape["edge"], "top": top})
    return out


def burner_names(points: list[tuple[float, float]]) -> dict[str, int]:
    """Four plates -> {"top left": index, ...}: the rear two are top, and left is the smaller column (y)."""
    if len(points) != 4:
        return {}
    order = sorted(range(4), key=lambda i: points[i][0])
    out = {}
    for tb, pair in (("top", order[:2]), ("bottom", order[2:])):
        left, right = sorted(pair, key=lambda i: points[i][1])
        out[f"{tb} left"], out[f"{tb} right"] = left, right
    return out
