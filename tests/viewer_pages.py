"""The episode viewer's three pages of record, each built once per test module: the demo, a hard TTA* task
with six backtracks (base/hard/3) and a DAHLIA task whose first plan is rejected and replanned (A, seed 5).

Each page comes with what its command printed (``--json``) and its trace (``--trace``): the tests take
their expectations from those, not from the page.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
from dataclasses import dataclass
from pathlib import Path

from reference.cli import main

COMMANDS = {
    "demo": ["demo"],
    "hard": ["tta", "--split", "base", "--difficulty", "hard", "--task", "3"],
    "dahlia": ["dahlia", "--task", "A", "--seed", "5"],
}


@dataclass
class Page:
    html: Path
    summary: dict  # the command's --json output
    trace: dict | None  # its --trace (the demo has none)

    @property
    def url(self) -> str:
        return self.html.resolve().as_uri()

    def document(self) -> dict:
        """The episode document inside the page (to find a step by its title, never as the expected value)."""
        text = self.html.read_text(encoding="utf-8")
        return json.loads(re.search(r'<script type="application/json" id="episode">(.*?)</script>', text, re.S)[1])


def build(name: str, folder: Path) -> Page:
    html, trace = folder / f"{name}.html", folder / f"{name}.trace.json"
    argv = COMMANDS[name] + ["--json", "--html", str(html)] + ([] if name == "demo" else ["--trace", str(trace)])
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    return Page(html, json.loads(out.getvalue()), None if name == "demo" else json.loads(trace.read_text()))


def step_of(page: Page, predicate) -> int:
    """The 1-based number of the first step whose document entry satisfies ``predicate``."""
    return next(i for i, step in enumerate(page.document()["steps"], start=1) if predicate(step))
