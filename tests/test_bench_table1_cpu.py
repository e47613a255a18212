"""`lhref bench table1-cpu`: one row per Table I method and split, cells scaled to the full command, bad input."""

import json

from reference.cli import main
from reference.commands.bench_household import TABLE1_METHODS, TABLE1_SPLITS
from reference.harness import household


def test_rows_cover_table1_and_scale_by_split_size(capsys):
    assert main(["bench", "table1-cpu", "--tasks", "1", "--seeds", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    cells = {(r["method"], r["split"], r["difficulty"]): r for r in out["rows"]}
    assert set(cells) == {(m, s, d) for m in TABLE1_METHODS for s, d in TABLE1_SPLITS}
    for (method, split, difficulty), r in cells.items():
        assert r["episodes"] == len(household.tasks(split, difficulty))  # one seed
        assert r["cpu_per_episode"] > 0 and abs(r["cpu_s"] - r["cpu_per_episode"] * r["episodes"]) < 0.1
    assert abs(out["total_cpu_s"] - sum(r["cpu_s"] for r in out["rows"])) < 0.1 * len(out["rows"])


def test_bad_input_exits_2(capsys):
    assert main(["bench", "table1-cpu", "--tasks", "0"]) == 2
    assert "--tasks" in capsys.readouterr().err
