"""The scripted tabletop LLM on the kitchen subtasks of DAHLIA Table V (CALVIN and Franka Kitchen).

Reads only the request text: the instruction and the objects line of the current
task, the feedback section, and (as reporter) the paired observations. Its
knowledge is written down as data: how each subtask's instruction reads, which
fixture it needs, the verb that moves it. Its seeded errors are the ones DAHLIA
Sec. IV names, at rates fixed a priori (never fitted to Table V; docs/llm-stub.md,
tabletop card, "Kitchen subtasks"): the wrong fixture of several alike (knob,
switch, door, burner, block colour), the wrong direction (it skips reading the
joint limits and guesses counter-clockwise, or turns a block the other way), and
too small an amount. A plan written after reporter feedback errs at the same rates (no constant is
keyed to the feedback section, which only the closed-loop variant's prompts have).
"""

from __future__ import annotations

import re

# instruction -> (subtask, slots); the stub's reading of the twelve instruction templates
PATTERNS = [(task, re.compile(p)) for task, p in [
    ("lift_block", r"^Lift the (\w+) block\.$"),
    ("rotate_block", r"^Rotate the (\w+) block (\d+) degrees to the (left|right), starting from its yaw of "
                     r"(-?\d+) degrees\.$"),
    ("turn_on_switch", r"^Turn on the switch\.$"),
    ("open_slide_door", r"^Open the sliding door\.$"),
    ("open_drawer", r"^Open the drawer\.$"),
    ("microwave", r"^Open the microwave door\.$"),
    ("kettle", r"^Move the kettle to the (\w+ \w+) burner\.$"),
    ("light", r"^Switch on the light\.$"),
    ("top_burner", r"^Turn on the (top \w+) burner by turning its knob 45 degrees\.$"),
    ("bottom_burner", r"^Turn on the (bottom \w+) burner by turning its knob 45 degrees\.$"),
    ("slider_cabinet", r"^Slide the slider cabinet open\.$"),
    ("hinge_cabinet", r"^Open the (left|right) door of the hinge cabinet\.$"),
]]
# subtask -> (fixture the plan needs, verb); "{0}" is the first slot
TARGETS = {"lift_block": ("{0} block", "lift"), "rotate_block": ("{0} block", "rotate"),
           "turn_on_switch": ("switch", "slide_on"), "open_slide_door": ("sliding door", "slide"),
           "open_drawer": ("drawer", "slide"), "microwave": ("microwave door", "swing"),
           "kettle": ("kettle", "carry"), "light": ("light switch", "press"),
           "top_burner": ("{0} burner knob", "knob"), "bottom_burner": ("{0} burner knob", "knob"),
           "slider_cabinet": ("slider cabinet", "slide"), "hinge_cabinet": ("{0} hinge cabinet door", "swing")}

# ---- the error model (a priori, per verb; docs/llm-stub.md, tabletop card, "Kitchen subtasks") -------------------
WRONG_TARGET = {"knob": 0.06, "press": 0.03, "slide_on": 0.03, "swing": 0.03, "carry": 0.02, "lift": 0.01,
                "rotate": 0.01}  # only where the scene holds several alike
WRONG_DIRECTION = {"knob": 0.10, "swing": 0.08, "rotate": 0.04, "slide": 0.01, "slide_on": 0.02}
TOO_SMALL = {"knob": 0.04, "rotate": 0.03, "swing": 0.02, "slide": 0.01, "slide_on": 0.02, "lift": 0.01}
KNOB_ON = 45  # degrees
LIFT_HEIGHT = 0.1


def read(instruction: str) -> tuple[str, tuple[str, ...]] | None:
    for task, pattern in PATTERNS:
        match = pattern.match(instruction.strip())
        if match:
            return task, match.groups()
    return None


def _base(name: str) -> str:
    return name.split(" with obj_id")[0]


def _find(names: list[str], wanted: str) -> str | None:
    for n in names:
        base = _base(n)
        if base == wanted or (wanted.endswith(" block") and base.endswith(wanted)):
            return n
    return None


# verb -> what the planner could mistake for its target: another of the same kind (a button for the lever switch)
ALIKE = {"knob": lambda b: b.endswith("burner knob"), "swing": lambda b: b.endswith(" door"),
         "press": lambda b: b.endswith(" switch"), "slide_on": lambda b: b == "button",
         "lift": lambda b: b.endswith(" block"), "rotate": lambda b: b.endswith(" block")}


def _alike(names: list[str], target: str, verb: str) -> list[str]:
    test = ALIKE.get(verb)
    return [n for n in names if n != target and test(_base(n))] if test else []


def write_plan(names: list[str], instruction: str, feedback: str, rng) -> str:
    """A plan for the current task from its objects line and instruction; a targeted repair after feedback."""
    task, slots = read(instruction)
    scale = 1.0  # the same odds with or without feedback
    if feedback:
        targeted = repair(feedback, names, rng, scale)
        if targeted:
            return f"```python\n{targeted}```\n"
    wanted, verb = TARGETS[task]
    wanted = wanted.format(*slots)
    target = _find(names, "kettle" if verb == "carry" else wanted)
    if target is None:
        return "```python\nprint('the object the task needs is not in the scene')\n```\n"
    extra = None
    if verb == "carry":
        burner = _find(names, f"{slots[0]} burner")
        alike = [n for n in names if _base(n).endswith(" burner") and n != burner]
        if alike and rng.random() < WRONG_TARGET["carry"] * scale:
            burner = rng.choice(alike)
        extra = burner
    else:
        alike = _alike(names, target, verb)
        if alike and rng.random() < WRONG_TARGET.get(verb, 0.0) * scale:
            target = rng.choice(alike)
            verb = "press" if _base(target) == "button" else verb  # a button is pressed, not slid
    wrong_way = rng.random() < WRONG_DIRECTION.get(verb, 0.0) * scale
    small = rng.random() < TOO_SMALL.get(verb, 0.0) * scale
    code = skill(verb, target, extra, slots, wrong_way, small)
    return f"```python\n{code}```\n"


def skill(verb: str, target: str, extra, slots, wrong_way: bool, small: bool) -> str:
    """The plan for one verb on one object; the slips change one line each."""
    t = repr(target)
    if verb == "lift":
        return f"# Think: lift = hold the block above the table.\nlift_obj({t}, {0.03 if small else LIFT_HEIGHT})\n"
    if verb == "carry":
        return f"# Think: carry the kettle onto the burner plate.\nput_first_on_second({t}, {extra!r})\n"
    if verb == "press":
        return f"# Think: a light switch flips with a press; press only if it is off.\nif not is_obj_on({t}):\n" \
               f"    press_obj({t})\n"
    if verb == "rotate":
        sign = -1 if slots[2] == "right" else 1
        degrees = sign * int(slots[1]) * (0.5 if small else 1.0)
        if wrong_way:
            degrees = -degrees
        return f"# Think: to the right is clockwise (negative yaw).\nrotate_obj({t}, math.radians({degrees}))\n"
    if verb == "knob":
        degrees = 20 if small else KNOB_ON
        how = ("direction = 1  # assume knobs turn on counter-clockwise\n" if wrong_way else
               f"lower, upper = get_joint_limits({t})\ndirection = 1 if upper > 0 else -1\n")
        return f"# Think: the knob opens towards its non-zero limit; {KNOB_ON} degrees turns the burner on.\n{how}" \
               f"rotate_obj({t}, direction * math.radians({degrees}) - get_joint_state({t}))\n"
    if verb in ("slide", "slide_on", "swing"):
        call = "rotate_obj" if verb == "swing" else "slide_obj"
        how = ("full = abs(upper) if upper != 0 else abs(lower)  # assume it opens positively\n" if wrong_way else
               "full = upper if upper > 0 else lower\n")
        if verb != "swing" and wrong_way:
            how = "full = -upper  # push it away\n"
        part = 0.4 if small else 1.0
        return f"# Think: open it towards its non-zero limit.\nlower, upper = get_joint_limits({t})\n{how}" \
               f"{call}({t}, {part} * full - get_joint_state({t}))\n"
    raise ValueError(verb)


# ---- repair from the reporter's residuals (Sec. III-D) ------------------------------------------------------------
SENTENCE = re.compile(r"^an? (?P<obj>.+? with obj_id \d+) at \([^)]*\) is not yet (?P<action>\w+) \w+ (?P<target>.+)\.$")


def repair(feedback: str, names: list[str], rng, scale: float) -> str | None:
    from llm_stub.tabletop.repair import latest_lines
    lines = latest_lines(feedback)
    if any(line.startswith("the plan stopped") for line in lines):
        return None
    code = ["# Think: fix exactly what the reporter says is missing."]
    for line in lines:
        m = SENTENCE.match(line)
        if not m:
            continue
        obj, action, target = m.group("obj"), m.group("action"), m.group("target")
        further = re.search(r"a further ([-+]?[\d.]+) (degrees|m)", target)
        if action == "turned" and further:
            amount = float(further.group(1)) * (0.5 if rng.random() < TOO_SMALL["knob"] * scale else 1.0)
            code.append(f"rotate_obj({obj!r}, math.radians({amount}))")
        elif action == "slid" and further:
            code.append(f"slide_obj({obj!r}, {float(further.group(1))})")
        elif action == "switched":
            code.append(f"press_obj({obj!r})" if "press" in target else
                        f"slide_obj({obj!r}, get_joint_limits({obj!r})[1] - get_joint_state({obj!r}))")
        elif action == "lifted":
            code.append(f"lift_obj({obj!r}, {LIFT_HEIGHT})")
        elif action == "moved":
            code.append(f"put_first_on_second({obj!r}, {target.removeprefix('the ')!r})")
    return "\n".join(code) + "\n" if len(code) > 1 else None
