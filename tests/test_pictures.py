"""The SVG pictures: well-formed, labelled, and saying what they show (task trees, charts, scenes)."""

import json
import xml.etree.ElementTree as ET

from reference.cli import main
from reference.pictures.charts import bar_chart, grouped_bar_chart, line_chart, nice_ticks

NS = "{http://www.w3.org/2000/svg}"


def texts(svg: str) -> list[str]:
    return [t.text or "" for t in ET.fromstring(svg).iter(f"{NS}text")]


def count(tree: dict) -> int:
    return 1 + sum(count(child) for child in tree["children"])


def test_fig2_tree_svg_names_every_node_marks_visits_and_inserted_branches(tmp_path, capsys):
    path = tmp_path / "fig2.svg"
    assert main(["demo", "--fig2", "--svg", str(path)]) == 0
    svg = path.read_text(encoding="utf-8")
    labels = texts(svg)
    assert labels[0] == "TTA* Fig. 2: Put the plate in the dishwasher."
    assert "Acquire(plate, fridge)  \u00b7 visit 2: FAILED" in labels  # the subtask and its visit, compactly
    hover = [t.text for t in ET.fromstring(svg).iter(f"{NS}title")]
    assert "[0.0] Acquire(plate, fridge): visit 2: FAILED" in hover  # the node id on hover only
    assert not any(label.startswith("[") for label in labels)
    assert [f"visit {i}" in " ".join(labels) for i in range(1, 8)] == [True] * 7
    boxes = [r for r in ET.fromstring(svg).iter(f"{NS}rect") if r.get("rx") == "6"]
    dashed = [r for r in boxes if r.get("stroke-dasharray")]
    capsys.readouterr()
    assert main(["demo", "--fig2", "--json"]) == 0
    trace = json.loads(capsys.readouterr().out)
    assert len(dashed) == count(trace["expanded"]) - count(trace["constructed"]) == 14  # Alg. 2's inserted nodes
    assert "inserted by Alg. 2 (alternative branch)" in labels


def test_tta_tree_svg_folds_unvisited_branches(tmp_path, capsys):
    path = tmp_path / "tree.svg"
    assert main(["tta", "--task", "3", "--svg", str(path)]) == 0
    labels = texts(path.read_text(encoding="utf-8"))
    assert labels[0].startswith("TTA* on base/hard/0003") and any("folded" in t for t in labels)


def test_a_task_tree_is_as_wide_as_its_depth_not_its_leaves(tmp_path, capsys):
    """Depth first, one node a row: a hard task's tree (once 4,966 px wide) and a novel composition fit a page."""
    for args in (["tta", "--task", "3"], ["tta", "--split", "novel_composition", "--task", "0"], ["demo"]):
        path = tmp_path / "tree.svg"
        assert main([*args, "--svg", str(path)]) == 0
        root = ET.fromstring(path.read_text(encoding="utf-8"))
        assert float(root.get("width")) <= 1000, (args, root.get("width"))
        boxes = [r for r in root.iter(f"{NS}rect") if r.get("rx") == "6"]
        rows = sorted({float(r.get("y")) for r in boxes})
        assert len(rows) == len(boxes)  # one node a row
    from reference.pictures.tree import render_tree_svg
    from reference.task_tree import construct
    wide = construct([[f"Acquire(plate, place_{i})"] for i in range(200)])  # 200 leaves side by side
    assert float(ET.fromstring(render_tree_svg(wide, "wide", {})).get("width")) <= 800  # the legend's width


def test_charts_have_title_axes_ticks_and_legend_and_all_zero_says_so():
    svg = bar_chart([("tta", 10.0), ("cot", None)], "Brittleness", "brittleness (%)")
    labels = texts(svg)
    assert labels[0] == "Brittleness" and "brittleness (%)" in labels and "method" in labels
    assert {"0", "2", "4", "6", "8", "10"} <= set(labels) and "legend" in labels and "undefined" in labels
    zero = texts(bar_chart([("tta", 0.0), ("cot", 0.0)], "All zero", "SR (%)"))
    assert "every value is 0" in zero and "0" in zero and "1" in zero  # the axes stay
    line = texts(line_chart([("tta", [1.0, 3.0])], [1, 2], "Calls", "LLM calls", "goals"))
    assert "goals" in line and "LLM calls" in line and "tta" in line
    grouped = texts(grouped_bar_chart(["A", "B"], [("full", [50.0, None])], "Table", "SR (%)", "task"))
    assert "A" in grouped and "B" in grouped and "full" in grouped
    assert nice_ticks(37) == [0, 10, 20, 30, 40] and nice_ticks(0) == [0.0, 1.0]


def test_scene_svg_has_a_legend_of_ids_and_names_stack_levels_and_the_task(tmp_path, capsys):
    png = tmp_path / "scene.png"
    assert main(["tabletop", "render", "--task", "A", "--seed", "3", "--after-oracle", "--out", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    labels = texts((tmp_path / "scene.svg").read_text(encoding="utf-8"))
    assert "task: Stack all blocks in the pink zone." in labels
    assert any(t.startswith(" 7  small orange block with obj_id 7; level 4") for t in labels)
    assert ["L4: 7", "L3: 6", "L2: 5", "L1: 4", "L0: 3"] == [t for t in labels if t.startswith("L") and ": " in t]


def test_table_svg_charts_are_written(tmp_path, capsys):
    path = tmp_path / "t3.svg"
    assert main(["bench", "table3", "--seeds", "1", "--tasks", "A,B", "--variants", "cap", "--svg", str(path)]) == 0
    labels = texts(path.read_text(encoding="utf-8"))
    assert labels[0].startswith("DAHLIA Table III") and "cap (ours)" in labels and "cap (paper)" in labels


def test_a_zero_bar_is_drawn_paired_series_share_a_hue_and_long_labels_keep_their_size():
    import re

    from reference.pictures.charts import ZERO_BAR, bar_chart, grouped_bar_chart, series_colours
    svg = bar_chart([("tta", 0.5), ("cot", 0.0), ("llm_mcts_oracle", 0.2)], "t", "brittleness")
    heights = [float(h) for h in re.findall(r'<rect x="[\d.]+" y="[\d.]+" width="[\d.]+" height="([\d.]+)" '
                                            r'fill="#', svg)]
    assert ZERO_BAR in heights  # the 0 of cot is a thin bar on the axis, not a gap
    assert re.search(r'font-size="11"[^>]*>llm_mcts_oracle</text>', svg)  # the chart widened instead of shrinking
    ours, paper, other = series_colours(["full (ours)", "full (paper)", "cap (ours)"])
    assert ours != paper and other not in (ours, paper)
    assert all(int(paper[i:i + 2], 16) >= int(ours[i:i + 2], 16) for i in (1, 3, 5))  # the paper's is a tint
    grouped = grouped_bar_chart(["A"], [("full (ours)", [0.0]), ("full (paper)", [40.0])], "t", "SR", "task")
    assert f'height="{ZERO_BAR:.1f}" fill="{ours}"' in grouped and f'fill="{paper}"' in grouped


def test_scene_svg_has_metre_ticks_and_kitchen_fixtures_drawn_by_kind_with_their_readings():
    from reference.pictures.scene import joint_reading, render_scene_svg
    fixtures = [
        {"id": 4, "kind": "drawer", "joint": "prismatic", "q": 0.05, "limits": [0.0, 0.16], "name": "drawer with obj_id 4",
         "position": [0.5, -0.3, 0.0]},
        {"id": 9, "kind": "knob", "joint": "revolute", "q": -0.785398, "limits": [-1.5708, 0.0],
         "name": "top left burner knob with obj_id 9", "position": [0.7, 0.1, 0.0]},
        {"id": 13, "kind": "light switch", "joint": "toggle", "on": True, "name": "light switch with obj_id 13",
         "position": [0.45, -0.4, 0.0]},
    ]
    svg = render_scene_svg(fixtures, "Open the drawer.", "kitchen")
    for tick in ("0.25", "0.50", "0.75", "-0.5", "0.0", "0.5"):
        assert f">{tick}</text>" in svg, tick
    assert "y (m), left to right" in svg and "x (m), top to bottom" in svg
    assert joint_reading(fixtures[0]) == "0.050 m" and joint_reading(fixtures[1]) == "-0.79 rad (-45\u00b0)"
    assert joint_reading(fixtures[2]) == "on"
    assert "prismatic joint at 0.050 m, limits 0 to 0.16 m" in svg and "fixtures: joint and reading" in svg
    assert 'fill="#c8a97e"' in svg and 'fill="#636363"' in svg and 'fill="#fdd835"' in svg  # wood, dial, lit
    assert "stack level</text>" not in svg  # the heading names the joints, not levels alone
