"""The worked example of TTA* Fig. 2 and Sec. III-A: the plate that may be in the fridge, the cabinet or on the table.

Three planners propose plans; two agree (the trunk), one opens the dishwasher
first. ``Acquire`` is failure-prone, and the LLM's alternatives say the plate
may also be in the cabinet or on the table. In the scripted world the plate is
on the table, so execution must backtrack past the fridge and the cabinet.
Used by `lhref demo`, the golden suites and the tests.
"""

TASK = "Put the plate in the dishwasher."

PLANS = [
    ["Navigate(kitchen)", "Acquire(plate, fridge)", "Open(dishwasher)", "Place(plate, dishwasher)", "Close(dishwasher)"],
    ["Navigate(kitchen)", "Acquire(plate, fridge)", "Open(dishwasher)", "Place(plate, dishwasher)", "Close(dishwasher)"],
    ["Navigate(kitchen)", "Open(dishwasher)", "Acquire(plate, fridge)", "Place(plate, dishwasher)", "Close(dishwasher)"],
]

FAILURE_PRONE_TYPES = ["Acquire"]  # "actions whose success depends on uncertain object existence or location"

# Alternatives by target, keyed by the target's subtask and its parent's (the LLM sees the node, not an id).
ALTERNATIVE_LOCATIONS = ["cabinet", "table"]

PLATE_LOCATION = "table"


def alternatives_for(target_subtask: str, rest_of_plan: list[str]) -> list[list[str]]:
    """What the LLM answers for ``Acquire(plate, fridge)``: the same continuation from each other location."""
    return [[f"Acquire(plate, {place})", *rest_of_plan] for place in ALTERNATIVE_LOCATIONS
            if f"Acquire(plate, {place})" != target_subtask]


def outcome(subtask: str) -> bool:
    """The scripted world: acquiring the plate works only where it is; every other subtask succeeds."""
    if subtask.startswith("Acquire(plate,"):
        return subtask == f"Acquire(plate, {PLATE_LOCATION})"
    return True
