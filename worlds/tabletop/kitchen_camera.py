"""The kitchen's reporter camera: top-down RGB and depth images, as on the tabletop (DAHLIA Sec. III-D).

No labels and no digits: what a camera above the counter shows. Each fixture is drawn
so its state can be seen, as it can on a real one:
- a slider (drawer, sliding door, slider cabinet, lever switch): its rail, a dark stop
  bar just behind the closed end (the cabinet it closes against) and its handle where
  it is now; a lever switch's handle is yellow when on;
- a door (microwave, hinge cabinet): a thin frame line where it lies when closed, the
  door as a thick bar from the hinge at its current angle, a black hinge pin;
- a burner knob: a dark disc with a white pointer (pointing to the rear when off) and,
  in front of it, a pictogram of the stove (a square outline with the quarter of the
  burner it lights filled), as stove panels print them;
- a button or a fan / light switch: a square, yellow when on; the light switch has a
  glowing ring around it while the light is on;
- a burner plate: a ring; the kettle: a dark disc; blocks: their colour, a held one a
  little lighter. The depth image gives the height of every surface (a held block at
  its lifted height).
The kitchen camera has twice the tabletop camera's resolution (2 mm a pixel): knob
pointers are small.
"""

from __future__ import annotations

import math

from . import frame
from .articulated import PLATE, PRISMATIC, REVOLUTE, TOGGLE
from .depth import DepthCanvas, to_mm
from .geometry import disc, square
from .kitchen import KitchenWorld
from .objects import footprints
from .png import encode_gray16_png, encode_png
from .render import OUTLINE, TABLE, Canvas, _shade, image_size

KITCHEN_PX_PER_M = 500
# Each part in one named (CSS) colour, so it can be told apart in the picture as a person tells a rail from a door
RAIL = (128, 128, 128)  # gray
STOP = (139, 69, 19)  # saddlebrown
HANDLE = (25, 25, 112)  # midnightblue
DOOR = (70, 130, 180)  # steelblue
FRAME = (205, 133, 63)  # peru
HINGE = (0, 0, 0)  # black
KNOB = (85, 107, 47)  # darkolivegreen
POINTER = (255, 255, 255)  # white
PICTOGRAM = (75, 0, 130)  # indigo
ON = (255, 215, 0)  # gold
OFF = (169, 169, 169)  # darkgray
RING = (139, 0, 0)  # darkred
KETTLE = (0, 128, 128)  # teal
HEIGHTS = {"rail": 0.005, "stop": 0.03, "handle": 0.03, "door": 0.25, "frame": 0.01, "knob": 0.025,
           "toggle": 0.01, "ring": 0.005, "kettle": 0.15}  # m above the table, for the depth image
STOP_BEHIND = 0.015  # m behind a slider's closed end
KNOB_RADIUS, POINTER_LENGTH = 0.012, 0.02
PICTOGRAM_SIDE, PICTOGRAM_AHEAD = 0.024, 0.035
BURNER_QUARTER = {"top left": (-1, -1), "top right": (-1, 1), "bottom left": (1, -1), "bottom right": (1, 1)}


class _Both:
    """Draw each shape once into the RGB canvas and the depth canvas."""

    def __init__(self, px_per_m: float):
        width, height = image_size(px_per_m)
        self.rgb = Canvas(width, height, TABLE, px_per_m)
        self.depth = DepthCanvas(width, height, to_mm(0.0), px_per_m)

    def fill(self, poly, colour, height: float) -> None:
        self.rgb.fill(poly, colour)
        self.depth.fill(poly, to_mm(height))

    def line(self, a, b, colour, width: int, height: float) -> None:
        self.rgb.line(a, b, colour, width)
        self.depth.line(a, b, to_mm(height), width)

    def outline(self, poly, colour, width: int, height: float) -> None:
        self.rgb.outline(poly, colour, width)
        self.depth.outline(poly, to_mm(height), width)


def kitchen_camera_pngs(kitchen: KitchenWorld, px_per_m: float = KITCHEN_PX_PER_M) -> tuple[bytes, bytes]:
    """(RGB PNG, 16-bit depth PNG) of the kitchen scene now."""
    pic = _Both(px_per_m)
    fixtures = list(kitchen.fixtures.values())
    for f in (f for f in fixtures if f.joint == PLATE):
        pic.outline(disc(f.x, f.y, 0.05), RING, 2, HEIGHTS["ring"])
    for f in (f for f in fixtures if f.joint == PRISMATIC):
        _slider(pic, f)
    for f in (f for f in fixtures if f.joint == TOGGLE):
        _toggle(pic, f)
    for f in (f for f in fixtures if f.joint == REVOLUTE and f.kind == "knob"):
        _knob(pic, f, kitchen)
    for f in (f for f in fixtures if f.joint == REVOLUTE and f.kind != "knob"):
        _door(pic, f)
    if kitchen.kettle is not None:
        pic.fill(disc(kitchen.kettle.x, kitchen.kettle.y, kitchen.kettle.size / 2), KETTLE, HEIGHTS["kettle"])
    held = kitchen.held[0] if kitchen.held else None
    for obj in kitchen.world.visible_objects():
        rgb = frame.COLORS.get(obj.color, (128, 128, 128))
        piece = footprints(obj)[0]
        top = kitchen.block_z(obj.oid) + obj.height / 2
        pic.fill(piece, _shade(rgb, 1.25) if obj.oid == held else rgb, top)
        pic.rgb.outline(piece, OUTLINE, 1)
    width, height = image_size(px_per_m)
    return encode_png(width, height, pic.rgb.pixels), encode_gray16_png(width, height, pic.depth.depth)


def _slider(pic: _Both, f) -> None:
    ux, uy = math.cos(f.axis), math.sin(f.axis)
    at = lambda q: (f.x + q * ux, f.y + q * uy)  # noqa: E731 - a point on the rail
    pic.line(at(f.lower), at(f.upper), RAIL, 3, HEIGHTS["rail"])
    sx, sy = at(f.lower - STOP_BEHIND)
    pic.line((sx - 0.02 * uy, sy + 0.02 * ux), (sx + 0.02 * uy, sy - 0.02 * ux), STOP, 3, HEIGHTS["stop"])
    hx, hy = f.handle()
    pic.fill(square(hx, hy, 0.02, f.axis), ON if f.is_on() else HANDLE, HEIGHTS["handle"])


def _toggle(pic: _Both, f) -> None:
    if f.kind == "light switch" and f.is_on():
        pic.outline(disc(f.x, f.y, 0.03), ON, 3, HEIGHTS["toggle"])
    pic.fill(square(f.x, f.y, 0.025, 0.0), ON if f.on else OFF, HEIGHTS["toggle"])
    pic.rgb.outline(square(f.x, f.y, 0.025, 0.0), OUTLINE, 1)


def _knob(pic: _Both, f, kitchen: KitchenWorld) -> None:
    pic.fill(disc(f.x, f.y, KNOB_RADIUS), KNOB, HEIGHTS["knob"])
    angle = f.axis + f.q
    tip = (f.x + POINTER_LENGTH * math.cos(angle), f.y + POINTER_LENGTH * math.sin(angle))
    pic.line((f.x, f.y), tip, POINTER, 2, HEIGHTS["knob"])
    burner = f.label.removesuffix(" burner")
    if burner in BURNER_QUARTER:  # the stove pictogram in front of the knob
        cx, cy = f.x + PICTOGRAM_AHEAD, f.y
        half = PICTOGRAM_SIDE / 2
        pic.rgb.outline(square(cx, cy, PICTOGRAM_SIDE, 0.0), PICTOGRAM, 1)
        qx, qy = BURNER_QUARTER[burner]
        pic.rgb.fill(square(cx + qx * half / 2, cy + qy * half / 2, half, 0.0), PICTOGRAM)


def _door(pic: _Both, f) -> None:
    closed = (f.x + f.arm * math.cos(f.axis), f.y + f.arm * math.sin(f.axis))
    pic.line((f.x, f.y), closed, FRAME, 1, HEIGHTS["frame"])
    pic.line((f.x, f.y), f.handle(), DOOR, 4, HEIGHTS["door"])
    pic.fill(disc(f.x, f.y, 0.007), HINGE, HEIGHTS["door"])
