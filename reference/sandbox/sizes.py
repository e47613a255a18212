"""Sizes in bytes of what a plan's result carries: printed text, messages, the action log (docs/sandbox.md).

A size is counted in bytes of the ASCII-escaped JSON form (``json.dumps``), which is never smaller than the
UTF-8 form of the same text: an emoji is 12 bytes (``\\ud83d\\ude00``), an accented letter 6, a lone surrogate
(which UTF-8 cannot carry at all) 6. A cap in these bytes is therefore a cap of the result in either encoding,
where a cap in characters lets a plan's emoji grow the result twelvefold.
"""

from __future__ import annotations

import json


def text_bytes(text: str) -> int:
    """Bytes of ``text`` as a JSON string body (without its quotes), ASCII-escaped."""
    return len(json.dumps(text)) - 2


def json_bytes(value: object) -> int:
    """Bytes of a JSON-able value in its ASCII-escaped JSON form."""
    return len(json.dumps(value))


def cut(text: str, max_bytes: int, mark: str = "...") -> str:
    """The longest prefix of ``text`` that, with ``mark`` appended, fits ``max_bytes``; ``text`` itself if it fits."""
    if len(text) * 12 <= max_bytes or text_bytes(text) <= max_bytes:
        return text
    room = max(0, max_bytes - text_bytes(mark))
    low, high = 0, min(len(text), room)  # a character is at least one byte: no longer prefix can fit
    while low < high:  # the largest k with text_bytes(text[:k]) <= room (it grows with k)
        middle = (low + high + 1) // 2
        if text_bytes(text[:middle]) <= room:
            low = middle
        else:
            high = middle - 1
    return text[:low] + mark
