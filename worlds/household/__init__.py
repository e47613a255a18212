"""The symbolic household world: a VirtualHome-compatible scene graph (docs/household.md).

Pure standard library. `HouseholdWorld` is the seam agents use; `State` is an immutable snapshot
loaded from / saved to VirtualHome scene-graph JSON; actions are VirtualHome script lines.
"""

from .errors import Failure, GoalError, GraphError, HouseholdError, ScriptError, SubtaskError
from .execute import apply, attempt, run_lines, run_script_text
from .goals import GoalStatus, Predicate, Ref, goal_status, parse_predicate
from .observation import observe_global, observe_partial, render_text
from .graph import Graph
from .scene import State
from .script import ScriptLine, parse_line, parse_script
from .subtasks import Subtask, parse_subtask, subtask_done
from .world import HouseholdWorld, Observation

__all__ = [
    "Failure", "GoalError", "GraphError", "HouseholdError", "ScriptError", "SubtaskError",
    "apply", "attempt", "run_lines", "run_script_text", "GoalStatus", "Predicate", "Ref",
    "goal_status", "parse_predicate", "observe_global", "observe_partial", "render_text",
    "Graph", "State", "ScriptLine", "parse_line", "parse_script", "Subtask", "parse_subtask",
    "subtask_done", "HouseholdWorld", "Observation",
]
