"""How the scripted tabletop LLM uses its in-context examples: it adapts the most similar one.

A model writing a code plan for a new instruction leans on the worked example that
reads most like it. The stub does this from the prompt text alone:

- every example is read back as (objects line, instruction, code, reasoning comments);
- its similarity to the current task is the cosine of their word counts (the
  instruction's words and the object kinds, function words dropped), so no example is "relevant" by
  fiat: a near paraphrase scores near 1, an unrelated task near 0;
- `novelty` = half the distance (1 - similarity) to the nearest example plus half the
  share of the task's skills that example's code does not show (the family's skills
  and their code cues are the stub's knowledge, `llm_stub.tabletop.tasks.SKILL_CUES`);
- the plan's unexplained length: the statements of the plan minus the reasoning
  comments of the nearest example, whose decomposition it can follow step by step.

`llm_stub.tabletop` turns these into slip probabilities (docs/llm-stub.md, tabletop card).
Nothing here knows which framework wrote the prompt: an example order, a section or a
variant name changes nothing unless it changes these texts.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass

from llm_stub.tabletop.tasks import FAMILY_SKILLS, SKILL_CUES

FUNCTION_WORDS = frozenset({"the", "a", "an", "in", "of", "on", "to", "and", "with", "obj", "id", "all", "each",
                            "every", "its", "it", "is", "are", "that", "one", "as", "at", "by", "from", "into"})


@dataclass(frozen=True)
class ShownExample:
    objects: str
    instruction: str
    code: str  # statements only
    reasoning: int  # comment lines inside the code: the example's decomposition, step by step

    def uses(self, cue: str) -> bool:
        return cue in self.code


def read_example(block: str) -> ShownExample | None:
    """One prompt example: 'objects = [...]', '# <instruction>', then the code with its comments."""
    lines = block.strip("\n").splitlines()
    if len(lines) < 2 or not lines[0].startswith("objects = ") or not lines[1].startswith("# "):
        return None
    body = lines[2:]
    code = "\n".join(ln for ln in body if ln.strip() and not ln.strip().startswith("#"))
    reasoning = sum(1 for ln in body if ln.strip().startswith("#"))
    return ShownExample(lines[0], lines[1][2:].strip(), code, reasoning)


def words(text: str) -> Counter:
    return Counter(w for w in re.findall(r"[a-z]+", text.lower()) if w not in FUNCTION_WORDS)


def cosine(a: Counter, b: Counter) -> float:
    dot = sum(a[w] * b[w] for w in a.keys() & b.keys())
    norm = math.sqrt(sum(v * v for v in a.values()) * sum(v * v for v in b.values()))
    return dot / norm if norm else 0.0


KINDS = ("block", "zone", "bowl", "ball", "fixture", "cloth", "basket")


def task_words(instruction: str, objects_line: str) -> Counter:
    """The instruction's words and, once each, the kinds of object the scene holds (a scene of bowls reads
    differently from a scene of zones, however many blocks each has)."""
    line = objects_line.lower()
    return words(instruction) + Counter(k for k in KINDS if f" {k} with" in line)


@dataclass(frozen=True)
class Adaptation:
    example: ShownExample | None
    similarity: float  # cosine with the nearest example, 0 when the prompt has none
    skill_gap: float  # share of the family's skills the nearest example's code does not show
    explained: int  # reasoning steps of the nearest example the plan can follow

    @property
    def novelty(self) -> float:
        return 0.5 * (1.0 - self.similarity) + 0.5 * self.skill_gap


def nearest(examples: list[ShownExample], instruction: str, objects_line: str, family: str) -> Adaptation:
    """The example the stub adapts: highest similarity, the earliest in the prompt on a tie."""
    task = task_words(instruction, objects_line)
    best, best_sim = None, -1.0
    for example in examples:
        sim = cosine(task, task_words(example.instruction, example.objects))
        if sim > best_sim + 1e-12:
            best, best_sim = example, sim
    if best is None:
        return Adaptation(None, 0.0, 1.0, 0)
    skills = FAMILY_SKILLS[family]
    gap = sum(1 for s in skills if not best.uses(SKILL_CUES[s])) / len(skills)
    return Adaptation(best, best_sim, gap, best.reasoning)


def statements(code: str) -> int:
    """The plan's length: its code lines, comments and blank lines not counted."""
    return sum(1 for ln in code.splitlines() if ln.strip() and not ln.strip().startswith("#"))


def best_similarity(examples: list[ShownExample], instruction: str, objects_line: str, cue: str) -> float:
    """How close the nearest example showing `cue` is (0 when no example shows it)."""
    task = task_words(instruction, objects_line)
    return max((cosine(task, task_words(e.instruction, e.objects)) for e in examples if e.uses(cue)), default=0.0)
