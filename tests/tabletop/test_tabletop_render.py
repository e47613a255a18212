"""The top-down PNG: a valid file, LoHoRavens colours where objects lie, stack levels and occlusion visible."""

from __future__ import annotations

import struct
import zlib

from worlds.tabletop import frame
from worlds.tabletop.png import decode_png_size, encode_png
from worlds.tabletop.render import OUTLINE, PX_PER_M, TABLE, render_png

from .helpers import covered_world, small_world


def decode(data: bytes) -> tuple[int, int, list[bytes]]:
    """Decode our own RGB PNGs (filter type 0) into rows."""
    width, height = decode_png_size(data)
    pos, idat = 8, b""
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        assert zlib.crc32(kind + body) & 0xFFFFFFFF == struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        if kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * 3 + 1
    rows = [raw[r * stride + 1:(r + 1) * stride] for r in range(height)]
    assert all(raw[r * stride] == 0 for r in range(height))
    return width, height, rows


def pixel(rows, x: float, y: float) -> tuple[int, int, int]:
    col, row = int((y - frame.Y_MIN) * PX_PER_M), int((x - frame.X_MIN) * PX_PER_M)
    return tuple(rows[row][col * 3:col * 3 + 3])


def test_png_writer_roundtrip():
    data = encode_png(2, 1, bytes([255, 0, 0, 0, 0, 255]))
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    assert decode(data) == (2, 1, [bytes([255, 0, 0, 0, 0, 255])])


def test_render_shows_colours_where_objects_are():
    world, _ = small_world()
    width, height, rows = decode(render_png(world))
    assert (width, height) == (800, 400)
    assert pixel(rows, 0.4, -0.3) == frame.COLORS["blue"]  # small blue block
    assert pixel(rows, 0.6, 0.03) == frame.COLORS["blue"]  # inside the blue bowl
    assert pixel(rows, 0.45, 0.1) == TABLE


def test_stack_levels_are_visible():
    world, api = small_world(3)
    api.put_first_on_second("small blue block with obj_id 3", "small red block with obj_id 2")
    red = world.objects[2]
    _, _, rows = decode(render_png(world))
    around = [pixel(rows, red.x + dx / PX_PER_M, red.y + dy / PX_PER_M) for dx in range(-6, 7) for dy in range(-6, 7)]
    assert OUTLINE in around  # the level digit
    assert frame.COLORS["blue"] not in around  # level 1 is drawn darker than level 0


def test_hidden_objects_are_not_drawn():
    world, _ = covered_world()
    _, _, rows = decode(render_png(world))
    assert frame.COLORS["red"] not in {pixel(rows, 0.4 + dx / PX_PER_M, -0.2 + dy / PX_PER_M)
                                       for dx in range(-10, 11) for dy in range(-10, 11)}
