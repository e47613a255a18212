"""What the scripted reporter makes of the camera's pictures: objects found in pixels, as a VLM would.

The reporter request carries, per snapshot, an RGB image and a depth image (16-bit
millimetres from the camera) and one text line describing the camera's pixel grid.
From these alone (no world, no checker, no exact pose) this module finds:

- raised things in the depth image: connected pixels of about one height, split where
  their colours differ; squares are blocks (or a cloth / basket when larger), discs are
  bowls (or a ball when small), thin shapes are fixtures; a blob several blocks large is
  several touching blocks (split by k-means, so their centres are approximate);
- flat coloured paint: zones;
- a block's stack level from its height over its own edge: the blocks beneath a stack's
  top cannot be seen, so they are inferred (``inferred``), with names perception lists
  but the camera does not show;
- colour names by the nearest of the stub's own idea of each colour word (not the
  renderer's palette), among the colours the names mention: colours the render makes
  alike (red / pink, orange / yellow, shaded stacks) are confused.

Positions come from pixel centroids, so they are off by up to a pixel (4 mm here).
"""

from __future__ import annotations

import base64
import re
import struct
import zlib
from dataclasses import dataclass, field

import numpy as np

# The stub's own idea of what each colour word looks like: common named colours (CSS) of each family,
# not the renderer's palette.
COLOUR_WORDS = {
    "blue": ((65, 105, 225), (70, 130, 180), (100, 149, 237)),
    "red": ((220, 20, 60), (255, 99, 71), (205, 92, 92)),
    "green": ((34, 139, 34), (60, 179, 113), (154, 205, 50)),
    "orange": ((255, 140, 0), (255, 165, 0), (255, 127, 80)),
    "yellow": ((255, 215, 0), (240, 230, 140), (255, 255, 0)),
    "purple": ((128, 0, 128), (147, 112, 219), (218, 112, 214), (221, 160, 221)),
    "pink": ((255, 105, 180), (255, 182, 193), (219, 112, 147)),
    "cyan": ((0, 206, 209), (95, 158, 160), (102, 205, 170)),
    "brown": ((139, 69, 19), (160, 82, 45), (188, 143, 143)),
    "gray": ((128, 128, 128), (169, 169, 169), (192, 192, 192)),
    "white": ((245, 245, 245),),
}
PRIOR_EDGE = 0.04  # m: what the stub expects a small tabletop block to measure before it looks
RAISED_MM = 3  # a surface this far above the table is an object, not paint
DARK = 55  # outline pixels: too dark to carry an object's colour
PAINT = 80  # a flat pixel this far (sum of channel differences) from the table's colour is paint, not shadow
# Shape rules, from the images' own geometry and checked on the seen tasks' scenes only (A-J, seeds 0-2,
# before and after the oracle; docs/llm-stub.md, tabletop card, "What the perception was calibrated on"):
DISC_SPAN = 0.6  # a disc's farthest pixel is 0.56 sqrt(area) from its centre, a square's 0.71 (A-J: <= 0.57 / >= 0.60)
SEVERAL_SPAN = (0.5 ** 0.5 + 1.25 ** 0.5 / 2 ** 0.5) / 2  # midway between one square (0.71) and two side by side (0.79)
SEVERAL_EDGE = (1.5 + 2.0) / 2  # in small-block edges: midway between a big block (1.5 on A-J) and 2 x 2 small ones
SOLID_FILL = 0.4  # any square or disc fills >= half its bounding box (A-J: >= 0.49); below this: a fixture's wall


# ---- PNG decoding (the image parts of the request) ------------------------------------------------------


def png_from_data_url(url: str) -> bytes:
    head, _, data = url.partition(",")
    if not head.startswith("data:image/png;base64"):
        raise ValueError("not a PNG data URL")
    return base64.b64decode(data)


def decode_png(data: bytes) -> np.ndarray:
    """RGB 8-bit -> (h, w, 3) uint8; greyscale 16-bit -> (h, w) uint16. Non-interlaced, all five filters."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", chunk)
        elif kind == b"IDAT":
            idat.append(chunk)
        pos += 12 + length
    if header is None:
        raise ValueError("PNG without IHDR")
    width, height, depth, colour, _, _, interlace = header
    channels = {2: 3, 0: 1}.get(colour)
    if channels is None or depth not in (8, 16) or interlace:
        raise ValueError("unsupported PNG layout")
    bpp = channels * depth // 8
    stride = width * bpp
    raw = zlib.decompress(b"".join(idat))
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for r in range(height):
        kind, line = raw[r * (stride + 1)], np.frombuffer(raw, np.uint8, stride, r * (stride + 1) + 1).astype(np.int32)
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 255
        else:
            cur = np.zeros(stride, dtype=np.int32)
            for i in range(stride):
                a = cur[i - bpp] if i >= bpp else 0
                b, c = prev[i], (prev[i - bpp] if i >= bpp else 0)
                if kind == 1:
                    pred = a
                elif kind == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[i] = (line[i] + pred) & 255
        out[r] = cur
        prev = cur
    if depth == 16:
        return out.view(">u2").reshape(height, width).astype(np.uint16)
    return out.reshape(height, width, channels)


# ---- the camera line of the observation text -----------------------------------------------------------


@dataclass(frozen=True)
class Camera:
    px_per_m: float
    x_min: float
    y_min: float
    height_mm: float

    def to_table(self, row: float, col: float) -> tuple[float, float]:
        return self.x_min + (row + 0.5) / self.px_per_m, self.y_min + (col + 0.5) / self.px_per_m


def read_camera(text: str) -> Camera | None:
    match = re.search(r"camera ([\d.]+) m above the table.*?column = \(y \+ ([\d.]+)\) \* ([\d.]+), "
                      r"row = \(x - ([\d.]+)\) \* ([\d.]+)", text)
    if not match:
        return None
    height, y_off, ppm, x_min, _ = (float(g) for g in match.groups())
    return Camera(ppm, x_min, -y_off, height * 1000.0)


# ---- perception --------------------------------------------------------------------------------------------


@dataclass
class Snapshot:
    """One perceived snapshot: object records (the reporter's working view) and the height map it came from."""

    records: list[dict]
    heights: np.ndarray  # mm above the table per pixel
    camera: Camera
    edge: float = 0.0  # the typical small block edge it measured (m), 0 when it saw no block
    names: list[str] = field(default_factory=list)


def name_parts(name: str) -> tuple[str, str, str]:
    """'small red block with obj_id 3' -> ('small', 'red', 'block'); 'red zone with obj_id 1' -> ('', 'red', 'zone')."""
    words = name.split(" with obj_id")[0].split()
    size = words[0] if words and words[0] in ("small", "big") else ""
    rest = words[1:] if size else words
    kind = "fixture" if rest[-2:] == ["L-shaped", "fixture"] else (rest[-1] if rest else "")
    return size, (rest[0] if rest else ""), kind


def colour_name(rgb, allowed: list[str]) -> str:
    """The nearest colour word, compared by chromaticity (so a shaded block keeps its hue) and lightness."""
    options = allowed or list(COLOUR_WORDS)
    r, g, b = (float(v) + 1.0 for v in rgb)
    total = r + g + b
    best, best_d = options[0], None
    for word in options:
        for proto in COLOUR_WORDS.get(word, ((128, 128, 128),)):
            pr, pg, pb = (float(v) + 1.0 for v in proto)
            pt = pr + pg + pb
            d = (r / total - pr / pt) ** 2 + (g / total - pg / pt) ** 2 + (b / total - pb / pt) ** 2
            d += 0.02 * ((total - pt) / 765.0) ** 2
            if best_d is None or d < best_d:
                best, best_d = word, d
    return best


def colour_names(pixels: np.ndarray, allowed: list[str]) -> list[str]:
    """`colour_name` for many pixels at once ((n, 3) array)."""
    options = allowed or list(COLOUR_WORDS)
    words, protos = [], []
    for word in options:
        for proto in COLOUR_WORDS.get(word, ((128, 128, 128),)):
            words.append(word)
            protos.append(proto)
    p = np.array(protos, dtype=float) + 1.0
    q = pixels.reshape(-1, 3).astype(float) + 1.0
    pt, qt = p.sum(1), q.sum(1)
    d = (((q / qt[:, None])[:, None, :] - (p / pt[:, None])[None]) ** 2).sum(2)
    d += 0.02 * ((qt[:, None] - pt[None]) / 765.0) ** 2
    best = np.argmin(d, axis=1)
    return [words[i] for i in best]


def components(mask: np.ndarray, values: np.ndarray | None = None, tolerance: float = 0) -> list[np.ndarray]:
    """4-connected pixel groups of ``mask`` (neighbours within ``tolerance`` in ``values``); each an (n, 2) array."""
    seen = np.zeros(mask.shape, dtype=bool)
    height, width = mask.shape
    groups = []
    for r0, c0 in zip(*np.nonzero(mask)):
        if seen[r0, c0]:
            continue
        seen[r0, c0] = True
        stack, pixels = [(r0, c0)], []
        while stack:
            r, c = stack.pop()
            pixels.append((r, c))
            for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
                if 0 <= rr < height and 0 <= cc < width and mask[rr, cc] and not seen[rr, cc]:
                    if values is None or abs(int(values[rr, cc]) - int(values[r, c])) <= tolerance:
                        seen[rr, cc] = True
                        stack.append((rr, cc))
        groups.append(np.array(pixels))
    return groups


def kmeans(points: np.ndarray, k: int) -> list[np.ndarray]:
    """Split pixel coordinates into k groups (farthest-point start, 8 rounds): touching blocks, roughly."""
    centres = [points[0].astype(float)]
    for _ in range(1, k):
        d = np.min([((points - c) ** 2).sum(1) for c in centres], axis=0)
        centres.append(points[int(np.argmax(d))].astype(float))
    centres = np.array(centres)
    for _ in range(8):
        labels = np.argmin(((points[:, None, :] - centres[None]) ** 2).sum(2), axis=1)
        centres = np.array([points[labels == i].mean(0) if np.any(labels == i) else centres[i] for i in range(k)])
    labels = np.argmin(((points[:, None, :] - centres[None]) ** 2).sum(2), axis=1)
    return [points[labels == i] for i in range(k) if np.any(labels == i)]


def shape_of(pixels: np.ndarray, camera: Camera) -> dict:
    rows, cols = pixels[:, 0].astype(float), pixels[:, 1].astype(float)
    cr, cc = rows.mean(), cols.mean()
    area = float(len(pixels))
    far = np.hypot(rows - cr, cols - cc)
    i = int(np.argmax(far))
    span = far[i] / max(1.0, area ** 0.5)  # a square's corner: 0.71; a disc's rim: 0.56
    x, y = camera.to_table(cr, cc)
    corner = np.arctan2(cols[i] - cc, rows[i] - cr)  # table angle of the farthest pixel (x along rows, y along cols)
    yaw = float((corner - np.pi / 4) % (np.pi / 2))
    yaw = yaw - np.pi / 2 if yaw > np.pi / 4 else yaw
    bbox = (rows.max() - rows.min() + 1) * (cols.max() - cols.min() + 1)
    return {"x": x, "y": y, "area": area, "span": span, "yaw": yaw, "fill": area / bbox,
            "edge": area ** 0.5 / camera.px_per_m, "extent": float(far[i]) / camera.px_per_m}


def perceive(rgb: np.ndarray, depth: np.ndarray, camera: Camera, names: list[str],
             earlier: Snapshot | None = None) -> Snapshot:
    """Object records from one RGB-D snapshot and the names perception lists (see the module docstring).
    With an ``earlier`` snapshot, an object that has not moved keeps the name it had there."""
    heights = np.clip(camera.height_mm - depth.astype(np.int64), 0, None)
    parts = {n: name_parts(n) for n in names}
    colours_of = lambda kinds: sorted({p[1] for p in parts.values() if p[2] in kinds})  # noqa: E731
    bright = rgb.astype(int).sum(2) / 3
    packed = (rgb[..., 0].astype(np.int64) << 16) | (rgb[..., 1].astype(np.int64) << 8) | rgb[..., 2]
    values, counts = np.unique(packed, return_counts=True)
    table = int(values[int(np.argmax(counts))])  # the commonest colour is the table
    raised = heights >= RAISED_MM
    blobs = []
    sliver = 0.3 * (0.04 * camera.px_per_m) ** 2  # less than a third of a small block: an edge peeking out
    for group in components(raised, heights, 4):
        if len(group) < sliver:
            continue
        shape = shape_of(group, camera)
        h = float(np.median(heights[group[:, 0], group[:, 1]]))
        lit = group[bright[group[:, 0], group[:, 1]] >= DARK]
        bare = packed[lit[:, 0], lit[:, 1]] == table if len(lit) else np.zeros(0, dtype=bool)
        textured = len(lit) > 0 and bare.mean() > 0.25  # a cover's weave shows the table through it
        blobs.append((group, lit[~bare] if len(lit) else lit, shape, h, textured))
    # a typical block edge: the smallest square-looking blob that stands about its own edge tall
    squares = sorted(s["edge"] for _, _, s, h, t in blobs if not t and s["span"] >= DISC_SPAN and s["fill"] > 0.45
                     and 0.6 < (h / 1000.0) / s["edge"] < 1.6)
    squares = [e for e in squares if 0.6 * PRIOR_EDGE <= e <= 1.7 * PRIOR_EDGE]  # one block, small or big
    edge = squares[(len(squares) - 1) // 4] if squares else 0.0  # the smaller blocks' edge (a lower quartile)
    records: list[dict] = []
    for group, lit, shape, h, textured in blobs:
        if textured:
            kind = "basket" if shape["edge"] > 2.6 * (edge or 0.04) else "cloth"
            level = 1 if kind == "cloth" else 0  # a cloth standing this tall lies on something
            records.append(_record(kind, colour_name(_mean(rgb, lit), colours_of((kind,))), shape, h / 1000.0, level))
            continue
        records += _objects_of_blob(group, lit, shape, h, rgb, camera, edge, colours_of)
    zone_counts: dict[str, int] = {}
    for size, colour, kind in parts.values():
        if kind == "zone":
            zone_counts[colour] = zone_counts.get(colour, 0) + 1
    records += _zones(rgb, heights, bright, packed, table, camera, colours_of(("zone",)), zone_counts,
                      ((edge or 0.04) * camera.px_per_m) ** 2)
    _name(records, parts, earlier.records if earlier is not None else [], 1.5 / camera.px_per_m)
    return Snapshot(records, heights, camera, edge, list(names))


def _objects_of_blob(group, lit, shape, h, rgb, camera, edge, colours_of) -> list[dict]:
    height = h / 1000.0
    if shape["fill"] < SOLID_FILL:
        return [_record("fixture", colour_name(_mean(rgb, lit), colours_of(("fixture",))), shape, height, 0)]
    round_ = shape["span"] < DISC_SPAN or height < 0.6 * shape["edge"]  # a disc, or a wide low rim (a bowl)
    if round_:
        diameter = shape["edge"] * 2 / np.pi ** 0.5
        kind = "ball" if height >= diameter / 2 else "bowl"  # a sphere stands as tall as it is wide, a bowl is low
        return [_record(kind, colour_name(_mean(rgb, lit), colours_of((kind,))), shape, height, 0)]
    # blocks: split by colour first, then a blob of several blocks' area into that many blocks
    out = []
    block_colours = colours_of(("block",))
    lit = lit if len(lit) else group
    labels = colour_names(rgb[lit[:, 0], lit[:, 1]], block_colours)
    counts = {c: labels.count(c) for c in set(labels)}
    unit = (edge * camera.px_per_m) ** 2 if edge else shape["area"]
    # a colour covering half a block's area is a block of its own (touching blocks are seen whole)
    kept = sorted(c for c, n in counts.items() if n >= 0.5 * unit) or sorted(counts, key=lambda c: -counts[c])[:1]
    for colour in kept:
        pixels = lit[np.array([lab == colour for lab in labels])] if len(kept) > 1 else group
        piece_all = shape_of(pixels, camera)
        several = edge and (piece_all["edge"] > SEVERAL_EDGE * edge or piece_all["span"] > SEVERAL_SPAN)
        n = max(1, int(round(len(pixels) / unit))) if several else 1
        for piece in (kmeans(pixels, n) if n > 1 else [pixels]):
            piece_shape = shape_of(piece, camera)
            size = edge if n > 1 or len(kept) > 1 else piece_shape["edge"]
            level = max(0, int(round(height / max(size, 1e-3))) - 1)
            out.append(_record("block", colour, {**piece_shape, "edge": size}, height, level))
    return out


def _mean(rgb, pixels):
    if not len(pixels):
        return (128, 128, 128)
    return tuple(rgb[pixels[:, 0], pixels[:, 1]].mean(0))


def _record(kind: str, colour: str, shape: dict, top: float, level: int) -> dict:
    size = shape["edge"] * (2 / np.pi ** 0.5 if kind in ("bowl", "ball") else 1.0)
    return {"kind": kind, "color": colour, "size": round(float(shape["edge"]), 4),
            "position": [round(float(shape["x"]), 4), round(float(shape["y"]), 4),
                         round(max(0.0, top - float(shape["edge"]) / 2), 4)],
            "yaw": round(float(shape["yaw"]), 4), "extent": round(shape.get("extent", 0.0), 4), "level": level, "rests_on": [], "top": round(top, 4),
            "inferred": False, "name": "", "size_name": "", "diameter": round(float(size), 4)}


def _zones(rgb, heights, bright, packed, table, camera, colours: list[str], zone_counts: dict[str, int],
           min_area: float = 0.0) -> list[dict]:
    if not colours:
        return []
    t = ((table >> 16) & 255, (table >> 8) & 255, table & 255)
    off = sum(np.abs(rgb[..., i].astype(int) - t[i]) for i in range(3))
    paint = (heights == 0) & (bright >= DARK) & (off > PAINT)
    # every paint colour present, named once (a few distinct RGB values: the hatch and its outline)
    values = np.unique(packed[paint])
    rgbs = np.stack([(values >> 16) & 255, (values >> 8) & 255, values & 255], axis=1)
    names = dict(zip((int(v) for v in values), colour_names(rgbs, colours))) if len(values) else {}
    out = []
    for colour in colours:
        wanted = np.isin(packed, [v for v, c in names.items() if c == colour]) & paint
        pixels = np.argwhere(wanted)
        count = max(1, zone_counts.get(colour, 1))
        if len(pixels) < 0.15 * (min_area or len(pixels)) or len(pixels) < 20:
            continue
        # as many zones of this colour as perception names: split the paint among them
        for group in (kmeans(pixels, count) if count > 1 else [pixels]):
            rows, cols = group[:, 0], group[:, 1]
            shape = shape_of(group, camera)
            cr, cc = (rows.max() + rows.min()) / 2, (cols.max() + cols.min()) / 2
            x, y = camera.to_table(cr, cc)
            side = (len(group) ** 0.5) / camera.px_per_m
            rec = _record("zone", colour, {**shape, "x": x, "y": y, "edge": side}, 0.0, 0)
            rec["position"][2] = 0.0
            out.append(rec)
    return out


def _name(records: list[dict], parts: dict[str, tuple[str, str, str]], earlier: list[dict] = (),
          still: float = 0.0) -> None:
    """Give each record a name perception lists: same kind, colour and size first, then looser matches; the
    blocks a stack hides are added beneath its top with the names no record took."""
    blocks = [r for r in records if r["kind"] == "block"]
    sizes = sorted({p[0] for p in parts.values() if p[2] == "block" and p[0]})
    if len(sizes) == 2 and blocks:
        edges = sorted(r["size"] for r in blocks)
        cut = (edges[0] + edges[-1]) / 2 if edges[-1] > 1.25 * edges[0] else edges[0] * 1.25
        for r in blocks:
            r["size_name"] = "big" if r["size"] > cut else "small"
    elif sizes:
        for r in blocks:
            r["size_name"] = sizes[0]
    free = sorted(parts, key=_id)
    for old in earlier:  # what stayed put keeps its name
        if old["inferred"] or old["name"] not in free:
            continue
        for r in records:
            if (not r["name"] and r["kind"] == old["kind"] and r["color"] == old["color"] and r["level"] == old["level"]
                    and abs(r["position"][0] - old["position"][0]) <= still
                    and abs(r["position"][1] - old["position"][1]) <= still):
                r["name"] = old["name"]
                free.remove(old["name"])
                break
    for strict in (3, 2, 1):
        for r in sorted(records, key=lambda r: (r["kind"], r["position"][0], r["position"][1])):
            if r["name"]:
                continue
            for n in free:
                size, colour, kind = parts[n]
                ok = kind == r["kind"] and (strict < 2 or size == r["size_name"]) and (strict < 3 or colour == r["color"])
                if ok:
                    r["name"] = n
                    free.remove(n)
                    break
    for r in [r for r in records if not r["name"]]:
        records.remove(r)  # more blobs than names: a split went wrong; the reporter drops what it cannot name
    for top in sorted((r for r in records if r["kind"] == "block" and r["level"] > 0), key=lambda r: -r["level"]):
        below = top
        for level in range(top["level"] - 1, -1, -1):
            hidden = sorted((n for n in free if parts[n][2] == "block" and parts[n][0] in ("", top["size_name"])),
                            key=lambda n: parts[n][1] != top["color"])  # a guess: stacks tend to be one colour
            if not hidden:
                break
            n = hidden[0]
            free.remove(n)
            size, colour, _ = parts[n]
            rec = dict(top, name=n, color=colour, level=level, inferred=True, rests_on=[],
                       position=[top["position"][0], top["position"][1], round(top["size"] * (level + 0.5), 4)])
            below["rests_on"] = [n]
            records.append(rec)
            below = rec


def _id(name: str) -> int:
    match = re.search(r"obj_id (\d+)$", name)
    return int(match.group(1)) if match else 0
