"""Progress notes on stderr for long silent phases, shown only on a terminal.

On a terminal a person waits and wants to know why; in a log or a pipe, a failing command's
stderr must stay its single `lhref: error:` line, so the notes are left out there.
"""

from __future__ import annotations

import sys


def note(text: str) -> None:
    if sys.stderr.isatty():
        print(f"lhref: {text}", file=sys.stderr, flush=True)
