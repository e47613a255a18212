"""Golden suites costs.* (TTA* Eq. 1-9, one suite per term, plus costs.score for the whole f(n)) and embedding.hashgram-v1."""

from __future__ import annotations

from reference import costs
from reference.embedding import HashGramEmbedder, sim
from reference.expert import ExpertIndex, ExpertSegment, action_key, history_text
from reference.golden.vectors import Case, Suite, with_domain_errors
from reference.parsing import parse_future
from reference.rng import seeded_rng

TOLERANCE = {"abs": 1e-9}
EMBEDDERS = {"hashgram-v1": HashGramEmbedder}


class CostInputError(ValueError):
    pass


def _get(data: dict, name: str, kind: type | tuple, where: str = "") -> object:
    if not isinstance(data, dict):
        raise CostInputError(f"field {where.rstrip('.') or 'input'!r}: expected an object")
    if name not in data:
        raise CostInputError(f"missing field {where + name!r}")
    value = data[name]
    if kind is float:
        kind = (int, float)
    if not isinstance(value, kind) or isinstance(value, bool):
        raise CostInputError(f"field {where + name!r}: wrong type {type(value).__name__}")
    return value


def _number(data: dict, name: str, low: float, high: float, where: str = "", low_open: bool = False) -> float:
    """A number in [low, high] (or (low, high] with ``low_open``), as a float; anything else is out of the domain."""
    value = _get(data, name, float, where)
    try:
        value = float(value)
    except OverflowError:
        raise CostInputError(f"field {where + name!r}: {value} is too large for a double") from None
    if not (low < value if low_open else low <= value) or not value <= high:
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}]"
        raise CostInputError(f"field {where + name!r}: {value!r} is outside {interval}")
    return value


def _numbers(data: dict, name: str, low: float, high: float) -> list[float]:
    values = _get(data, name, list)
    return [_number({f"{name}[{i}]": v}, f"{name}[{i}]", low, high) for i, v in enumerate(values)]


def _unit(data: dict, name: str, where: str = "") -> float:
    """A cost term or alpha: a number in [0, 1]."""
    return _number(data, name, 0.0, 1.0, where)


def _temperature(data: dict, name: str = "temperature", where: str = "") -> float:
    return _number(data, name, 0.0, float("inf"), where, low_open=True)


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
    return {"value": costs.norm(_number(data, "x", 0.0, float("inf")))}


def run_softmax(data):
    sims = _numbers(data, "similarities", 0.0, 1.0)
    return {"weights": costs.softmax_weights(sims, _temperature(data))}


def run_c_path(data):
    e = _embedder(data)
    relevant = _get(data, "relevant", list)
    goal_vec, history_vec = e.embed([_get(data, "goal", str), history_text(_strings(data, "history"))])
    goal_sims = [sim(goal_vec, e.embed([_get(r, "goal", str, "relevant[].")])[0]) for r in relevant]
    expert_vecs = [e.embed([history_text(_strings(r, "history"))])[0] for r in relevant]
    weights = costs.softmax_weights(goal_sims, _temperature(data))
    return {"goal_similarities": goal_sims, "weights": weights,
            "history_similarities": [sim(history_vec, v) for v in expert_vecs],
            "value": costs.c_path([sim(history_vec, v) for v in expert_vecs], weights)}


def run_c_state(data):
    e = _embedder(data)
    obs = e.embed([_get(data, "observation", str)])[0]
    return {"value": costs.c_state([sim(obs, s) for s in e.embed(_strings(data, "state_set"))])}


def run_g(data):
    return {"value": costs.g(_unit(data, "c_path"), _unit(data, "c_state"), _unit(data, "alpha"))}


def run_c_action(data):
    lengths = [n for n in (parse_future(t)[0] for t in _strings(data, "futures")) if n is not None]
    return {"lengths": lengths, "value": costs.c_action(lengths)}


def run_c_key(data):
    action = action_key(_get(data, "action", str))
    d_prog = [[action_key(a) for a in _strings({f"d_prog[{i}]": t}, f"d_prog[{i}]")]
              for i, t in enumerate(_get(data, "d_prog", list))]
    for i, trajectory in enumerate(d_prog):
        if action not in trajectory:
            raise CostInputError(f"field 'd_prog[{i}]': D_prog holds only trajectories that contain the action")
    return {"value": costs.c_key(action, d_prog)}


def run_h(data):
    return {"value": costs.h(_unit(data, "c_action"), _unit(data, "c_key"), _unit(data, "alpha"))}


def run_f(data):
    return {"value": costs.f(_unit(data, "g"), _unit(data, "h"))}


def run_score(data):
    config = _get(data, "config", dict)
    segments = []
    for i, seg in enumerate(_get(data, "expert", list)):
        where = f"expert[{i}]."
        segments.append(_checked(ExpertSegment, _get(seg, "goal", str, where), _get(seg, "subtask", str, where),
                                 tuple(_strings(seg, "actions")), tuple(_strings(seg, "observations"))))
    top_k = _get(config, "top_k", int, "config.")
    if top_k < 1:
        raise CostInputError(f"field 'config.top_k': must be >= 1, got {top_k}")
    index = ExpertIndex(segments, _embedder(data), top_k, _temperature(config, "temperature", "config."),
                        _unit(config, "alpha", "config."))
    subtask, action = _get(data, "subtask", str), _get(data, "action", str)
    history = _strings(data, "history")
    rel = index.relevant(subtask, _get(data, "start_observation", str))
    lengths = _get(data, "future_lengths", list)
    if not all(isinstance(n, int) and not isinstance(n, bool) and 0 <= n <= 10**6 for n in lengths):
        raise CostInputError("field 'future_lengths': expected whole numbers in [0, 1000000]")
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


def _segment(subtask, actions):
    return {"goal": "Put the plate in the dishwasher.", "subtask": subtask, "actions": actions,
            "observations": [f"kitchen: step {t}" for t in range(len(actions) + 1)]}


def _edge_input(expert, history, action, top_k=8):
    return {"embedding": "hashgram-v1", "config": {"top_k": top_k, "temperature": 0.1, "alpha": 0.5},
            "expert": expert, "subtask": "Acquire(plate, cabinet)", "start_observation": "kitchen: step 0",
            "history": history, "observation": "kitchen: step 1", "action": action, "future_lengths": [2]}


def score_edge_cases():
    """The state set S (C5): t < |actions|, either condition, a t meeting both counts once, no de-duplication."""
    two = _segment("Acquire(plate, cabinet)", ACQUIRE[:2])
    triple = _segment("Acquire(plate, cabinet)", [ACQUIRE[0]] * 3)
    return [
        ("state-set-never-the-last-observation", "|H_parent| = |actions|: the observation after the last action is not in S",
         _edge_input([two], ACQUIRE[:2], "[Grab] <plate> (62)")),
        ("state-set-both-conditions-count-once", "a step with the same length and the same action is in S once",
         _edge_input([two], ACQUIRE[:1], ACQUIRE[1])),
        ("state-set-keeps-duplicates", "equal steps and equal segments are all in S",
         _edge_input([triple, triple], [], ACQUIRE[0])),
        ("state-set-same-action-any-step", "the same action at any step adds its observation",
         _edge_input([two], [], ACQUIRE[1])),
        ("state-set-empty-d-rel", "no expert segment: S is empty and C_state is 1", _edge_input([], [], ACQUIRE[0])),
        ("d-prog-miscellaneous-class", "no similar segment contains the action: the miscellaneous class is used",
         _edge_input([_segment("Acquire(cup, fridge)", ["[Open] <dishwasher> (7)", ACQUIRE[0]])], [], ACQUIRE[0])),
    ]


def score_cases():
    cases = [Case(name, desc, *EQ[1], data) for name, desc, data in score_edge_cases()]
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


# --------------------------------------------------------------------------- inputs outside the domain

OUT_OF_DOMAIN = {
    "costs.norm": [("negative-length", "a negative mean length", {"x": -1}),
                   ("unknown-field", "every suite refuses a field it does not define", {"x": 1, "y": 2})],
    "costs.softmax_weights": [
        ("zero-temperature", "T must be positive", {"similarities": [0.5], "temperature": 0}),
        ("similarity-above-one", "similarities lie in [0, 1]", {"similarities": [1.5, 0.2], "temperature": 0.1}),
    ],
    "costs.c_path": [("zero-temperature", "T must be positive", {
        "embedding": "hashgram-v1", "temperature": 0, "goal": "Navigate(kitchen)", "history": NAVIGATE,
        "relevant": [{"goal": "Navigate(kitchen)", "history": NAVIGATE}]})],
    "costs.c_state": [("state-set-not-texts", "the state set holds observation texts",
                       {"embedding": "hashgram-v1", "observation": "kitchen", "state_set": [1]})],
    "costs.g": [("alpha-above-one", "alpha lies in [0, 1]", {"c_path": 0.2, "c_state": 0.6, "alpha": 1.5})],
    "costs.c_action": [("futures-not-a-list", "futures are a list of texts", {"futures": "DONE"})],
    "costs.c_key": [("action-missing", "every D_prog trajectory contains the action",
                     {"action": "[Grab] <cup> (1)", "d_prog": [ACQUIRE]})],
    "costs.h": [("cost-below-zero", "cost terms lie in [0, 1]", {"c_action": 0.1, "c_key": -0.1, "alpha": 0.5})],
    "costs.f": [("h-above-one", "h lies in [0, 1]", {"g": 0.3, "h": 1.2})],
    "costs.score": [("top-k-zero", "D_rel needs K >= 1", {
        "embedding": "hashgram-v1", "config": {"top_k": 0, "temperature": 0.1, "alpha": 0.5}, "expert": [],
        "subtask": "Navigate(kitchen)", "start_observation": "kitchen", "history": [], "observation": "kitchen",
        "action": "[Walk] <kitchen> (1)", "future_lengths": []})],
    "embedding.hashgram-v1": [("texts-not-strings", "only texts are embedded", {"texts": ["a", 2]})],
}


# --------------------------------------------------------------------------- random valid inputs (lhref golden gen)

SUBTASKS = ["Acquire(plate, cabinet)", "Acquire(cup, fridge)", "Place(plate, dishwasher)", "Navigate(kitchen)",
            "SwitchOn(stove)", "Open(fridge)"]
TRAJECTORIES = [ACQUIRE, PLACE, NAVIGATE, ["[Walk] <stove> (20)", "[SwitchOn] <stove> (20)"],
                ["[Walk] <fridge> (4)", "[Open] <fridge> (4)", "[Grab] <cup> (9)"]]
WORDS = ["kitchen", "fridge", "plate", "cup", "open", "closed", "Küche", "the", "table", "(12)", "<plate>", ";", ""]


def _text(rng) -> str:
    return " ".join(rng.choice(WORDS) for _ in range(rng.randint(0, 8)))


def _observation(rng) -> str:
    return f"{rng.choice(['kitchen', 'bedroom', 'living_room'])}: " + ", ".join(
        rng.sample(["cabinet", "fridge (open)", "fridge (closed)", "plate", "cup", "stove", "table"], rng.randint(0, 4)))


def _similarity(rng) -> float:
    return rng.choice([0.0, 1.0, 0.5, rng.random(), rng.random()])


def _temperature_value(rng) -> float:
    return rng.choice([0.1, 0.05, 1.0, 10.0, rng.uniform(0.01, 5.0)])


def _history(rng) -> list[str]:
    trajectory = rng.choice(TRAJECTORIES)
    return trajectory[: rng.randint(0, len(trajectory))]


def _future(rng) -> str:
    lines = []
    for _ in range(rng.randint(0, 5)):
        roll = rng.random()
        lines.append(rng.choice(rng.choice(TRAJECTORIES)) if roll < 0.6 else
                     rng.choice(["DONE", "done.", "no idea", "", "  ", "- DONE"]))
    return rng.choice(["\n", "\r\n"]).join(lines)


GENERATORS = {
    "costs.norm": lambda rng: {"x": rng.choice([rng.randint(0, 30), rng.uniform(0, 40), 0, 8])},
    "costs.softmax_weights": lambda rng: {"similarities": [_similarity(rng) for _ in range(rng.randint(0, 6))],
                                          "temperature": _temperature_value(rng)},
    "costs.c_path": lambda rng: {"embedding": "hashgram-v1", "goal": rng.choice(SUBTASKS), "history": _history(rng),
                                 "temperature": _temperature_value(rng),
                                 "relevant": [{"goal": rng.choice(SUBTASKS), "history": rng.choice(TRAJECTORIES)}
                                              for _ in range(rng.randint(0, 4))]},
    "costs.c_state": lambda rng: {"embedding": "hashgram-v1", "observation": _observation(rng),
                                  "state_set": [_observation(rng) for _ in range(rng.randint(0, 4))]},
    "costs.g": lambda rng: {"c_path": rng.random(), "c_state": rng.random(), "alpha": rng.choice([0.5, 0, 1, rng.random()])},
    "costs.c_action": lambda rng: {"futures": [_future(rng) for _ in range(rng.randint(0, 4))]},
    "costs.h": lambda rng: {"c_action": rng.random(), "c_key": rng.random(), "alpha": rng.choice([0.5, 0, 1, rng.random()])},
    "costs.f": lambda rng: {"g": rng.random(), "h": rng.random()},
    "embedding.hashgram-v1": lambda rng: {"texts": [_text(rng) for _ in range(rng.randint(1, 3))]},
}


def _c_key_input(rng) -> dict:
    action = rng.choice(rng.choice(TRAJECTORIES))
    d_prog = []
    for _ in range(rng.randint(0, 4)):
        trajectory = list(rng.choice(TRAJECTORIES))
        if action not in trajectory:
            trajectory.insert(rng.randint(0, len(trajectory)), action)
        d_prog.append(trajectory)
    return {"action": action.replace("(", f"({rng.randint(1, 99)}") if rng.random() < 0.3 else action,
            "d_prog": d_prog}


def _score_input(rng) -> dict:
    pick = rng.choice(TRAJECTORIES)
    depth = rng.randint(0, len(pick) - 1)
    return {"embedding": "hashgram-v1",
            "config": {"top_k": rng.choice([1, 3, 8]), "temperature": _temperature_value(rng),
                       "alpha": rng.choice([0.5, rng.random()])},
            "expert": _expert_set(rng, rng.randint(0, 7)), "subtask": rng.choice(SUBTASKS),
            "start_observation": _observation(rng), "history": pick[:depth], "observation": _observation(rng),
            "action": rng.choice(pick[depth:] + ["[Walk] <bathroom> (80)"]),
            "future_lengths": [rng.randint(0, 6) for _ in range(rng.randint(0, 3))]}


GENERATORS["costs.c_key"] = _c_key_input
GENERATORS["costs.score"] = _score_input

ERRORS = (CostInputError, TypeError)
RUNS = [("costs.c_action", run_c_action, c_action_cases), ("costs.c_key", run_c_key, c_key_cases),
        ("costs.c_path", run_c_path, c_path_cases), ("costs.c_state", run_c_state, c_state_cases),
        ("costs.f", run_f, f_cases), ("costs.g", run_g, g_cases), ("costs.h", run_h, h_cases),
        ("costs.norm", run_norm, norm_cases), ("costs.score", run_score, score_cases),
        ("costs.softmax_weights", run_softmax, softmax_cases),
        ("embedding.hashgram-v1", run_hashgram, hashgram_cases)]
FIELDS = {"costs.c_action": ("futures",), "costs.c_key": ("action", "d_prog"),
          "costs.c_path": ("embedding", "goal", "history", "relevant", "temperature"),
          "costs.c_state": ("embedding", "observation", "state_set"), "costs.f": ("g", "h"),
          "costs.g": ("alpha", "c_path", "c_state"), "costs.h": ("alpha", "c_action", "c_key"), "costs.norm": ("x",),
          "costs.score": ("action", "config", "embedding", "expert", "future_lengths", "history", "observation",
                          "start_observation", "subtask"),
          "costs.softmax_weights": ("similarities", "temperature"), "embedding.hashgram-v1": ("texts",)}
SUITES = [Suite(name, run, with_domain_errors(cases, OUT_OF_DOMAIN[name]), ERRORS, TOLERANCE,
                generate=GENERATORS[name], fields=FIELDS[name])
          for name, run, cases in RUNS]
