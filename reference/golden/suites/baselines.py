"""Golden suites baselines.cot, baselines.progprompt, baselines.llm_mcts, baselines.llm_mcts_oracle: whole
baseline episodes (TTA* Sec. IV-B).

Each input carries the goal, the seed, the method's configuration, the per-task budget, and the
LLM and world transcripts (`reference.harness.transcripts`) recorded from the household world
with the scripted LLM, so a port replays an episode without our stub or world; LLM-MCTS's input
also carries its belief-world transcript (`reference.harness.belief_transcripts`). Fields:
fixtures/golden/README.md ("Baselines of TTA* Table I").
"""

from __future__ import annotations

from reference.baselines.cot import CoTConfig, run_cot
from reference.baselines.episode import Budget
from reference.baselines.llm_mcts import MCTSConfig as BeliefMCTSConfig
from reference.baselines.llm_mcts import run_llm_mcts
from reference.baselines.llm_mcts_oracle import MCTSConfig, run_llm_mcts_oracle
from reference.baselines.progprompt import ProgPromptConfig, run_progprompt
from reference.golden.vectors import Case, Suite
from reference.harness.belief_transcripts import TranscriptSimulator
from reference.golden.domain import INTEGER, TEXT, check
from reference.golden.suites._transcript_domain import check_transcripts
from reference.harness.transcripts import TranscriptError, TranscriptWorld, transcript_llm
from reference.llm import LLMError, LLMResponse

TOLERANCE = {"abs": 1e-9}
METHODS = {
    "cot": (run_cot, CoTConfig, ("Wei et al. 2022; TTA* Sec. IV-B",
                                 "When execution fails, CoT regenerates the full plan")),
    "progprompt": (run_progprompt, ProgPromptConfig, ("Singh et al. 2023; TTA* Sec. IV-B",
                                                      "ProgPrompt replans from the failure point.")),
    "llm_mcts": (run_llm_mcts, BeliefMCTSConfig, ("Zhao et al. 2023 Sec. 4; TTA* Sec. IV-B",
                                                  "LLM-MCTS, a tree-search-based method, also performs holistic replanning.")),
    "llm_mcts_oracle": (run_llm_mcts_oracle, MCTSConfig, ("Zhao et al. 2023; TTA* Sec. IV-B",
                                            "LLM-MCTS, a tree-search-based method, also performs holistic replanning.")),
}
EXPECTED = ("success", "gcr", "exec", "actions", "tried", "valid", "llm_calls", "expansions", "reason", "trace",
            "final_state")
SIMULATED = ("llm_mcts",)  # methods that simulate on belief worlds: their input carries a `belief` transcript
TASKS = [("base", "simple", 0), ("base", "simple", 7), ("base", "hard", 1), ("base", "hard", 20),
         ("novel_object", "simple", 2), ("novel_scene", "hard", 3), ("novel_task", "hard", 0),
         ("novel_composition", "hard", 1)]


def runner(method: str):
    run, config_type, _ = METHODS[method]

    def run_case(data: dict) -> dict:
        check(data.get("goal"), TEXT, "goal")
        check(data.get("seed"), INTEGER, "seed")
        check_transcripts(data)
        try:
            config, budget = config_type(**data["config"]), Budget(**data["budget"])
        except (KeyError, TypeError) as exc:
            raise TranscriptError(f"config or budget: malformed ({exc})") from None
        extra = {"simulator": TranscriptSimulator(data.get("belief"))} if method in SIMULATED else {}
        result = run(data["goal"], TranscriptWorld(data["world"]), 0, transcript_llm(data["llm"]), data["seed"],
                     config, budget, **extra)
        return {key: result[key] for key in EXPECTED}
    return run_case


def record(method: str, split: str, difficulty: str, index: int, config=None, budget: Budget | None = None,
           garble_rng=None) -> tuple[dict, dict]:
    """One episode of ``method`` on a household task with the scripted LLM, as a case input (``config`` and
    ``budget``: the method's defaults unless given; ``garble_rng``: some answers unreadable, `_Garbled`)."""
    from llm_stub.household import ScriptedHouseholdLLM
    from reference.harness import household
    from reference.harness.belief_transcripts import RecordingSimulator
    from reference.harness.belief_world import BeliefSimulator
    from reference.harness.transcripts import RecordingLLM, RecordingWorld

    run, config_type, _ = METHODS[method]
    task_record = household.task(split, difficulty, index)
    agent_world, start = household.agent_world(task_record)
    model = ScriptedHouseholdLLM() if garble_rng is None else _Garbled(ScriptedHouseholdLLM(), garble_rng)
    world, llm = RecordingWorld(agent_world, start), RecordingLLM(model)
    config, budget = config or config_type(), budget or Budget()
    simulator = RecordingSimulator(BeliefSimulator()) if method in SIMULATED else None
    run(task_record["goal_text"], world, start, llm, 0, config, budget, **({"simulator": simulator} if simulator else {}))
    data = {"goal": task_record["goal_text"], "seed": 0, "config": config.as_dict(), "budget": budget.as_dict(),
            "llm": llm.calls, "world": world.transcript}
    if simulator:  # the worlds the agent sampled from its belief, so a port replays them without our simulator
        data["belief"] = simulator.transcript
    return task_record, data


def cases(method: str):
    def make() -> list[Case]:
        _, _, (ref, quote) = METHODS[method]
        out = []
        for split, difficulty, index in TASKS:
            task_record, data = record(method, split, difficulty, index)
            out.append(Case(f"{split}-{difficulty}-{index:04d}", f"{method} on {task_record['id']}", ref, quote, data))
        return out
    return make


class _Garbled:
    """The scripted LLM, but each answer is, with probability 1/3, prose no parser reads: plans with no script
    line, no proposal, no goal condition, no belief. Random episodes then end for the reasons a model's bad
    output causes (nothing proposed, the goal judged done on no condition, plans that finish at once)."""

    TEXT = "I am not sure what to do here."

    def __init__(self, inner, rng) -> None:
        self.inner, self.rng = inner, rng

    def complete(self, request):
        response = self.inner.complete(request)
        if self.rng.random() < 1 / 3:
            return LLMResponse(tuple(self.TEXT for _ in response.texts))
        return response


def random_config(method: str, rng):
    """A random configuration of ``method``: replans 0-3 (CoT, ProgPrompt); simulations 1-6, candidates 1-4,
    PUCT constant, max_steps 1-40 (both LLM-MCTS); the sampling temperature. The defaults in a third of the
    episodes: small searches seldom reach the goal."""
    if rng.random() < 1 / 3:
        return METHODS[method][1]()
    if method in ("cot", "progprompt"):
        return METHODS[method][1](max_replans=rng.randint(0, 3), temperature=rng.choice([0.0, 0.7, 1.0]))
    return METHODS[method][1](simulations=rng.randint(1, 6), c_puct=rng.choice([0.5, 1.0, 2.0]),
                              candidates=rng.randint(1, 4), temperature=rng.choice([0.0, 0.8, 1.0]),
                              max_steps=rng.choice([1, 5, 40, 40]))


def random_budget(rng) -> Budget:
    """Per-task budgets: the defaults in half the episodes (so that some reach the goal), else each count
    from 1 (spent at the first call, action or expansion) to the default."""
    if rng.random() < 0.5:
        return Budget()
    return Budget(llm_calls=rng.choice([1, 2, 3, 8, 400]), actions=rng.choice([1, 3, 10, 400]),
                  expansions=rng.choice([1, 3, 10, 400]))


def generator(method: str):
    """Random valid inputs: a fresh recorded episode on a random task of the recorded pools, under a random
    configuration and budget, with unreadable answers in about a third of the episodes (docs/porting.md,
    "Checking and fuzzing a port": every reason an episode ends with)."""
    def generate(rng) -> dict:
        from reference.harness import household

        split, difficulty = rng.choice(sorted({(s, d) for s, d, _ in TASKS}))
        index = rng.randrange(len(household.tasks(split, difficulty)))
        return record(method, split, difficulty, index, random_config(method, rng), random_budget(rng),
                      rng if rng.random() < 0.3 else None)[1]
    return generate


ERRORS = (TranscriptError, LLMError, KeyError, TypeError, ValueError)  # ValueError: a count below 1 in the config
FIELDS = ("budget", "config", "goal", "llm", "seed", "world")
SUITES = [Suite(f"baselines.{m}", runner(m), cases(m), ERRORS, TOLERANCE, generate=generator(m),
                fields=FIELDS + (("belief",) if m == "llm_mcts" else ())) for m in METHODS]
