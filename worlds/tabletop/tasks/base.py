"""What every tabletop task provides: a seeded scene, the instruction, a checker, an oracle.

The tasks are LoHoRavens' original pool A-J and the generated G1-G10 of DAHLIA
Fig. 3. `params` holds exactly the slots of the instruction template (what a
planner can read from the instruction); checkers score the final ground-truth
state (`World.state()`) against the initial one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..objects import TableObject


@dataclass(frozen=True)
class Episode:
    """One generated scene: the objects to build the world from and the instruction."""

    task: str
    seed: int
    instruction: str
    params: dict
    objects: tuple[TableObject, ...]


@dataclass(frozen=True)
class Score:
    """Goals met on the final state; success means every goal is met."""

    goals_met: int
    goals_total: int
    unmet: tuple[str, ...] = field(default=())

    @property
    def success(self) -> bool:
        return self.goals_total > 0 and self.goals_met == self.goals_total

    @property
    def partial(self) -> float:
        return self.goals_met / self.goals_total if self.goals_total else 0.0

    def as_dict(self) -> dict:
        return {"success": self.success, "goals_met": self.goals_met, "goals_total": self.goals_total,
                "partial": round(self.partial, 6), "unmet": list(self.unmet)}


class Tally:
    """Accumulates goal groups into a Score, keeping a note per group that fell short."""

    def __init__(self) -> None:
        self.met = 0
        self.total = 0
        self.unmet: list[str] = []

    def add(self, met: int, total: int, label: str) -> None:
        self.met += met
        self.total += total
        if met < total:
            self.unmet.append(f"{label}: {met}/{total}")

    def score(self) -> Score:
        return Score(self.met, self.total, tuple(self.unmet))


class Task:
    """Base of a task: subclasses set `name`, `template` and implement the three parts."""

    name = ""
    family = ""  # "original" (LoHoRavens A-J) or "generated" (DAHLIA G1-G10)
    template = ""

    def generate(self, seed: int) -> Episode:
        raise NotImplementedError

    def check(self, initial: dict, final: dict, params: dict) -> Score:
        raise NotImplementedError

    def oracle(self, api, params: dict) -> None:
        raise NotImplementedError
