"""A minimal PNG writer (RGB, 8 bits, no interlace) using only zlib and struct."""

from __future__ import annotations

import struct
import zlib


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode_png(width: int, height: int, rgb: bytes | bytearray) -> bytes:
    """Encode `rgb` (height rows of width*3 bytes, top row first) as PNG bytes."""
    if len(rgb) != width * height * 3:
        raise ValueError("pixel buffer does not match the image size")
    stride = width * 3
    raw = b"".join(b"\x00" + bytes(rgb[r * stride:(r + 1) * stride]) for r in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(raw, 9))
            + _chunk(b"IEND", b""))


def decode_png_size(data: bytes) -> tuple[int, int]:
    """Width and height from a PNG's IHDR chunk (for tests and tools)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        raise ValueError("not a PNG")
    return struct.unpack(">II", data[16:24])


def encode_gray16_png(width: int, height: int, values) -> bytes:
    """Encode `values` (height rows of width unsigned 16-bit samples, top row first) as a greyscale PNG."""
    if len(values) != width * height:
        raise ValueError("sample buffer does not match the image size")
    rows = []
    for r in range(height):
        row = values[r * width:(r + 1) * width]
        rows.append(b"\x00" + struct.pack(f">{width}H", *row))
    header = struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(b"".join(rows), 9))
            + _chunk(b"IEND", b""))
