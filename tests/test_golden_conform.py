

def _smallest_input(name):
    paths = sorted((golden.DEFAULT_DIR / name).glob("*.json"), key=lambda p: (p.stat().st_size, p.name))
    return next(d["input"] for d in (json.loads(p.read_text(encoding="utf-8")) for p in paths)
                if not golden.is_error(d["expected"]))


@pytest.mark.parametrize("name, path, value", [
    ("astar.search", ("world",), None), ("astar.search", ("subtask",), 0),
    ("astar.search", ("config", "costs", "top_k"), -1), ("astar.search", ("config", "costs", "temperature"), -1),
    ("tta.episode", ("world",), []), ("baselines.cot", ("world",), "x"),
    ("dahlia.prompt", ("ctxt",), None), ("dahlia.episode", ("instruction",), 5),
])
def test_golden_run_answers_the_hostile_fields_that_crashed_it_with_an_error(name, path, value):
    """Found by `conform --hostile` against `golden run` itself: each raised past the suite's domain errors."""
    data = _smallest_input(name)
    if name == "dahlia.prompt":
        data = next(d["input"] for d in (json.loads(p.read_text()) for p in (golden.DEFAULT_DIR / name).glob("*.json"))
                    if "ctxt" in d["input"])
    target = data
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    answer = golden.tools.answer_line(SUITES[name], json.dumps(data).encode(), 1)
    assert golden.is_error(answer), answer
