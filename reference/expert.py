"""D_expert and the data each TTA* cost term compares against: D_rel, the state set S, D_prog (Sec. III-B).

D_expert is a list of `ExpertSegment`s: one subtask's slice of an oracle
trajectory, with the observation before each of its actions. `ExpertIndex`
embeds the whole set once per run; scoring a candidate embeds only the
candidate's own texts. Selection rules (all decisions in docs/spec-notes.md,
"A* cost terms"):

- D_rel: the ``top_k`` segments ranked by the mean of sim(E(G), E(G_tau)) (G the
  subtask text) and sim(obs at the subtask's start, obs at the segment's start);
  ties by position in D_expert. Chosen once per subtask search.
- S: in D_rel, the observation before step t = |H_n| - 1 (the same trajectory
  length as the parent) and every observation before an occurrence of the
  candidate action (the same last action once it is taken).
- D_prog: every segment of D_expert containing the candidate action, classed by
  sim(E(G), E(G_tau)): similar (>= SIMILAR), dissimilar (< DISSIMILAR) or
  miscellaneous. C_key uses the similar class, else the miscellaneous one; the
  dissimilar class alone is no evidence.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from reference import costs
from reference.embedding import Embedder, Indexed, IndexedBlock, Vector, length

TOP_K = 8
SIMILAR = 0.6
DISSIMILAR = 0.3
RELEVANT_MEMO = 4096  # D_rel choices and vector lengths kept per index (a bound on memory, not on results)
_INSTANCE = re.compile(r"\s*\(\d+(?:\.\d+)?\)", re.ASCII)  # ASCII white space and digits, as the grammar (L1, C3, V2)
_WHITE = re.compile(r"\s+", re.ASCII)


def action_key(action: str) -> str:
    """A script line without instance ids: ``[Grab] <plate> (12)`` -> ``[Grab] <plate>``.

    Expert trajectories come from other scenes, so only classes and verbs can match.
    """
    return " ".join(part for part in _WHITE.split(_INSTANCE.sub("", action)) if part)


def history_text(actions: Sequence[str]) -> str:
    """The text E(.) embeds for an action history H: the action keys joined by '; '."""
    return "; ".join(action_key(a) for a in actions)


@dataclass(frozen=True)
class ExpertSegment:
    """One subtask of an expert trajectory.

    ``observations[t]`` is the observation text before ``actions[t]``; the list
    has one more entry than ``actions`` (the last is the state after the subtask).
    """

    goal: str
    subtask: str
    actions: tuple[str, ...]
    observations: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.observations) != len(self.actions) + 1:
            raise ValueError(f"expert segment {self.subtask!r}: need one observation more than actions")


@dataclass(frozen=True)
class Relevant:
    """D_rel for one subtask search: segment indices and their Eq. 4 weights."""

    indices: tuple[int, ...]
    goal_similarities: tuple[float, ...]
    weights: tuple[float, ...]


class ExpertIndex:
    """D_expert with every vector computed once (Sec. III-B: 'We construct D_expert ... use it only for cost estimation')."""

    def __init__(self, segments: Sequence[ExpertSegment], embedder: Embedder,
                 top_k: int = TOP_K, temperature: float = costs.TEMPERATURE, alpha: float = costs.ALPHA,
                 block: type = IndexedBlock) -> None:
        """``block`` compares a goal group's start observations with a query at once: `IndexedBlock`,
        one by one, or any class giving the same bits (the harness passes an array version)."""
        self.segments = tuple(segments)
        self.embedder = embedder
        self.top_k, self.temperature, self.alpha = top_k, temperature, alpha
        self.keys = [tuple(action_key(a) for a in s.actions) for s in self.segments]
        unique_goals = sorted({s.subtask for s in self.segments})
        by_text = dict(zip(unique_goals, (Indexed(v) for v in embedder.embed(unique_goals))))
        self.goal_vectors = [by_text[s.subtask] for s in self.segments]
        self.goal_groups = [(text, by_text[text], [i for i, s in enumerate(self.segments) if s.subtask == text])
                            for text in unique_goals]
        self.history_vectors = [Indexed(v) for v in embedder.embed([history_text(s.actions) for s in self.segments])]
        observation_vectors: dict[str, Indexed] = {}  # one vector per distinct text: similarities memoised by id
        self.state_vectors = [[observation_vectors.setdefault(o, Indexed(v)) for o, v in
                               zip(s.observations, embedder.embed(list(s.observations)))] for s in self.segments]
        # the start observations of each goal group's segments, compared with a subtask's start at once
        self.block = block
        self.start_blocks = [block([self.state_vectors[i][0] for i in members]) for _, _, members in self.goal_groups]
        self.containing: dict[str, list[int]] = {}  # action key -> segments that contain it, in D_expert order
        for i, keys in enumerate(self.keys):
            for key in sorted(set(keys)):
                self.containing.setdefault(key, []).append(i)
        # Memoised by the subtask text alone, which recurs across searches and episodes:
        self._goal_ranking: dict[str, list] = {}  # subtask -> goal groups by decreasing goal similarity
        self._key_cost: dict[tuple[str, str], float] = {}  # (subtask, action key) -> C_key (Eq. 9)
        self._state_sims: tuple[str, dict[int, float]] = ("", {})  # the last observation's sims, by vector id
        self._lengths: dict[str, float] = {}  # text -> |E(text)|
        self._relevant: dict[tuple, Relevant] = {}  # (subtask, start observation, K, T) -> D_rel; the
        # seeds of one task start their first subtask in the same observation

    def relevant(self, subtask: str, start_observation: str) -> Relevant:
        """D_rel (Eq. 3) and its weights (Eq. 4) for a subtask that starts in ``start_observation``."""
        memo = (subtask, start_observation, self.top_k, self.temperature)
        rel = self._relevant.get(memo)
        if rel is None:
            if len(self._relevant) >= RELEVANT_MEMO:
                self._relevant.clear()
            rel = self._relevant[memo] = self._rank_relevant(subtask, start_observation)
        return rel

    def _rank_relevant(self, subtask: str, start_observation: str) -> Relevant:
        goal_vec, obs_vec = self.embedder.embed([subtask, start_observation])
        goal_len, obs_len = self._length_of(subtask, goal_vec), self._length_of(start_observation, obs_vec)
        # Exact top-K by (goal + state) / 2, ties by index, without scoring every segment: visit segments
        # by decreasing goal similarity and stop once even a perfect state match could not enter the top K.
        by_goal = self._goal_ranking.get(subtask)
        if by_goal is None:
            by_goal = self._goal_ranking[subtask] = sorted(
                ((vec.sim(goal_vec, goal_len), members, block)
                 for (_, vec, members), block in zip(self.goal_groups, self.start_blocks)),
                key=lambda item: -item[0])
        ranked: list[tuple[float, int, float]] = []
        obs_array = self.block.as_query(obs_vec)
        for goal_sim, members, block in by_goal:
            if len(ranked) >= self.top_k and -(goal_sim + 1.0) / 2.0 > ranked[self.top_k - 1][0]:
                break
            ranked += [(-(goal_sim + state_sim) / 2.0, i, goal_sim)
                       for i, state_sim in zip(members, block.sims(obs_array, obs_len))]
            ranked.sort()
            del ranked[self.top_k:]
        chosen = ranked[: self.top_k]
        goal_sims = tuple(goal_sim for _, _, goal_sim in chosen)
        return Relevant(tuple(i for _, i, _ in chosen), goal_sims,
                        tuple(costs.softmax_weights(goal_sims, self.temperature)) if chosen else ())

    def _length_of(self, text: str, vector: Vector) -> float:
        """|E(text)|, computed once per text (subtasks and observations recur; E is deterministic)."""
        value = self._lengths.get(text)
        if value is None:
            if len(self._lengths) >= RELEVANT_MEMO:
                self._lengths.clear()
            value = self._lengths[text] = length(vector)
        return value

    def _similarities_to(self, observation: str) -> dict[int, float]:
        """sim(E(observation), v) of D_expert observation vectors v already computed, by id(v), for the
        last observation asked about."""
        if self._state_sims[0] != observation:
            self._state_sims = (observation, {})
        return self._state_sims[1]

    def state_set(self, rel: Relevant, parent_length: int, action: str) -> list[Indexed]:
        """S of Eq. 5: D_rel observations at the parent's trajectory length or before the same action."""
        key = action_key(action)
        out = []
        for i in rel.indices:
            for t, vector in enumerate(self.state_vectors[i][:-1]):
                if t == parent_length or self.keys[i][t] == key:
                    out.append(vector)
        return out

    def d_prog(self, subtask: str, action: str) -> tuple[list[tuple[str, ...]], str]:
        """D_prog of Eq. 9 for ``action``, reduced to the class that C_key uses, and that class's name."""
        goal_vec = self.embedder.embed([subtask])[0]
        goal_len = self._length_of(subtask, goal_vec)
        classes: dict[str, list[tuple[str, ...]]] = {"similar": [], "miscellaneous": [], "dissimilar": []}
        goal_sims: dict[int, float] = {}  # segments share goal vectors: compute each similarity once
        for i in self.containing.get(action_key(action), []):
            vec = self.goal_vectors[i]
            s = goal_sims.get(id(vec))
            if s is None:
                s = goal_sims[id(vec)] = vec.sim(goal_vec, goal_len)
            name = "similar" if s >= SIMILAR else "dissimilar" if s < DISSIMILAR else "miscellaneous"
            classes[name].append(self.keys[i])
        for name in ("similar", "miscellaneous"):
            if classes[name]:
                return classes[name], name
        return [], "none"

    def past_cost(self, rel: Relevant, history: Sequence[str], observation: str, action: str) -> tuple[float, float, float]:
        """(C_path, C_state, g) of Eq. 2-5 for the node that takes ``action`` after ``history`` in ``observation``.

        ``history`` is the subtask's actions so far (the parent's path), so
        H_n = history + [action]; ``observation`` is the parent's state, where the
        action would be taken (it is tried only when the node is popped).
        """
        h_vec, obs_vec = self.embedder.embed([history_text([*history, action]), observation])
        h_len, obs_len = length(h_vec), self._length_of(observation, obs_vec)
        path_sims = [self.history_vectors[i].sim(h_vec, h_len) for i in rel.indices]
        path = costs.c_path(path_sims, rel.weights)
        sims = self._similarities_to(observation)  # the k candidates of one expansion share the observation
        state_sims = []
        for s in self.state_set(rel, len(history), action):
            value = sims.get(id(s))
            if value is None:
                value = sims[id(s)] = s.sim(obs_vec, obs_len)
            state_sims.append(value)
        state = costs.c_state(state_sims)
        return path, state, costs.g(path, state, self.alpha)

    def future_cost(self, subtask: str, action: str, future_lengths: Sequence[int]) -> tuple[float, float, float]:
        """(C_action, C_key, h) of Eq. 6-9."""
        act = costs.c_action(future_lengths)
        memo = (subtask, action_key(action))  # C_key depends on the subtask and the action's key only
        key = self._key_cost.get(memo)
        if key is None:
            key = self._key_cost[memo] = costs.c_key(memo[1], self.d_prog(subtask, action)[0])
        return act, key, costs.h(act, key, self.alpha)

    def score(self, rel: Relevant, subtask: str, history: Sequence[str], observation: str,
              action: str, future_lengths: Sequence[int]) -> costs.Score:
        """f = g + h (Eq. 1): every term of TTA*'s evaluation."""
        path, state, past = self.past_cost(rel, history, observation, action)
        act, key, future = self.future_cost(subtask, action, future_lengths)
        return costs.Score(path, state, act, key, past, future, costs.f(past, future))
