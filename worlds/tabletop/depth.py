"""The camera's depth image: what a top-down RGB-D camera measures (DAHLIA Sec. III-D, "paired RGB-D observations").

The camera looks straight down from `CAMERA_HEIGHT` above the table, with the RGB
image's pixel grid (`render.image_size`). Each pixel holds the distance in
millimetres from the camera to the first surface below it: the table, the top of a
block or stack, a bowl's rim, a cloth or basket (hidden objects are not seen).
Encoded as a 16-bit greyscale PNG.
"""

from __future__ import annotations

from array import array

from . import frame
from .objects import footprints
from .png import encode_gray16_png
from .render import Canvas, image_size
from .stacking import top_height
from .world import World

CAMERA_HEIGHT = 1.0  # m above the table
CAMERA_PX_PER_M = 250  # the reporter camera's resolution: 4 mm per pixel


class DepthCanvas(Canvas):
    """The RGB canvas's scanline fill, writing one 16-bit depth value per pixel instead of a colour."""

    def __init__(self, width: int, height: int, depth_mm: int, px_per_m: float):
        self.width, self.height, self.px_per_m = width, height, px_per_m
        self.depth = array("H", [depth_mm]) * (width * height)

    def set(self, col: int, row: int, value) -> None:
        if 0 <= col < self.width and 0 <= row < self.height:
            self.depth[row * self.width + col] = value


def to_mm(height_above_table: float) -> int:
    return max(0, min(65535, int(round((CAMERA_HEIGHT - height_above_table) * 1000.0))))


def depth_png(world: World, px_per_m: float = CAMERA_PX_PER_M) -> bytes:
    """The depth image of the current scene: nearer surfaces drawn last, so the top of a stack wins."""
    width, height = image_size(px_per_m)
    canvas = DepthCanvas(width, height, to_mm(0.0), px_per_m)
    visible = [o for o in world.visible_objects() if o.kind != "zone"]  # zones are paint on the table
    for obj in sorted(visible, key=lambda o: (top_height(o, world.objects), o.oid)):
        value = to_mm(top_height(obj, world.objects))
        if obj.kind == "fixture":
            for piece in footprints(obj):  # the wall around the slots: its slots stay at table depth
                canvas.outline(piece, value, 1)
            continue
        for piece in footprints(obj):
            canvas.fill(piece, value)
    return encode_gray16_png(width, height, canvas.depth)


def camera_doc(px_per_m: float = CAMERA_PX_PER_M) -> str:
    """What comes with the images, as a camera driver states it: the pixel grid and the depth units."""
    width, height = image_size(px_per_m)
    return (f"top-down camera {CAMERA_HEIGHT:.3f} m above the table; each snapshot is an RGB image and a depth "
            f"image of {width}x{height} pixels; pixel column = (y + {-frame.Y_MIN}) * {px_per_m}, "
            f"row = (x - {frame.X_MIN}) * {px_per_m}; depth pixels are 16-bit millimetres from the camera")
