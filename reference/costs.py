"""TTA* Eq. 1-9: the A* evaluation f(n) = g(n) + h(n) inside one subtask (Sec. III-B).

Each equation is one small function on plain numbers and vectors, defined in the
paper's order, Eq. 1 to Eq. 9; choosing the expert data they compare against
(D_rel, S, D_prog) is `reference.expert`'s job.
Lower is better for every cost. With similarities in [0, 1] (see
`reference.embedding.sim`) every term below lies in [0, 1] and f in [0, 2].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


# Defaults, each a decision recorded in docs/spec-notes.md ("A* cost defaults").
ALPHA = 0.5  # Eq. 2 and Eq. 6 share one alpha, as the paper writes both with the same symbol
TEMPERATURE = 0.1  # Eq. 4: T
NORM_SCALE = 8.0  # Eq. 8: the 8 in (x / 8)^3
EMPTY_STATE_SET_COST = 1.0  # Eq. 5 with S empty: no comparable expert state, no evidence of consistency
NO_KEY_EVIDENCE_COST = 1.0  # Eq. 9 with D_prog empty: an action no expert took is not a key action
NO_FUTURE_COST = 1.0  # Eq. 7 with no parseable future sequence: the remaining cost is unknown, so maximal


def f(past: float, future: float) -> float:
    """TTA* Eq. 1: f(n) = g(n) + h(n)."""
    return past + future


def g(path_cost: float, state_cost: float, alpha: float = ALPHA) -> float:
    """TTA* Eq. 2: g(n) = alpha * C_path + (1 - alpha) * C_state."""
    return alpha * path_cost + (1.0 - alpha) * state_cost


def c_path(similarities: Sequence[float], weights: Sequence[float]) -> float:
    """TTA* Eq. 3: C_path(H_n, G) = 1 - sum_i w_i * sim(E(H_n), E(H_tau_i)) over D_rel.

    ``similarities`` are sim(E(H_n), E(H_tau_i)) for the trajectories of D_rel and
    ``weights`` their Eq. 4 weights. An empty D_rel has no consistent path: C_path = 1.
    """
    if len(similarities) != len(weights):
        raise ValueError("c_path: one weight per expert trajectory")
    return 1.0 - math.fsum(w * s for w, s in zip(weights, similarities))


def softmax_weights(similarities: Sequence[float], temperature: float = TEMPERATURE) -> list[float]:
    """TTA* Eq. 4: w_i = Softmax(sim(E(G), E(G_tau_i)) / T) over D_rel.

    Computed with the maximum subtracted (exact same result, no overflow); equal
    similarities share the weight equally, so T -> 0 selects the most similar.
    """
    if temperature <= 0:
        raise ValueError(f"softmax_weights: the temperature must be positive, got {temperature!r}")
    if not similarities:
        return []
    top = max(similarities)
    exps = [math.exp((s - top) / temperature) for s in similarities]
    total = math.fsum(exps)
    return [e / total for e in exps]


def c_state(similarities: Sequence[float]) -> float:
    """TTA* Eq. 5: C_state(s_n, G) = 1 - max_{s_tau in S} sim(obs(s_n), obs(s_tau)); S empty gives 1.

    ``similarities`` are sim(obs(s_n), obs(s_tau)) for every s_tau in S.
    """
    if not similarities:
        return EMPTY_STATE_SET_COST
    return 1.0 - max(similarities)


def h(action_cost: float, key_cost: float, alpha: float = ALPHA) -> float:
    """TTA* Eq. 6: h(n) = alpha * C_action + (1 - alpha) * C_key."""
    return alpha * action_cost + (1.0 - alpha) * key_cost


def c_action(future_lengths: Sequence[int]) -> float:
    """TTA* Eq. 7: C_action = Norm((1/m) * sum_i |LLM(obs(s_n), a, G)|_i) over the m sampled futures.

    ``future_lengths`` are the lengths of the parseable samples; none parseable gives 1.
    """
    if not future_lengths:
        return NO_FUTURE_COST
    return norm(math.fsum(future_lengths) / len(future_lengths))


def norm(x: float) -> float:
    """TTA* Eq. 8: Norm(x) = 1 - exp(-(x / 8)^3) for a mean length x >= 0.

    Mathematically in [0, 1); in floating point it reaches 1.0 once exp underflows
    the last bit (x >= about 26, e.g. ``norm(27.0) == 1.0``), so the computed range is
    [0, 1]. Huge x gives 1.0 rather than an overflow; NaN and negative x are refused.
    """
    if not x >= 0:  # also refuses NaN
        raise ValueError(f"norm: a length must be a number >= 0, got {x!r}")
    try:
        cube = (x / NORM_SCALE) ** 3
    except OverflowError:  # x / 8 beyond about 5e102: exp(-cube) is 0 long before
        return 1.0
    return 1.0 - math.exp(-cube)


def key_position(action: str, trajectory: Sequence[str]) -> float:
    """index(a, tau) / |tau| of Eq. 9: the 1-based index of the last occurrence of ``action``, over the length."""
    for i in range(len(trajectory) - 1, -1, -1):
        if trajectory[i] == action:
            return (i + 1) / len(trajectory)
    raise ValueError(f"key_position: {action!r} does not occur in the trajectory")


def c_key(action: str, d_prog: Sequence[Sequence[str]]) -> float:
    """TTA* Eq. 9: C_key = 1 - (1/|D_prog|) * sum_{tau in D_prog} index(a, tau) / |tau|.

    ``d_prog`` are the expert trajectories (action keys) that contain ``action``;
    an action that is always last costs 0; an empty D_prog costs 1.
    """
    if not d_prog:
        return NO_KEY_EVIDENCE_COST
    return 1.0 - math.fsum(key_position(action, tau) for tau in d_prog) / len(d_prog)


@dataclass(frozen=True)
class Score:
    """Every term of one node's evaluation, for traces and vectors (None: not computed by this evaluation)."""

    c_path: float | None
    c_state: float | None
    c_action: float | None
    c_key: float | None
    g: float | None
    h: float | None
    f: float

    def as_dict(self) -> dict[str, float | None]:
        return {"c_path": self.c_path, "c_state": self.c_state, "c_action": self.c_action,
                "c_key": self.c_key, "g": self.g, "h": self.h, "f": self.f}
