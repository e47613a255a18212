"""The TTA* agent's own rules on a toy world: the trunk by agreement (D9), the failure-prone rule (G1),
unreadable subtasks versus internal errors (G2), the empty tree (G5), and trees of any size."""

import pytest

from reference.astar import SearchConfig
from reference.embedding import HashGramEmbedder
from reference.expert import ExpertIndex
from reference.llm import LLMResponse
from reference.tta import TTAConfig, located_subtask_rule, run_tta, subtask_arguments


class ToyWorld:
    """Every subtask in ``done`` holds from the start; reading a subtask in ``unreadable`` raises ValueError."""

    def __init__(self, done=(), unreadable=()):
        self.done, self.unreadable = set(done), set(unreadable)

    def observation_text(self, state):
        return "kitchen: table"

    def attempt(self, state, action):
        return False, state, "nothing works here"

    def subtask_done(self, state, subtask):
        if subtask in self.unreadable:
            raise ValueError(f"cannot read {subtask}")
        return subtask in self.done

    def goal_status(self, state):
        return 0, 1


class ToyLLM:
    """Answers by purpose: plan texts in turn, one alternatives text, and a fixed proposal."""

    def __init__(self, plans, alternatives="", proposal="[Walk] <kitchen> (1)"):
        self.plans, self.alternatives, self.proposal = list(plans), alternatives, proposal
        self.purposes = []

    def complete(self, request):
        self.purposes.append(request.purpose)
        if request.purpose == "plan":
            return LLMResponse((self.plans.pop(0) if self.plans else "",))
        if request.purpose == "alternatives":
            return LLMResponse((self.alternatives,))
        if request.purpose == "future":
            return LLMResponse(("DONE",) * request.n)
        return LLMResponse((self.proposal,) * request.n)


INDEX = ExpertIndex([], HashGramEmbedder())


def test_the_agent_puts_the_majority_plan_on_the_left():
    world = ToyWorld(done={"Navigate(bedroom)", "Navigate(kitchen)"})
    llm = ToyLLM(["Navigate(kitchen)", "Navigate(bedroom)", "Navigate(bedroom)"])
    result = run_tta("goal", world, 0, llm, INDEX)
    assert [c["subtask"] for c in result.tree["children"]] == ["Navigate(bedroom)", "Navigate(kitchen)"]
    assert [r.subtask for r in result.runs] == ["Navigate(bedroom)"]


@pytest.mark.parametrize("subtask, prone", [
    ("Acquire(plate, fridge)", True), ("Acquire(plate)", False), ("Acquire()", False),
    ("Navigate(kitchen)", False), ("Place(plate, table)", False), ("Acquire(plate, fridge, shelf)", True),
])
def test_only_an_acquire_with_a_location_is_failure_prone_as_the_world_says(subtask, prone):
    assert located_subtask_rule(["Acquire"])(subtask) is prone


def test_subtask_arguments():
    assert subtask_arguments("Acquire(plate, fridge)") == ["plate", "fridge"]
    assert subtask_arguments("Acquire(plate)") == ["plate"]
    assert subtask_arguments("Acquire") == [] and subtask_arguments("Acquire()") == []


def test_an_acquire_without_location_gets_no_alternatives_request():
    llm = ToyLLM(["Acquire(plate)"] * 3, alternatives="Acquire(plate, cabinet)")
    result = run_tta("goal", ToyWorld(done={"Acquire(plate)"}), 0, llm, INDEX)
    assert "alternatives" not in llm.purposes and result.targets == []


def test_an_unreadable_subtask_fails_its_node_and_the_next_branch_runs():
    llm = ToyLLM(["Acquire(teleporter, moon)", "Navigate(kitchen)", "Navigate(kitchen)"])
    world = ToyWorld(done={"Navigate(kitchen)"}, unreadable={"Acquire(teleporter, moon)"})
    result = run_tta("goal", world, 0, llm, INDEX)
    assert [(r.subtask, r.ok) for r in result.runs] == [("Navigate(kitchen)", True)]
    result = run_tta("goal", world, 0, ToyLLM(["Acquire(teleporter, moon)"] * 3), INDEX)
    assert [(r.ok, r.reason.startswith("invalid subtask")) for r in result.runs] == [(False, True)]
    assert result.status == "FAILURE"


def test_an_internal_error_inside_the_search_is_not_a_failed_subtask():
    class BrokenLLM(ToyLLM):
        def complete(self, request):
            if request.purpose == "propose_actions":
                raise ValueError("a bug in the proposal code")
            return super().complete(request)

    with pytest.raises(ValueError, match="a bug in the proposal code"):
        run_tta("goal", ToyWorld(), 0, BrokenLLM(["Navigate(kitchen)"] * 3), INDEX)


@pytest.mark.parametrize("field", ["candidates", "max_depth", "max_expansions", "future_samples"])
def test_a_search_config_with_zero_is_refused_when_built(field):
    with pytest.raises(ValueError, match=field):
        SearchConfig(**{field: 0})


def test_no_plan_is_a_failure_with_nothing_run():
    llm = ToyLLM(["I cannot help", "", "sorry"])
    result = run_tta("goal", ToyWorld(), 0, llm, INDEX)
    assert result.status == "FAILURE" and result.runs == [] and result.tree == {"subtask": None, "children": []}
    assert llm.purposes == ["plan", "plan", "plan"]


def test_a_1500_subtask_plan_runs_without_recursion_limits():
    plan = "\n".join(f"Navigate(room_{i})" for i in range(1500))
    world = ToyWorld(done={f"Navigate(room_{i})" for i in range(1500)})
    result = run_tta("goal", world, 0, ToyLLM([plan] * 3), INDEX)
    assert result.status == "SUCCESS" and len(result.runs) == 1500


def test_1500_failing_alternatives_run_without_recursion_limits():
    alternatives = "\n\n".join(f"Acquire(plate, place_{i})" for i in range(1500))
    unreadable = {f"Acquire(plate, place_{i})" for i in range(1500)} | {"Acquire(plate, fridge)"}
    config = TTAConfig(alternatives=1500)
    result = run_tta("goal", ToyWorld(unreadable=unreadable), 0, ToyLLM(["Acquire(plate, fridge)"] * 3, alternatives),
                     INDEX, config=config)
    assert result.status == "FAILURE" and len(result.runs) == 1501 and not any(r.ok for r in result.runs)
