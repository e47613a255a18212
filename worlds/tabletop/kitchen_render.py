"""A top-down PNG of a kitchen scene: the tabletop's canvas with the blocks, fixtures and kettle.

Same frame and scale as `render.render_png` (image top = table rear). Sliders are
drawn as their rail with the handle where it is now; doors as a thick bar from the
hinge at their current angle; knobs as a disc with a pointer; switches and buttons
as a square, yellow when on; burners as rings; the kettle as a dark disc. A held
block is drawn lighter with its lift height in centimetres.
"""

from __future__ import annotations

import math

from . import frame
from .articulated import PRISMATIC, REVOLUTE, TOGGLE
from .geometry import disc, square
from .kitchen import KitchenWorld
from .objects import footprints
from .png import encode_png
from .render import OUTLINE, TABLE, Canvas, PX_PER_M, _shade

RAIL = (120, 110, 95)
HANDLE = (60, 60, 70)
DOOR = (90, 120, 150)
ON = (250, 210, 40)
OFF = (150, 150, 150)


def render_kitchen_png(kitchen: KitchenWorld) -> bytes:
    width = int(round((frame.Y_MAX - frame.Y_MIN) * PX_PER_M))
    height = int(round((frame.X_MAX - frame.X_MIN) * PX_PER_M))
    canvas = Canvas(width, height, TABLE)
    for f in kitchen.fixtures.values():
        hx, hy = f.handle()
        if f.joint == PRISMATIC:
            ux, uy = math.cos(f.axis), math.sin(f.axis)
            canvas.line((f.x + f.lower * ux, f.y + f.lower * uy), (f.x + f.upper * ux, f.y + f.upper * uy), RAIL, 3)
            canvas.fill(square(hx, hy, 0.02, f.axis), ON if f.is_on() else HANDLE)
        elif f.joint == REVOLUTE and f.kind == "knob":
            canvas.fill(disc(f.x, f.y, 0.012), HANDLE)
            canvas.line((f.x, f.y), (hx, hy), ON, 2)
        elif f.joint == REVOLUTE:
            canvas.line((f.x, f.y), (hx, hy), DOOR, 5)
        elif f.joint == TOGGLE:
            canvas.fill(square(f.x, f.y, 0.025, 0.0), ON if f.on else OFF)
            canvas.outline(square(f.x, f.y, 0.025, 0.0), OUTLINE, 1)
        else:  # a burner plate
            canvas.outline(disc(f.x, f.y, 0.05), _shade(RAIL, 0.8), 2)
    if kitchen.kettle is not None:
        canvas.fill(disc(kitchen.kettle.x, kitchen.kettle.y, kitchen.kettle.size / 2), _shade(HANDLE, 0.8))
    held = kitchen.held[0] if kitchen.held else None
    for obj in kitchen.world.visible_objects():
        rgb = frame.COLORS.get(obj.color, (128, 128, 128))
        canvas.fill(footprints(obj)[0], _shade(rgb, 1.25) if obj.oid == held else rgb)
        canvas.outline(footprints(obj)[0], OUTLINE, 1)
        if obj.oid == held:
            canvas.digit_text(str(int(round(kitchen.held[1] * 100))), obj.x, obj.y, OUTLINE)
    return encode_png(width, height, canvas.pixels)
