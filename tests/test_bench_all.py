"""`lhref bench all`: one row per figure beside its target, and the summary table it writes into a page."""

import json

import pytest

from reference.cli import main
from reference.commands import bench_all
from reference.commands.bench_all import BEGIN, END, Row


def test_a_row_meets_an_upper_or_a_lower_bound():
    assert Row("b", "f", 0.5, "ms", 0.5).met and not Row("b", "f", 0.51, "ms", 0.5).met
    assert Row("b", "f", 40.0, "x", 40.0, at_most=False).met and not Row("b", "f", 39.9, "x", 40.0, at_most=False).met


def test_every_command_s_help_is_among_the_timed_ones():
    paths = bench_all.command_paths()
    assert () in paths and ("tta",) in paths and ("golden", "run") in paths and ("bench", "all") in paths
    assert ("bench", "table1") in paths and len(paths) == len(set(paths)) > 40


def test_the_page_s_table_is_replaced_between_its_markers_and_nowhere_else(tmp_path):
    page = tmp_path / "benchmarks.md"
    page.write_text(f"# Benchmarks\n\n{BEGIN}\nold table\n{END}\n\n## The rest\nkept\n", encoding="utf-8")
    table = bench_all.markdown([Row("tabletop", "put", 1.2, "ms", 20.0), Row("world", "load", 4.0, "x", 5.0, False)],
                               "abc1234", "2026-12-23", True, 61.0)
    bench_all.update(str(page), table)
    text = page.read_text(encoding="utf-8")
    assert text.startswith("# Benchmarks\n\n" + BEGIN) and text.endswith(END + "\n\n## The rest\nkept\n")
    assert "old table" not in text and "at commit abc1234, 2026-12-23" in text
    assert "| tabletop | put | 1.2 ms | <= 20 ms | met |" in text and "| world | load | 4 x | >= 5 x | **MISSED** |" in text
    bench_all.update(str(page), table)
    assert page.read_text(encoding="utf-8") == text  # the same table twice: the same page


@pytest.mark.parametrize("body", ["no markers\n", f"{END}\n{BEGIN}\n", f"{BEGIN}\n{BEGIN}\n{END}\n"])
def test_a_page_without_one_pair_of_markers_in_order_is_one_error_line(tmp_path, capsys, body, monkeypatch):
    page = tmp_path / "benchmarks.md"
    page.write_text(body, encoding="utf-8")
    monkeypatch.setattr(bench_all, "BENCHMARKS", (bench_all.put,))
    assert main(["bench", "all", "--quick", "--update", str(page)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("lhref: error:") and "needs one line" in err[0]
    assert page.read_text(encoding="utf-8") == body


def test_the_json_names_each_figure_its_target_and_the_commit(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(bench_all, "BENCHMARKS", (bench_all.put, bench_all.sandbox))
    assert main(["bench", "all", "--quick", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert [row["figure"] for row in result["rows"]] == ["put_first_on_second, median",
                                                         "process layer per plan, median", "host CPU per plan, max"]
    assert all(set(row) == {"benchmark", "figure", "value", "unit", "target", "at_most", "met"} for row in result["rows"])
    assert result["quick"] is True and result["commit"] and result["date"]


def test_a_failing_benchmark_is_one_error_line(capsys, monkeypatch):
    def broken(quick):
        return bench_all._json("bench", "overhead", "--tasks", "0", "--json")

    monkeypatch.setattr(bench_all, "BENCHMARKS", (broken,))
    assert main(["bench", "all", "--quick"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "`lhref bench overhead --tasks 0 --json` exited 2" in err[0] and "--tasks must be" in err[0]
