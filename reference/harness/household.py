"""The household world behind the TTA* agent's protocol, the task fixtures, and D_expert.

`AgentWorld` adapts `worlds.household.HouseholdWorld` to `reference.tta.HouseholdWorld`:
the agent's observation text is the world's partial observation plus the apartment's room
list (``rooms: kitchen (2); ...``): a VirtualHome agent knows the rooms and their ids, never
their contents (docs/spec-notes.md, "G3").
"""

from __future__ import annotations

from functools import lru_cache

from reference.embedding import HashGramEmbedder
from reference.expert import ExpertIndex, ExpertSegment
from reference.harness.numpy_block import NumpyBlock
from worlds.household.errors import HouseholdError
from worlds.household.fixtures import known_split, load_expert, load_tasks
from worlds.household.subtasks import parse_subtask
from worlds.household.tasks import task_world


class AgentWorld:
    def __init__(self, world) -> None:
        self.world = world
        graph = world.initial.graph
        rooms = sorted((graph.nodes[r].class_name, r) for r in graph.rooms)
        self.rooms_line = "rooms: " + "; ".join(f"{name} ({i})" for name, i in rooms)
        self._texts: dict = {}
        self._subtasks: dict = {}  # subtask text -> parsed subtask or the error text (searches re-check the same ones)

    def _observe(self, state):
        """(observation text with the rooms line, observation data), computed once per state."""
        seen = self._texts.get(state)
        if seen is None:
            obs = self.world.observe(state)
            seen = self._texts[state] = (obs.text + "\n" + self.rooms_line, obs.data)
        return seen

    def observation_text(self, state) -> str:
        return self._observe(state)[0]

    def attempt(self, state, action: str):
        return self.world.attempt(state, action)

    def subtask_done(self, state, subtask: str) -> bool:
        """TTA*'s termination condition of ``subtask``, evaluated on what the agent observes in ``state``."""
        parsed = self._subtasks.get(subtask) if isinstance(subtask, str) else None
        if parsed is None:
            try:
                parsed = parse_subtask(subtask)
            except HouseholdError as exc:
                parsed = str(exc)
            if isinstance(subtask, str):
                self._subtasks[subtask] = parsed
        if isinstance(parsed, str):
            raise ValueError(parsed)
        return observed_subtask_done(self._observe(state)[1], parsed)

    def goal_status(self, state) -> tuple[int, int]:
        status = self.world.goal_status(state)
        satisfied = sum(min(s, r) for s, r in zip(status.satisfied, status.required))
        return satisfied, sum(status.required)


def _matches(ref, item: dict) -> bool:
    return item["class_name"] == ref.class_name and (ref.node_id is None or item["id"] == ref.node_id)


def observed_subtask_done(obs: dict, subtask) -> bool:
    """The termination conditions of `worlds.household.subtasks.subtask_done`, read from the partial
    observation only (TTA* Sec. III-A: "checked against the current environment state"; here, the
    state as the agent observes it):
    - Navigate(room): the observed room is it; Navigate(object): the agent is close to one it sees.
    - Acquire(obj[, loc]): it holds one.
    - Place(obj, target): it sees one, not held, on or inside a target it sees.
    - Open/Close/SwitchOn/SwitchOff(obj): one it is close to shows OPEN / CLOSED / ON / OFF.
    """
    kind, args = subtask.kind, subtask.args
    visible = obs["visible"]
    close = set(obs["close"])
    if kind == "Navigate":
        room = obs["room"]
        if room is not None and _matches(args[0], room):
            return True
        return any(_matches(args[0], v) and v["id"] in close for v in visible) or \
            any(_matches(args[0], h) for h in obs["holding"])
    if kind == "Acquire":
        return any(_matches(args[0], h) for h in obs["holding"])
    if kind == "Place":
        targets = {v["id"] for v in visible if _matches(args[1], v)}
        return any(_matches(args[0], v) and any(rel in ("ON", "INSIDE") and other in targets
                                                for rel, other in v["placement"]) for v in visible)
    wanted = {"Open": "OPEN", "Close": "CLOSED", "SwitchOn": "ON", "SwitchOff": "OFF"}[kind]
    return any(_matches(args[0], v) and wanted in v["states"] and v["id"] in close for v in visible)


class TaskError(ValueError):
    """No such split, difficulty or task index."""


@lru_cache(maxsize=None)
def tasks(split: str, difficulty: str) -> tuple[dict, ...]:
    if not known_split(split, difficulty):
        raise TaskError(f"unknown split {split!r} / difficulty {difficulty!r}")
    return tuple(load_tasks(split, difficulty))


def task(split: str, difficulty: str, index: int) -> dict:
    pool = tasks(split, difficulty)
    if not 0 <= index < len(pool):
        raise TaskError(f"task index {index} is out of range: {split}/{difficulty} has {len(pool)} tasks (0-{len(pool) - 1})")
    return pool[index]


def agent_world(record: dict) -> tuple[AgentWorld, object]:
    world = task_world(record)
    return AgentWorld(world), world.reset()


def _observations(record: dict) -> list[str]:
    """The observation before each action of an expert trajectory, and after its last."""
    return [record["initial_observation"]] + [s["observation"] for s in record["steps"]]


def expert_segments(records: list[dict]) -> list[ExpertSegment]:
    """D_expert as per-subtask segments with the observation before each action (docs/spec-notes.md C1)."""
    out = []
    for record in records:
        observations = _observations(record)
        actions = [s["action"] for s in record["steps"]]
        for seg in record["segments"]:
            start, end = seg["start"], seg["end"]
            out.append(ExpertSegment(record["goal_text"], seg["subtask"], tuple(actions[start:end]),
                                     tuple(observations[start:end + 1])))
    return out


EMBEDDINGS = ("hashgram-v1", "all-MiniLM-L6-v2")


@lru_cache(maxsize=None)
def expert_index(embedding: str = "hashgram-v1") -> ExpertIndex:
    """D_expert embedded once per process (TTA* Sec. IV-A: 550 oracle trajectories of the training split)."""
    if embedding == "hashgram-v1":
        embedder = HashGramEmbedder()
    elif embedding == "all-MiniLM-L6-v2":
        from llm_stub.minilm import MiniLMEmbedder

        embedder = MiniLMEmbedder()
    else:
        raise TaskError(f"unknown embedding {embedding!r}; known: {', '.join(EMBEDDINGS)}")
    return ExpertIndex(expert_segments(load_expert()), embedder, block=NumpyBlock)


def whole_trajectories(records: list[dict]) -> list[ExpertSegment]:
    """D_expert unsegmented, for the global search: each trajectory one segment whose goal is the task's goal text."""
    return [ExpertSegment(r["goal_text"], r["goal_text"], tuple(s["action"] for s in r["steps"]),
                          tuple(_observations(r))) for r in records]


@lru_cache(maxsize=1)
def global_expert_index() -> ExpertIndex:
    return ExpertIndex(whole_trajectories(load_expert()), HashGramEmbedder(), block=NumpyBlock)
