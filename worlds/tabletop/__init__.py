"""A 2D pymunk tabletop in LoHoRavens' frame with DAHLIA's scene and manipulation API.

`TabletopEnv` is the harness (reset / scene / score); `TabletopAPI` is what a
plan may call (DAHLIA Table I); `TASKS` holds LoHoRavens' A-J and DAHLIA's
G1-G10. See docs/tabletop.md.
"""

from .api import TabletopAPI
from .env import TabletopEnv
from .errors import TabletopError
from .tasks import TASK_NAMES, TASKS

__all__ = ["TabletopAPI", "TabletopEnv", "TabletopError", "TASKS", "TASK_NAMES"]
