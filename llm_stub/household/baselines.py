"""The scripted household LLM's answers to the baseline prompts: CoT plans and ProgPrompt programs.

Purposes ``cot_plan`` (a whole plan after "Let's think step by step"), ``program`` (a ProgPrompt
program) and ``program_replan`` (the program rewritten from a failure point for the parts the
prompt lists). The answers come from the same knowledge, skill model and error model as the TTA*
prompts (llm_stub/household/model.py), at the same rates:

- the goal is read into clauses by `Sample.read_goal` (the one goal reading of every prompt),
  whenever the prompt makes the model decompose the goal (a ProgPrompt replan is handed its parts);
- each script line it writes is the skill model's best next action (`llm_stub.household.skills`) on the
  observation as it imagines it after the lines before; a line skips its walk (`P_SKIP_STEP`),
  names a wrong id (`P_WRONG_ID`) or comes out as prose (`P_UNPARSEABLE`) at the per-sample rates
  of ``propose_actions``, scaled by the horizon factor ``1 + HORIZON_GROWTH * j`` of a line with j
  lines before it in the episode's script: the prompt's history plus the lines already written
  (the same factor every prompt uses, docs/llm-stub.md);
- it cannot write ids of objects it has not seen: a plan stops with CONTINUE where grounding ends
  (after walking into a room, after opening a container to look inside).
"""

from __future__ import annotations

import copy
import re

from llm_stub.household import error_model as base
from llm_stub.household import skills
from llm_stub.household.knowledge import FURNITURE_ROOMS, OPENABLE, location_prior, put_verb, rooms_of
from llm_stub.household.text import block, history, observation, sections

MAX_LINES = 40  # it writes no longer plan than this in one answer
_PART = re.compile(r"^#\s*(?:put (\w+) (in|on) (\w+)|switch on (\w+))\s*$")


def part_comment(clause: dict) -> str:
    if clause["relation"] == "STATE":
        return f"# switch on {clause['target']}"
    return f"# put {clause['object']} {'in' if clause['relation'] == 'INSIDE' else 'on'} {clause['target']}"


def read_parts(lines: list[str]) -> list[dict]:
    """The ``# ...`` parts of a 'Remaining program:' section, read back into clauses."""
    out = []
    for line in lines:
        m = _PART.match(line.strip())
        if m and m.group(4):
            out.append({"relation": "STATE", "object": None, "target": m.group(4), "state": "ON"})
        elif m:
            out.append({"relation": "INSIDE" if m.group(2) == "in" else "ON", "object": m.group(1),
                        "target": m.group(3), "state": None})
    return out


def ground(clauses: list[dict], obs, hist: list[str]) -> tuple[list[tuple[int, str]], bool]:
    """The clean plan: (clause index, script line) pairs, and whether grounding ended (CONTINUE)."""
    sim, done_hist, lines = copy.deepcopy(obs), list(hist), []
    for index, clause in enumerate(clauses):
        while len(lines) < MAX_LINES:
            step = skills.goal_step([clause], sim, done_hist)
            if step is None:
                break  # this clause is done
            kind, args, _ = step
            ranked = skills.next_actions(kind, args, sim, done_hist)
            if not ranked or ranked[0] in [l for _, l in lines]:
                return lines, bool(lines)  # no idea (or going in circles): hand back to the agent
            action = ranked[0]
            lines.append((index, action))
            done_hist.append(action)
            if _grounding_ends(action, kind, sim):
                return lines, True
    return lines, False


def _grounding_ends(action: str, kind: str, sim) -> bool:
    """Imagine the action's effect on the observation; True when what comes next cannot be seen yet."""
    verb = action.split("]")[0].lstrip("[")
    refs = [(c, int(i)) for c, i in re.findall(r"<([^<>]+)> \((\d+)\)", action)]
    if verb == "Walk":
        cls, ident = refs[0]
        if cls in sim.rooms and sim.rooms[cls] == ident:
            return True  # a new room: its contents are unknown
        sim.close = {ident}
    elif verb == "Open":
        if kind == "Acquire":
            return True  # opened to look inside
        item = sim.visible.get(refs[0][1])
        if item is not None:
            sim.visible[item.id] = type(item)(item.cls, item.id, (item.states - {"CLOSED"}) | {"OPEN"},
                                              item.relation, item.parent)
    elif verb == "Grab":
        sim.holding = sim.holding + [refs[0]]
        sim.visible.pop(refs[0][1], None)
    elif verb in ("PutIn", "PutBack"):
        sim.holding = [h for h in sim.holding if h != refs[0]]
    return False


def with_errors(lines: list[tuple[int, str]], sample, start: int) -> list[tuple[int, str, bool]]:
    """The per-line errors of `propose_actions`, at its rates times the horizon factor of each line.

    A line has ``start`` (the prompt's history) plus its position in the answer lines before it.
    Returns (clause index, line, is_prose); a skipped walk is dropped from the list.
    """
    rng, out = sample.rng, []
    for j, (index, line) in enumerate(lines):
        h = sample.horizon(start + j)
        if rng.random() < base.P_UNPARSEABLE * h:
            out.append((index, f"Then I would deal with the {line.split('<')[1].split('>')[0]}.", True))
            continue
        roll = rng.random()
        following = lines[j + 1][1] if j + 1 < len(lines) else ""
        if roll < base.P_SKIP_STEP * h:
            if _walk_before(line, following):
                continue  # the precondition is skipped: the next action comes without its walk
        elif roll < (base.P_SKIP_STEP + base.P_WRONG_ID) * h:
            line = base.wrong_id(line, rng)
        out.append((index, line, False))
    return out


def _walk_before(walk: str, following: str) -> bool:
    if not walk.startswith("[Walk]") or not following or following.startswith("[Walk]"):
        return False
    return walk.split("[Walk] ", 1)[1] in following


def _ids(line: str) -> list[str]:
    return re.findall(r"<[^<>]+> \(\d+\)", line)


def cot_plan(sample) -> str:
    text = sample.text
    info = sections(text)
    obs, hist = observation(block(text, "Observation")), history(text)
    clauses = sample.read_goal(info.get("Goal", ""))
    lines, more = ground(clauses, obs, hist)
    written = with_errors(lines, sample, len(hist))
    parts = "; ".join(part_comment(c)[2:] for c in clauses) or "nothing"
    out = [f"Let's think step by step. The goal needs: {parts}.", "Plan:"] + [l for _, l, _ in written]
    return "\n".join(out + (["CONTINUE"] if more else []))


def _program(clauses: list[dict], obs, hist: list[str], sample) -> str:
    lines, more = ground(clauses, obs, hist)
    written = with_errors(lines, sample, len(hist))
    out, shown = [], set()
    for index, line, prose in written:
        if index not in shown:
            out.append(part_comment(clauses[index]))
            shown.add(index)
        acted = _ids(line)
        if not prose and not line.startswith("[Walk]") and acted:
            target = acted[-1] if line.startswith(("[PutIn]", "[PutBack]")) else acted[0]
            out.append(f"assert close to {target} else: [Walk] {target}")
        out.append(line)
    if more:
        out.append("CONTINUE")
    last = max((i for i, _, _ in written), default=-1)
    first_pending = next((i for i in range(len(clauses)) if skills.goal_step([clauses[i]], obs, hist)), len(clauses))
    out += [part_comment(c) for i, c in enumerate(clauses) if i > last and i >= first_pending and i not in shown]
    return "\n".join(out)


def program(sample) -> str:
    text = sample.text
    info = sections(text)
    return _program(sample.read_goal(info.get("Goal", "")), observation(block(text, "Observation")), history(text),
                    sample)


def program_replan(sample) -> str:
    text = sample.text
    clauses = read_parts(block(text, "Remaining program").splitlines())
    return _program(clauses, observation(block(text, "Observation")), history(text), sample)


ANSWERS = {"cot_plan": cot_plan, "program": program, "program_replan": program_replan}


# ---- LLM-MCTS's world-model prompts (reference/baselines/llm_mcts_prompts.py) ----

def goal_conditions(sample) -> str:
    """The goal as conditions, read as every other prompt reads it (`Sample.read_goal`)."""
    out = []
    for clause in sample.read_goal(sections(sample.text).get("Goal", "")):
        if clause["relation"] == "STATE":
            out.append(f"STATE({clause['target']}, {clause['state']})")
        else:
            out.append(f"{clause['relation']}({clause['object']}, {clause['target']})")
    return "\n".join(out)


def object_locations(sample) -> str:
    """Its commonsense belief: an object's places from its prior, a piece of furniture's usual rooms."""
    line = next((l for l in sample.text.splitlines() if l.startswith("Not seen yet: ")), "")
    wanted = [w.strip() for w in line[len("Not seen yet: "):].split(",") if w.strip()]
    out, opens = [], []
    for cls in wanted:
        if cls in FURNITURE_ROOMS:
            rooms = rooms_of(cls)
            out.append(f"{cls}: " + ", ".join(f"in {r} {len(rooms) - i}" for i, r in enumerate(rooms)))
            if cls in OPENABLE:
                opens.append(cls)
        else:
            out.append(f"{cls}: " + ", ".join(f"{'on' if put_verb(p) == 'PutBack' else 'inside'} {p} {w}"
                                              for p, w in location_prior(cls)))
    return "\n".join(out + [f"opens: {', '.join(opens)}"])


ANSWERS.update({"goal_conditions": goal_conditions, "object_locations": object_locations})
