"""Golden suites costs.* (TTA* Eq. 1-9, one suite per term, plus costs.score for the whole f(n)) and embedding.hashgram-v1."""

from __future__ import annotations

from reference import costs
from reference.embedding import HashGramEmbedder, sim
from reference.expert import ExpertIndex, ExpertSegment, action_key, history_text
from reference.golden import Case, Suite
from reference.parsing import parse_future
from reference.rng import seeded_rng

TOLERANCE = {"abs": 1e-9}
EMBEDDERS = {"hashgram-v1": HashGramEmbedder}


class CostInputError(ValueError):
    pass


def _get(data: dict, name: str, kind: type | tuple, where: str = "") -> object:
    if name not in data:
        raise CostInputError(f"missing field {where + name!r}")
    value = data[name]
    if kind is float:
        kind = (int, float)
    if not isinstance(value, kind) or isinstance(value, bool):
        raise CostInputError(f"field {where + name!r}: wrong type {type(value).__name__}")
    return value


def _embedder(data: dict):
    name = _get(data, "embedding", str)
    if name not in EMBEDDERS:
        raise CostInputError(f"field 'embedding': unknown embedder {name!r}; known: {', '.join(EMBEDDERS)}")
    return EMBEDDERS[name]()


def _strings(data: dict, name: str) -> list[str]:
    value = _get(data, name, list)
    if not all(isinstance(v, str) for v in value):
        raise CostInputError(f"field {name!r}: expected a list of strings")
    return value


def _checked(fn, *args):
    try:
        return fn(*args)
    except ValueError as exc:
        raise CostInputError(str(exc)) from None


# --------------------------------------------------------------------------- runners


def run_norm(data):
    return {"value": _checked(costs.norm, _get(data, "x", float))}


def run_softmax(data):
    sims = _get(data, "similarities", list)
    return {"weights": _checked(costs.softmax_weights, sims, _get(data, "temperature", float))}


def run_c_path(data):
    e = _embedder(data)
    relevant = _get(data, "relevant", list)
    goal_vec, history_vec = e.embed([_get(data, "goal", str), history_text(_strings(data, "history"))])
    goal_sims = [sim(goal_vec, e.embed([_get(r, "goal", str, "relevant[].")])[0]) for r in relevant]
    expert_vecs = [e.embed([history_text(_strings(r, "history"))])[0] for r in relevant]
    weights = _checked(costs.softmax_weights, goal_sims, _get(data, "temperature", float)) if relevant else []
    return {"goal_similarities": goal_sims, "weights": weights,
            "history_similarities": [sim(history_vec, v) for v in expert_vecs],
            "value": costs.c_path([sim(history_vec, v) for v in expert_vecs], weights)}


def run_c_state(data):
    e = _embedder(data)
    obs = e.embed([_get(data, "observation", str)])[0]
    return {"value": costs.c_state([sim(obs, s) for s in e.embed(_strings(data, "state_set"))])}


def run_g(data):
    return {"value": costs.g(_get(data, "c_path", float), _get(data, "c_state", float), _get(data, "alpha", float))}


def run_c_action(data):
    lengths = [n for n in (parse_future(t)[0] for t in _strings(data, "futures")) if n is not None]
    return {"lengths": lengths, "value": costs.c_action(lengths)}


def run_c_key(data):
    action = action_key(_get(data, "action", str))
    d_prog = [[action_key(a) for a in _strings({"t": t}, "t")] for t in _get(data, "d_prog", list)]
    return {"value": _checked(costs.c_key, action, d_prog)}


def run_h(data):
    return {"value": costs.h(_get(data, "c_action", float), _get(data, "c_key", float), _get(data, "alpha", float))}


def run_f(data):
    return {"value": costs.f(_get(data, "g", float), _get(data, "h", float))}


def run_score(data):
    config = _get(data, "config", dict)
    segments = []
    for i, seg in enumerate(_get(data, "expert", list)):
        where = f"expert[{i}]."
        segments.append(_checked(ExpertSegment, _get(seg, "goal", str, where), _get(seg, "subtask", str, where),
                                 tuple(_strings(seg, "actions")), tuple(_strings(seg, "observations"))))
    index = ExpertIndex(segments, _embedder(data), int(_get(config, "top_k", int, "config.")),
                        _get(config, "temperature", float, "config."), _get(config, "alpha", float, "config."))
    subtask, action = _get(data, "subtask", str), _get(data, "action", str)
    history = _strings(data, "history")
    rel = index.relevant(subtask, _get(data, "start_observation", str))
    lengths = _get(data, "future_lengths", list)
    score = index.score(rel, subtask, history, _get(data, "observation", str), action, lengths)
    return {"relevant": list(rel.indices), "weights": list(rel.weights),
            "state_set_size": len(index.state_set(rel, len(history), action)),
            "d_prog_class": index.d_prog(subtask, action)[1], **score.as_dict()}


def run_hashgram(data):
    return {"vectors": [list(v) for v in HashGramEmbedder().embed(_strings(data, "texts"))]}


# --------------------------------------------------------------------------- cases

EQ = {n: (f"TTA* Eq. {n}", q) for n, q in {
    1: "f(n) = g(n) + h(n)",
    2: "g(n) = alpha * C_path(H_n, G) + (1 - alpha) * C_state(s_n, G)",
    3: "C_path(H_n, G) = 1 - sum_{tau_i in D_rel} w_i * sim(E(H_n), E(H_tau_i))",
    4: "w_i = Softmax(sim(E(G), E(G_tau_i)) / T)",
    5: "C_state(s_n, G) = 1 - maxsim(obs(s_n), obs(s_tau))",
    6: "h(n) = alpha * C_action(s_n, a, G) + (1 - alpha) * C_key(a, G)",
    7: "C_action = Norm((1/m) * sum_{i=1}^m |LLM(obs(s_n), a, G)|_i)",
    8: "Norm(x) = 1 - e^{-(x/8)^3}",
    9: "C_key = 1 - (1/|D_prog|) * sum_{tau_i in D_prog} index(a, tau_i) / |tau_i|",
}.items()}

ACQUIRE = ["[Walk] <cabinet> (31)", "[Open] <cabinet> (31)", "[Grab] <plate> (62)"]
PLACE = ["[Walk] <dishwasher> (7)", "[Open] <dishwasher> (7)", "[PutIn] <plate> (62) <dishwasher> (7)"]
NAVIGATE = ["[Walk] <kitchen> (11)"]


def _cases(eq: int, rows: list[tuple[str, str, dict]]) -> list[Case]:
    return [Case(name, desc, *EQ[eq], data) for name, desc, data in rows]


def norm_cases():
    return _cases(8, [
        ("zero", "Norm(0) is 0", {"x": 0}),
        ("scale", "Norm(8) is 1 - 1/e", {"x": 8}),
        ("short", "a 2-step future", {"x": 2}),
        ("fractional", "a mean of 3.5 steps", {"x": 3.5}),
        ("long", "a 20-step future is nearly 1", {"x": 20}),
    ])


def softmax_cases():
    return _cases(4, [
        ("uniform", "equal similarities share the weight", {"similarities": [0.5, 0.5, 0.5], "temperature": 0.1}),
        ("sharp", "low T focuses on the best match", {"similarities": [0.9, 0.5, 0.1], "temperature": 0.05}),
        ("flat", "high T spreads the weight", {"similarities": [0.9, 0.5, 0.1], "temperature": 10.0}),
        ("single", "one trajectory takes all the weight", {"similarities": [0.3], "temperature": 0.1}),
        ("empty", "no trajectory, no weights", {"similarities": [], "temperature": 0.1}),
    ])


def c_path_cases():
    base = {"embedding": "hashgram-v1", "temperature": 0.1}
    return _cases(3, [
        ("matching-prefix", "the agent follows the first expert so far",
         {**base, "goal": "Acquire(plate, fridge)", "history": ACQUIRE[:1],
          "relevant": [{"goal": "Acquire(plate, cabinet)", "history": ACQUIRE}, {"goal": "Navigate(kitchen)", "history": NAVIGATE}]}),
        ("identical", "the history equals the only expert's", {**base, "goal": "Acquire(plate, cabinet)", "history": ACQUIRE,
                                                              "relevant": [{"goal": "Acquire(plate, cabinet)", "history": ACQUIRE}]}),
        ("unrelated", "nothing in common with the experts",
         {**base, "goal": "SwitchOn(tv)", "history": ["[SwitchOn] <tv> (90)"],
          "relevant": [{"goal": "Place(plate, dishwasher)", "history": PLACE}]}),
        ("empty-d-rel", "no relevant trajectory costs 1", {**base, "goal": "Navigate(kitchen)", "history": NAVIGATE, "relevant": []}),
        ("warm-temperature", "T = 1 weighs both experts", {**base, "temperature": 1.0, "goal": "Place(plate, dishwasher)",
                                                           "history": PLACE[:2],
                                                           "relevant": [{"goal": "Place(cup, dishwasher)", "history": PLACE},
                                                                        {"goal": "Acquire(plate, cabinet)", "history": ACQUIRE}]}),
    ])


def c_state_cases():
    base = {"embedding": "hashgram-v1"}
    return _cases(5, [
        ("best-match", "the closest expert state counts", {**base, "observation": "kitchen: cabinet (closed), fridge (closed)",
                                                           "state_set": ["kitchen: cabinet (open), plate", "bedroom: bed"]}),
        ("exact", "an identical state costs 0", {**base, "observation": "kitchen: fridge (open)", "state_set": ["kitchen: fridge (open)"]}),
        ("empty-set", "no comparable expert state costs 1", {**base, "observation": "kitchen", "state_set": []}),
        ("empty-observation", "an empty observation matches nothing", {**base, "observation": "", "state_set": ["kitchen"]}),
    ])


def g_cases():
    return _cases(2, [
        ("half", "alpha 0.5 averages", {"c_path": 0.2, "c_state": 0.6, "alpha": 0.5}),
        ("path-only", "alpha 1 keeps C_path", {"c_path": 0.2, "c_state": 0.6, "alpha": 1.0}),
        ("state-only", "alpha 0 keeps C_state", {"c_path": 0.2, "c_state": 0.6, "alpha": 0.0}),
    ])


def c_action_cases():
    return _cases(7, [
        ("two-samples", "the mean of two futures", {"futures": ["[Open] <fridge> (5)\n[Grab] <milk> (8)", "[Grab] <milk> (8)"]}),
        ("done", "DONE means nothing remains", {"futures": ["DONE", "DONE"]}),
        ("junk-sample-ignored", "an unparseable sample is left out", {"futures": ["no idea", "[Grab] <milk> (8)"]}),
        ("all-junk", "no parseable sample costs 1", {"futures": ["no idea", ""]}),
        ("long", "a long future is costly", {"futures": ["\n".join(["[Walk] <kitchen> (11)"] * 12)]}),
    ])


def c_key_cases():
    return _cases(9, [
        ("always-last", "an action that ends every trajectory costs 0", {"action": "[Grab] <plate> (1)", "d_prog": [ACQUIRE, ACQUIRE[1:]]}),
        ("first", "an action that starts a 3-step trajectory", {"action": "[Walk] <cabinet> (5)", "d_prog": [ACQUIRE]}),
        ("ids-ignored", "instance ids do not matter", {"action": "[Open] <cabinet> (999)", "d_prog": [ACQUIRE, PLACE[:1] + ACQUIRE[1:]]}),
        ("last-occurrence", "a repeated action counts where it last occurs",
         {"action": "[Walk] <kitchen> (1)", "d_prog": [NAVIGATE + ACQUIRE + NAVIGATE + PLACE]}),
        ("empty", "no trajectory with the action costs 1", {"action": "[Walk] <kitchen> (1)", "d_prog": []}),
    ])


def h_cases():
    return _cases(6, [
        ("half", "alpha 0.5 averages", {"c_action": 0.1, "c_key": 0.7, "alpha": 0.5}),
        ("action-only", "alpha 1 keeps C_action", {"c_action": 0.1, "c_key": 0.7, "alpha": 1.0}),
    ])


def f_cases():
    return _cases(1, [
        ("sum", "f adds g and h", {"g": 0.3, "h": 0.45}),
        ("zero", "a perfect node", {"g": 0.0, "h": 0.0}),
    ])


def _expert_set(rng, size):
    subtasks = [("Acquire(plate, cabinet)", ACQUIRE), ("Acquire(cup, fridge)",
                ["[Walk] <fridge> (4)", "[Open] <fridge> (4)", "[Grab] <cup> (9)"]),
                ("Place(plate, dishwasher)", PLACE), ("Navigate(kitchen)", NAVIGATE),
                ("SwitchOn(stove)", ["[Walk] <stove> (20)", "[SwitchOn] <stove> (20)"])]
    rooms = ["kitchen", "living_room", "bedroom"]
    out = []
    for _ in range(size):
        subtask, actions = rng.choice(subtasks)
        room = rng.choice(rooms)
        observations = [f"{room}: " + ", ".join(rng.sample(["cabinet", "fridge", "plate", "cup", "stove", "table"], 3))
                        for _ in range(len(actions) + 1)]
        out.append({"goal": "Put the plate in the dishwasher.", "subtask": subtask, "actions": actions,
                    "observations": observations})
    return out


def score_cases():
    cases = []
    for i in range(8):
        rng = seeded_rng(f"costs.score/random-{i:03d}")
        expert = _expert_set(rng, rng.randint(0, 7))
        pick = rng.choice([ACQUIRE, PLACE, NAVIGATE])
        depth = rng.randint(0, len(pick) - 1)
        data = {"embedding": "hashgram-v1", "config": {"top_k": rng.choice([1, 3, 8]), "temperature": 0.1, "alpha": 0.5},
                "expert": expert, "subtask": rng.choice(["Acquire(plate, fridge)", "Place(plate, dishwasher)", "Navigate(kitchen)"]),
                "start_observation": "kitchen: cabinet, fridge, table", "history": pick[:depth],
                "observation": "kitchen: cabinet, plate", "action": rng.choice(pick[depth:] + ["[Walk] <bathroom> (80)"]),
                "future_lengths": [rng.randint(0, 6) for _ in range(rng.randint(0, 3))]}
        cases.append(Case(f"random-{i:03d}", f"seeded random node {i:03d}", *EQ[1], data))
    return cases


def hashgram_cases():
    texts = [("empty", "the empty text is the zero vector", [""]),
             ("one-letter", "a one-letter word", ["a"]),
             ("subtask", "a subtask text", ["Acquire(plate, fridge)"]),
             ("script-line", "a script line with ids", ["[PutIn] <plate> (12) <dishwasher> (7)"]),
             ("history", "an action history", ["[Walk] <kitchen>; [Open] <fridge>; [Grab] <milk>"]),
             ("case-and-punctuation", "case and punctuation do not matter", ["Open THE fridge!!", "open the fridge"]),
             ("non-ascii", "non-ASCII characters separate words", ["Küche öffnen"]),
             ("observation", "an observation text", ["You are in the kitchen. You see: cabinet (closed), fridge (open), plate."])]
    return [Case(name, desc, "TTA* Eq. 3 E(.)", "E(.) is the semantic embedding model and sim(.) is the cosine similarity.",
                 {"texts": t}) for name, desc, t in texts]


SUITES = [
    Suite("costs.c_action", run_c_action, c_action_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.c_key", run_c_key, c_key_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.c_path", run_c_path, c_path_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.c_state", run_c_state, c_state_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.f", run_f, f_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.g", run_g, g_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.h", run_h, h_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.norm", run_norm, norm_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.score", run_score, score_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("costs.softmax_weights", run_softmax, softmax_cases, (CostInputError, TypeError), TOLERANCE),
    Suite("embedding.hashgram-v1", run_hashgram, hashgram_cases, (CostInputError, TypeError), TOLERANCE),
]
