"""The frameworks DAHLIA Sec. IV compares (Tables III/IV) and the loop's episode cap.

Apart from `reference.dahlia`, which runs them, so that a command line can list them without importing
the loop and its sandbox.
"""

from __future__ import annotations

from dataclasses import dataclass

# Sec. III-D iterates "until the reporter confirms task completion"; we cap it (docs/spec-notes.md, "DAHLIA loop").
MAX_EPISODES = 5


@dataclass(frozen=True)
class Variant:
    """One framework of DAHLIA Sec. IV (Tables III/IV).

    ``closed_loop``: reporter feedback between episodes (Sec. III-D); ``ordered``:
    the curriculum in its order (Sec. III-B.4), otherwise as many examples drawn at
    random from the wider pool, in random order; ``cot``: chain-of-thought cues kept
    (the examples' reasoning comments and the Requirements' curriculum sentence);
    ``style``: "dahlia" (Appendix A) or "cap" (Code as Policies: API + examples +
    task); ``lmps``: the LMPs the plan may call (CaP had no parse_completion).
    """

    name: str
    closed_loop: bool
    ordered: bool
    cot: bool
    style: str
    lmps: tuple[str, ...] = ("parse_obj_name", "parse_position", "parse_completion")


# Sec. IV: "DAHLIA (planner-only) ... operates in an open-loop manner but with the same in-context examples";
# "DAHLIA (random) replaces progressive example ordering with randomly selected in-context examples and
# omits CoT guidance"; CaP: "randomly ordered in-context examples", open loop.
FULL = Variant("full", closed_loop=True, ordered=True, cot=True, style="dahlia")
PLANNER_ONLY = Variant("planner-only", closed_loop=False, ordered=True, cot=True, style="dahlia")
RANDOM = Variant("random", closed_loop=True, ordered=False, cot=False, style="dahlia")
# CaP (Liang et al.): its tabletop LMPs parse_obj_name and parse_position, and function generation for undefined
# helpers (our parse_function pre-pass); not DAHLIA's parse_completion (docs/spec-notes.md, "DAHLIA variants").
CAP = Variant("cap", closed_loop=False, ordered=False, cot=False, style="cap", lmps=("parse_obj_name", "parse_position"))
VARIANTS: dict[str, Variant] = {v.name: v for v in (CAP, PLANNER_ONLY, RANDOM, FULL)}
