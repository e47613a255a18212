"""The tabletop task pool: LoHoRavens A-J and DAHLIA's generated G1-G10 (Fig. 3's table)."""

from __future__ import annotations

from .base import Episode, Score, Task
from .generated import GENERATED
from .original_moving import BowlsMatching, BowlsMismatching, MoveArea, MoveSizeArea
from .original_stacking import StackAllInZone, StackAlternating, StackByColour, StackBySize, StackRelative, StackSelected

_ALL = [StackAllInZone(), StackBySize(), StackByColour(), StackSelected(), StackRelative(), MoveArea(),
        MoveSizeArea(), BowlsMatching(), BowlsMismatching(), StackAlternating()]

_ALL += GENERATED

TASKS: dict[str, Task] = {t.name: t for t in _ALL}
TASK_NAMES: tuple[str, ...] = tuple(TASKS)

__all__ = ["Episode", "Score", "Task", "TASKS", "TASK_NAMES"]
