"""CoT, ProgPrompt and LLM-MCTS on a handful of household tasks; budgets; bad input; determinism."""

import pytest

from llm_stub.household import ScriptedHouseholdLLM
from reference.baselines.cot import run_cot
from reference.baselines.episode import Budget
from reference.baselines.llm_mcts import run_llm_mcts
from reference.baselines.llm_mcts_oracle import run_llm_mcts_oracle
from reference.harness.belief_world import BeliefSimulator
from reference.baselines.progprompt import close_to, run_progprompt
from reference.harness import household
from reference.parsing import parse_script_plan

def _belief_mcts(*args, **kwargs):
    return run_llm_mcts(*args, simulator=BeliefSimulator(), **kwargs)


RUNS = {"cot": run_cot, "progprompt": run_progprompt, "llm_mcts": _belief_mcts, "llm_mcts_oracle": run_llm_mcts_oracle}
TASKS = [("base", "simple", 0), ("base", "hard", 1), ("novel_object", "simple", 2), ("novel_composition", "hard", 0)]


def _episode(method, split, difficulty, index, budget=Budget(), seed=0):
    record = household.task(split, difficulty, index)
    world, start = household.agent_world(record)
    return RUNS[method](record["goal_text"], world, start, ScriptedHouseholdLLM(), seed, budget=budget)


@pytest.mark.parametrize("method", sorted(RUNS))
@pytest.mark.parametrize("task", TASKS, ids=lambda t: f"{t[0]}-{t[1]}-{t[2]}")
def test_each_baseline_runs_an_episode_with_consistent_counts(method, task):
    result = _episode(method, *task)
    assert 0.0 <= result["gcr"] <= 1.0 and result["success"] == (result["gcr"] == 1.0)
    assert result["valid"] == len(result["actions"]) <= result["tried"]
    assert result["exec"] == (result["valid"] / result["tried"] if result["tried"] else 1.0)
    assert result["reason"]


@pytest.mark.parametrize("method", sorted(RUNS))
@pytest.mark.parametrize("budget", [Budget(3, 4, 2), Budget(1, 50, 50), Budget(50, 2, 50)], ids=str)
def test_every_baseline_stays_within_its_budgets(method, budget):
    for task in TASKS[:3]:
        result = _episode(method, *task, budget=budget)
        assert result["llm_calls"] <= budget.llm_calls
        assert result["tried"] <= budget.actions
        assert result["expansions"] <= budget.expansions


@pytest.mark.parametrize("method", sorted(RUNS))
def test_the_same_episode_twice_is_identical(method):
    a, b = _episode(method, "base", "hard", 2), _episode(method, "base", "hard", 2)
    assert {k: v for k, v in a.items() if k != "final_state"} == {k: v for k, v in b.items() if k != "final_state"}


def test_the_baselines_solve_most_simple_base_tasks():
    solved = sum(_episode(m, "base", "simple", i)["success"] for m in RUNS for i in range(10))
    assert solved >= 24  # 40 episodes; the calibrated CoT alone solves about 87% of them


def test_cot_replans_after_a_failure_with_the_failure_in_the_prompt():
    class Recorder:
        def __init__(self):
            self.inner, self.requests = ScriptedHouseholdLLM(), []

        def complete(self, request):
            self.requests.append(request)
            return self.inner.complete(request)

    for i in range(40):
        record = household.task("base", "hard", i)
        world, start = household.agent_world(record)
        llm = Recorder()
        result = run_cot(record["goal_text"], world, start, llm)
        if any(t["outcome"] == "failed" for t in result["trace"][:-1]):
            after = result["trace"].index(next(t for t in result["trace"] if t["outcome"] == "failed")) + 1
            assert "The previous plan failed at:" in llm.requests[after].messages[1].content
            return
    pytest.fail("no CoT failure in 40 hard tasks")


def test_progprompt_replans_keep_the_first_programs_parts():
    for i in range(40):
        record = household.task("base", "hard", i)
        world, start = household.agent_world(record)
        result = run_progprompt(record["goal_text"], world, start, ScriptedHouseholdLLM())
        if len(result["trace"]) > 1:
            first = [s for s in result["trace"][0]["steps"] if s.startswith("#")]
            for later in result["trace"][1:]:
                assert set(s for s in later["steps"] if s.startswith("#")) <= set(first)
            return
    pytest.fail("no ProgPrompt replan in 40 hard tasks")


def test_script_plans_parse_headers_assertions_continue_and_bad_lines():
    steps = parse_script_plan("Reasoning.\nPlan:\n# put cup in sink\n[Walk]  <cup> (8)\n"
                              "assert close to <cup> (8) else: [Walk] <cup> (8)\nfind it\nCONTINUE")
    assert [s.kind for s in steps] == ["header", "action", "assert", "bad", "continue"]
    assert steps[1].text == "[Walk] <cup> (8)" and steps[2].recovery == "[Walk] <cup> (8)"


def test_close_to_reads_the_observation_line():
    obs = "room: kitchen (2)\nholding: nothing\nclose to: cup (8); sink (4)\nsee: cup (8)"
    assert close_to(obs, "<cup> (8)") and not close_to(obs, "<cup> (9)")
