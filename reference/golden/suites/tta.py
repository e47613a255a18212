"""Golden suites astar.search (one subtask's A*, TTA* Sec. III-B) and tta.episode (a whole TTA* episode).

Inputs carry everything a run needs: the goal, the configuration, a small D_expert, the LLM
transcript and the world transcript (`reference.harness.transcripts`), so a port replays them
with no stub and no world. The cases are recorded from real runs of the household world with
the scripted LLM.
"""

from __future__ import annotations

from reference.astar import SearchConfig, UnreadableSubtask, astar_search
from reference.embedding import HashGramEmbedder
from reference.expert import ExpertIndex, ExpertSegment
from reference.golden.suites._transcript_domain import ASTAR_INPUT, EPISODE_INPUT, check_transcript_input
from reference.golden.vectors import Case, Suite, with_domain_errors
from reference.harness.transcripts import TranscriptError, TranscriptWorld, transcript_llm
from reference.llm import LLMError, LLMResponse
from reference.tta import PLANNER_STYLES, TTAConfig, run_tta

TOLERANCE = {"abs": 1e-9}
EMBEDDERS = {"hashgram-v1": HashGramEmbedder}
SEARCH = ("TTA* Sec. III-B", "The algorithm then expands the candidate with the best evaluation score, and this "
                             "evaluation-expansion cycle is iteratively applied to the newly generated candidates.")
EPISODE = ("TTA* Sec. III, Fig. 2", "Ultimately, TTA* goes through the tree, using A* search to generate executable "
                                    "actions for each subtask.")


def _index(data: dict) -> ExpertIndex:
    name = data.get("embedding")
    if name not in EMBEDDERS:
        raise TranscriptError(f"embedding: unknown embedder {name!r}")
    try:
        segments = [ExpertSegment(s["goal"], s["subtask"], tuple(s["actions"]), tuple(s["observations"]))
                    for s in data["expert"]]
        cost = data["config"]["costs"]
        return ExpertIndex(segments, EMBEDDERS[name](), cost["top_k"], cost["temperature"], cost["alpha"])
    except (KeyError, TypeError) as exc:
        raise TranscriptError(f"expert or config.costs: malformed ({exc})") from None


def _search_config(config: dict) -> SearchConfig:
    try:
        return SearchConfig(**config["search"])
    except (KeyError, TypeError, ValueError) as exc:
        raise TranscriptError(f"config.search: malformed ({exc})") from None


def run_astar(data: dict) -> dict:
    check_transcript_input(data, ASTAR_INPUT)
    try:
        result = astar_search(TranscriptWorld(data["world"]), transcript_llm(data["llm"]), _index(data), data["goal"],
                              data["subtask"], 0, data["seed"], _search_config(data["config"]))
    except UnreadableSubtask as exc:  # A3: the search is defined for a subtask the world can read
        raise TranscriptError(f"world.done: the world cannot read the subtask ({exc})") from None
    return {"success": result.success, "actions": result.actions, "reason": result.reason, "tried": result.tried,
            "valid": result.valid, "expansions": result.expansions, "tries": result.tries,
            "final_state": result.state}


def run_episode(data: dict) -> dict:
    check_transcript_input(data, EPISODE_INPUT)
    try:
        config = TTAConfig(tuple(data["config"]["styles"]), data["config"]["plan_temperature"],
                           data["config"]["alternatives"], tuple(data["config"]["failure_prone"]),
                           _search_config(data["config"]))
    except (KeyError, TypeError) as exc:
        raise TranscriptError(f"config: malformed ({exc})") from None
    result = run_tta(data["goal"], TranscriptWorld(data["world"]), 0, transcript_llm(data["llm"]), _index(data),
                     data["seed"], config)
    summary = result.summary()
    return {key: summary[key] for key in ("success", "gcr", "exec", "status", "plans", "targets", "tree", "visits",
                                           "subtasks", "actions")}


# --------------------------------------------------------------------------- recording the cases

ASTAR_TASKS = [("base", "simple", 0), ("base", "simple", 3), ("base", "hard", 1), ("base", "hard", 40),
               ("novel_object", "simple", 2), ("novel_scene", "simple", 1), ("novel_task", "hard", 0),
               ("novel_composition", "hard", 4), ("base", "hard", 7), ("novel_scene", "hard", 9),
               ("novel_object", "hard", 5), ("base", "simple", 11)]
EPISODE_TASKS = [("base", "simple", 0), ("base", "simple", 5), ("base", "hard", 40), ("base", "hard", 2),
                 ("novel_scene", "simple", 3), ("novel_object", "simple", 4), ("novel_task", "simple", 1),
                 ("novel_object", "hard", 2), ("novel_scene", "hard", 6), ("novel_composition", "hard", 1)]
EXPERT_PER_CASE = 40


def _expert_subset(goal_text: str) -> list[dict]:
    """A small D_expert for one case: segments whose subtask names a word of the goal, then the first ones."""
    from reference.harness import household
    from worlds.household.fixtures import load_expert

    words = {w.strip(".,").lower() for w in goal_text.split()}
    segments = household.expert_segments(load_expert())
    related = [s for s in segments if any(w in words for w in s.subtask.replace("(", " ").replace(")", " ")
                                          .replace(",", " ").replace("_", " ").split())]
    chosen = (related[: EXPERT_PER_CASE // 2] + [s for s in segments if s not in related])[:EXPERT_PER_CASE]
    return [{"goal": s.goal, "subtask": s.subtask, "actions": list(s.actions), "observations": list(s.observations)}
            for s in chosen]


def _default_costs() -> dict:
    from reference import costs, expert

    return {"top_k": expert.TOP_K, "temperature": costs.TEMPERATURE, "alpha": costs.ALPHA}


class _PlannerWithUnreadableSubtasks:
    """The scripted LLM, but each plan answer gets one subtask the household world cannot read (its name is no
    subtask of the vocabulary) at a random place: random episodes then hold `done` entries {"error": ...}."""

    NAMES = ("Inspect", "Clean", "Wait")

    def __init__(self, inner, rng) -> None:
        self.inner, self.rng = inner, rng

    def complete(self, request):
        response = self.inner.complete(request)
        if request.purpose != "plan":
            return response
        lines = response.texts[0].split("\n")
        lines.insert(self.rng.randrange(len(lines) + 1), f"{self.rng.choice(self.NAMES)}(fridge)")
        return LLMResponse(("\n".join(lines), *response.texts[1:]))


def _record(split: str, difficulty: str, index: int, whole_episode: bool, tta: TTAConfig | None = None,
            costs_config: dict | None = None, unreadable_rng=None):
    """A case input recorded from the household world and the scripted LLM (``unreadable_rng``: plans get a
    subtask the world cannot read, `_PlannerWithUnreadableSubtasks`)."""
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness import household
    from reference.harness.transcripts import RecordingLLM, RecordingWorld

    record = household.task(split, difficulty, index)
    agent_world, start = household.agent_world(record)
    tta = tta or TTAConfig()
    data = {"goal": record["goal_text"], "seed": 0, "embedding": "hashgram-v1",
            "config": {**tta.as_dict(), "costs": costs_config or _default_costs()},
            "expert": _expert_subset(record["goal_text"])}
    index_ = _index(data)
    if whole_episode:
        model = ScriptedHouseholdLLM()
        if unreadable_rng is not None:
            model = _PlannerWithUnreadableSubtasks(model, unreadable_rng)
        world, llm = RecordingWorld(agent_world, start), RecordingLLM(model)
        run_tta(data["goal"], world, start, llm, index_, 0, tta)
        return record, {**data, "llm": llm.calls, "world": world.transcript}
    # the first subtask of the first plan, searched from the start state
    from reference.tta import propose_plans

    plans, _ = propose_plans(ScriptedHouseholdLLM(), data["goal"], agent_world.observation_text(start), tta, 0)
    subtask = next(s for plan in plans for s in plan)
    world, llm = RecordingWorld(agent_world, start), RecordingLLM(ScriptedHouseholdLLM())
    astar_search(world, llm, index_, data["goal"], subtask, start, 0, tta.search)
    return record, {**data, "subtask": subtask, "llm": llm.calls, "world": world.transcript}


def astar_cases() -> list[Case]:
    from reference import costs, expert
    from reference.golden.suites._search_edges import edge_inputs
    from reference.harness.transcripts import RecordingLLM, RecordingWorld

    costs_config = {"top_k": expert.TOP_K, "temperature": costs.TEMPERATURE, "alpha": costs.ALPHA}
    cases = [Case(name, description, *SEARCH, data)
             for name, description, data in edge_inputs(costs_config, RecordingWorld, RecordingLLM)]
    for split, difficulty, index in ASTAR_TASKS:
        record, data = _record(split, difficulty, index, whole_episode=False)
        name = f"{split}-{difficulty}-{index:04d}"
        cases.append(Case(name, f"{data['subtask']} in {record['id']}", *SEARCH, data))
    return cases


def episode_cases() -> list[Case]:
    cases = []
    for split, difficulty, index in EPISODE_TASKS:
        record, data = _record(split, difficulty, index, whole_episode=True)
        cases.append(Case(f"{split}-{difficulty}-{index:04d}", f"TTA* on {record['id']}", *EPISODE, data))
    return cases


# --------------------------------------------------------------------------- domain errors, random inputs

def recorded_with_domain_errors(cases):
    """The suite's cases, then copies of its last recorded input made invalid in one field each."""
    def make() -> list[Case]:
        recorded = cases()
        base = recorded[-1].input
        search = {**base["config"]["search"], "candidates": 0}
        world = base["world"]
        unreadable = {**world, "done": {key: {"error": "unreadable subtask"} for key in world["done"]}}
        short = [{**call, "response": {"texts": call["response"]["texts"][:-1]}} if i == 0 else call
                 for i, call in enumerate(base["llm"])]
        no_total = {**world, "goal": {state: [0, 0] for state in world["observations"]}}
        # A3: a search needs a subtask the world can read (in an episode such a node fails instead: G2)
        searched = [("unreadable-subtask", "a world that cannot read the subtask", {**base, "world": unreadable})]
        return with_domain_errors(lambda: recorded, searched * ("subtask" in base) + [
            ("short-response", "a response holds its request's n texts", {**base, "llm": short}),
            ("goal-total-zero", "a goal status is [satisfied, total] with total >= 1", {**base, "world": no_total}),
            ("zero-candidates", "the search needs k >= 1", {**base, "config": {**base["config"], "search": search}}),
            ("unrecorded-request", "a request the transcript does not hold", {**base, "llm": []}),
        ])()
    return make


POOLS = tuple((split, difficulty) for split, difficulty, _ in sorted(set(ASTAR_TASKS + EPISODE_TASKS)))


def _random_task(rng) -> tuple[str, str, int]:
    from reference.harness import household

    split, difficulty = rng.choice(sorted(set(POOLS)))
    return split, difficulty, rng.randrange(len(household.tasks(split, difficulty)))


def _random_search_config(rng) -> SearchConfig:
    return SearchConfig(candidates=rng.randint(1, 4), max_depth=rng.randint(1, 6), max_expansions=rng.randint(1, 10),
                        future_samples=rng.randint(1, 3), temperature=rng.choice([0.0, 0.5, 0.8, 1.0]))


def _random_costs(rng) -> dict:
    return {"top_k": rng.randint(1, 10), "temperature": rng.choice([0.05, 0.1, 0.5, 1.0]),
            "alpha": rng.choice([0.0, 0.25, 0.5, 0.75, 1.0])}


def generate_search(rng) -> dict:
    """A random valid search: one of the toy edges (already done, open list empty, unparseable proposals, ...:
    every reason of the loop) or a recorded household search, each under a random configuration."""
    from reference.golden.suites._search_edges import EDGES, edge_input
    from reference.harness.transcripts import RecordingLLM, RecordingWorld

    costs_config = _random_costs(rng)
    if rng.random() < 0.4:
        edge = rng.choice(EDGES)
        config = edge[4] if rng.random() < 0.5 else _random_search_config(rng)
        return edge_input(edge, config, costs_config, RecordingWorld, RecordingLLM)
    tta = TTAConfig(search=_random_search_config(rng))
    return _record(*_random_task(rng), whole_episode=False, tta=tta, costs_config=costs_config)[1]


def generate_episode(rng) -> dict:
    """A random valid episode: a recorded household task under a random configuration (styles, alternatives,
    failure-prone types, search and costs)."""
    styles = [s for s in PLANNER_STYLES if rng.random() < 0.7] or [rng.choice(PLANNER_STYLES)]
    tta = TTAConfig(styles=tuple(styles), plan_temperature=rng.choice([0.0, 0.7, 1.0]),
                    alternatives=rng.randint(0, 3),
                    failure_prone=tuple(t for t in ("Acquire", "Place", "Open") if rng.random() < 0.5) or ("Acquire",),
                    search=_random_search_config(rng))
    return _record(*_random_task(rng), whole_episode=True, tta=tta, costs_config=_random_costs(rng),
                   unreadable_rng=rng if rng.random() < 0.3 else None)[1]


ERRORS = (TranscriptError, LLMError, KeyError, TypeError)
SUITES = [
    Suite("astar.search", run_astar, recorded_with_domain_errors(astar_cases), ERRORS, TOLERANCE,
          generate=generate_search),
    Suite("tta.episode", run_episode, recorded_with_domain_errors(episode_cases), ERRORS, TOLERANCE,
          generate=generate_episode),
]
