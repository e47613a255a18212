"""Tiny charts as PNG bytes (pure standard library): bars for Fig. 3, lines for the scaling study."""

from __future__ import annotations

import struct
import zlib

WIDTH, HEIGHT, MARGIN = 360, 220, 20
COLOURS = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189), (140, 86, 75)]


def encode_png(width: int, height: int, rgb: bytearray) -> bytes:
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + bytes(rgb[y * width * 3:(y + 1) * width * 3]) for y in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def _canvas() -> bytearray:
    pixels = bytearray([255] * WIDTH * HEIGHT * 3)
    for x in range(MARGIN, WIDTH - MARGIN):
        _set(pixels, x, HEIGHT - MARGIN, (0, 0, 0))
    for y in range(MARGIN, HEIGHT - MARGIN + 1):
        _set(pixels, MARGIN, y, (0, 0, 0))
    return pixels


def _set(pixels: bytearray, x: int, y: int, colour) -> None:
    if 0 <= x < WIDTH and 0 <= y < HEIGHT:
        pixels[(y * WIDTH + x) * 3:(y * WIDTH + x) * 3 + 3] = bytes(colour)


def bar_chart(values: list[tuple[str, float]]) -> bytes:
    """One bar per value (0 at the axis, the largest at the top), coloured in order."""
    pixels, top = _canvas(), max([abs(v) for _, v in values] + [1e-9])
    slot = (WIDTH - 2 * MARGIN) // max(len(values), 1)
    for i, (_, value) in enumerate(values):
        h = int(abs(value) / top * (HEIGHT - 2 * MARGIN - 10))
        for x in range(MARGIN + i * slot + 6, MARGIN + (i + 1) * slot - 6):
            for y in range(HEIGHT - MARGIN - h, HEIGHT - MARGIN):
                _set(pixels, x, y, COLOURS[i % len(COLOURS)])
    return encode_png(WIDTH, HEIGHT, pixels)


def line_chart(series: list[tuple[str, list[float]]]) -> bytes:
    """One polyline per series over evenly spaced x positions, scaled to the largest y."""
    pixels = _canvas()
    top = max([v for _, ys in series for v in ys] + [1e-9])
    for i, (_, ys) in enumerate(series):
        points = [(MARGIN + int(j * (WIDTH - 2 * MARGIN) / max(len(ys) - 1, 1)),
                   HEIGHT - MARGIN - int(y / top * (HEIGHT - 2 * MARGIN - 10))) for j, y in enumerate(ys)]
        for (x0, y0), (x1, y1) in zip(points, points[1:]):
            steps = max(abs(x1 - x0), abs(y1 - y0), 1)
            for s in range(steps + 1):
                _set(pixels, x0 + (x1 - x0) * s // steps, y0 + (y1 - y0) * s // steps, COLOURS[i % len(COLOURS)])
    return encode_png(WIDTH, HEIGHT, pixels)
