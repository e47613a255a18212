"""What the scripted tabletop LLM "knows" about the task families: instruction patterns and the frame.

This is the stub's pre-training knowledge, written down as data: how each family of
instructions reads (LoHoRavens A-J, DAHLIA G1-G10: these are public task
descriptions), the LoHoRavens frame, areas and colour words. It reads only text.
"""

from __future__ import annotations

import re

# The workspace and its quadrant areas as [x_min, y_min, x_max, y_max] (LoHoRavens, DAHLIA Appendix A axes).
AREAS = {"top left": [0.25, -0.5, 0.5, 0.0], "top right": [0.25, 0.0, 0.5, 0.5],
         "bottom left": [0.5, -0.5, 0.75, 0.0], "bottom right": [0.5, 0.0, 0.75, 0.5]}
TABLE = [0.25, -0.5, 0.75, 0.5]
WARM = ("red", "orange", "yellow", "pink", "brown")
COOL = ("blue", "green", "purple", "cyan")
COLOURS = ("blue", "red", "green", "orange", "yellow", "purple", "pink", "cyan", "brown", "gray", "white")
SIZES = {"bigger": "big", "smaller": "small", "big": "big", "small": "small"}

C = r"(\w+)"
# family -> instruction pattern; the groups are the slots the plan needs.
FAMILIES: list[tuple[str, re.Pattern]] = [(name, re.compile(pattern)) for name, pattern in [
    ("stack_all", rf"^Stack all blocks in the {C} zone\.$"),
    ("stack_by_size", rf"^Stack blocks of the same size in the {C} zone and {C} zone respectively\.$"),
    ("stack_by_colour", r"^Stack all the blocks of the same color together in the same colored zone\.$"),
    ("stack_selected", rf"^Stack only the {C} blocks of {C} color in the {C} zone\.$"),
    ("stack_relative", rf"^Stack all the blocks, which are to the {C} of the {C} block with {C} distance larger than "
                       rf"([\d.]+) unit, in the {C} zone\.$"),
    ("move_area", r"^Move all the blocks in the (\w+ \w+) area to (\w+ \w+) area\.$"),
    ("move_size_area", rf"^Move all the {C} blocks in the (\w+ \w+) area to (\w+ \w+) area\.$"),
    ("bowls_matching", r"^Put the blocks in the bowls with matching colors\.$"),
    ("bowls_mismatching", r"^Put the blocks in the bowls with mismatching colors\.$"),
    ("alternating", rf"^Stack blocks with alternate colors on the {C} zone, starting with the {C} color\.$"),
    ("pyramid", r"^Construct a 9-4-1 rectangular pyramid structure in the zone"),
    ("cube", r"^Construct a 2\*2\*2 cube structure in the zone"),
    ("circle_zone", rf"^Construct a circle with suitable radius with alternating {C} and {C} blocks in the zone\.$"),
    ("circle_ball", rf"^Construct a circle with suitable radius with alternating {C} and {C} blocks around the ball\.$"),
    ("concentric", rf"^Construct two concentric circles in the zone using (\d+) {C} and (\d+) {C} blocks\.$"),
    ("groups", r"^Divide the blocks into groups of (\d+) and stack each group"),
    ("odd_counts", r"^Place the maximal odd number of blocks of the same color in each correspondingly colored zone"),
    ("majority", r"^Stack blocks of the same color that has the largest quantity in the zone\.$"),
    ("bisector", r"^Arrange all blocks on the zone bisector line between two symmetrically placed zones"),
    ("fixtures", r"^Each L-shaped fixture can hold three blocks"),
]]

# Families the original pool (and so the in-context examples) covers; the others are "unseen" (Sec. IV).
SEEN = frozenset({"stack_all", "stack_by_size", "stack_by_colour", "stack_selected", "stack_relative", "move_area",
                  "move_size_area", "bowls_matching", "bowls_mismatching", "alternating"})

# The skill a family needs and the code cue by which the stub recognises a relevant worked example.
SKILL_CUES = {
    "stack": "def stack_blocks", "colour": "split(' ')[1]", "size": "startswith('big", "area": "search_area",
    "bowl": "'bowl'", "rotation": "get_obj_rot", "cover": "'cloth'", "pattern": "denormalize",
}
FAMILY_SKILLS = {
    "stack_all": ("stack",), "stack_by_size": ("stack", "size"), "stack_by_colour": ("stack", "colour"),
    "stack_selected": ("stack", "colour", "size"), "stack_relative": ("stack",), "move_area": ("area",),
    "move_size_area": ("area", "size"), "bowls_matching": ("bowl",), "bowls_mismatching": ("bowl",),
    "alternating": ("stack", "colour"), "pyramid": ("rotation", "pattern"), "cube": ("rotation", "pattern"),
    "circle_zone": ("pattern",), "circle_ball": ("pattern",), "concentric": ("pattern",), "groups": ("stack",),
    "odd_counts": ("stack", "colour"), "majority": ("stack", "colour"), "bisector": ("pattern",),
    "fixtures": ("rotation", "pattern"),
}


def family_of(instruction: str) -> tuple[str, tuple[str, ...]] | None:
    """The family an instruction belongs to and its slot values, or None for an instruction it cannot read."""
    for name, pattern in FAMILIES:
        match = pattern.match(instruction.strip())
        if match:
            return name, match.groups()
    return None


def colour_of(name: str) -> str:
    """'small red block with obj_id 3' -> 'red'; 'blue zone with obj_id 1' -> 'blue'."""
    words = name.split()
    return words[1] if words and words[0] in ("small", "big") else (words[0] if words else "")


def kind_of(name: str) -> str:
    for kind in ("block", "bowl", "zone", "ball", "fixture", "cloth", "basket"):
        if f" {kind} with" in name:
            return kind
    return ""
