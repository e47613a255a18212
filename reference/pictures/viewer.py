"""The episode viewer: one self-contained HTML page that steps through a TTA* or DAHLIA run.

`episode_page(document, title, subtitle)` wraps a document built by `viewer_tta.tta_episode` or
`viewer_dahlia.dahlia_episode` in the page skeleton beside this module, with `viewer.css` and
`viewer.js` inlined. The page fetches nothing: its Content-Security-Policy allows no source but
its own inline code and data: images, so it works from a file on a machine without network.

Escaping: the document travels as JSON inside ``<script type="application/json">``, with every
``<``, ``>`` and ``&`` written as a JSON escape, so no text of a trace (an LLM's answer holding
``</script>``, say) can end the block; the script puts every text into the page with
``textContent``, never as HTML. The title and subtitle are escaped as HTML text.

The page is a function of the document alone: keys sorted, no clock, no randomness.
"""

from __future__ import annotations

import json
import re
from html import escape
from importlib import resources

from reference.pictures.viewer_paper import ALGORITHMS, EQUATIONS, SECTIONS


def _asset(name: str) -> str:
    return resources.files("reference.pictures").joinpath(name).read_text(encoding="utf-8")


def script_json(value) -> str:
    """``value`` as JSON that is safe inside a script element: no ``<``, ``>`` or ``&`` appears literally."""
    text = json.dumps(value, sort_keys=True, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    return text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e") \
        .replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")


def episode_page(document: dict, title: str, subtitle: str) -> str:
    """The HTML text of the viewer for ``document`` (the paper's listings are added to it here)."""
    data = {**document, "paper": {"algorithms": ALGORITHMS, "equations": EQUATIONS, "sections": SECTIONS}}
    fields = {"title": escape(title), "subtitle": escape(subtitle),
              "tree_heading": "Task tree" if document["kind"] == "tta" else "Episodes",
              "css": _asset("viewer.css"), "data": script_json(data), "js": _asset("viewer.js")}
    # One pass over the skeleton: a title that reads "{{data}}" stays text, it is not filled in again.
    return re.sub(r"(?:/\*)?\{\{(\w+)\}\}(?:\*/)?", lambda m: fields[m.group(1)], _asset("viewer.html"))
