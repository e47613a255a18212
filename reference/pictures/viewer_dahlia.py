"""A DAHLIA run as the viewer's steps, read off a `lhref dahlia --trace` record.

Per episode (DAHLIA Sec. III-A): the planner's prompt in its sections (Sec. III-B, Appendix A),
the code plan with the line it failed at and the action log (Sec. III-C), the observations before
and after with the reporter's verdict and residuals (Sec. III-D), and the feedback that went into
the next prompt. The prompts and the reporter's camera images are the recorded LLM calls
(``llm``); the labelled scenes are drawn from the objects recorded before and after each episode
(``views``). An image is shown only when it is a PNG data URL, so a trace cannot make the page
load anything.
"""

from __future__ import annotations

import base64
import re

from reference.pictures.scene import render_scene_svg
from reference.pictures.viewer_tta import ViewerError

PNG_DATA_URL = re.compile(r"data:image/png;base64,[A-Za-z0-9+/]*={0,2}")
SECTION_RULE = re.compile(r"# -{10,}")


def prompt_sections(messages: list) -> list[list[str]]:
    """The planner's request as (title, text) sections: the system message, then each ``# ----``-framed part."""
    sections = []
    for message in messages:
        if not isinstance(message, dict) or not isinstance(message.get("content"), str):
            raise ViewerError("llm: a code_plan request with a malformed message")
        if message.get("role") == "system":
            sections.append(["system message", message["content"]])
            continue
        lines = message["content"].split("\n")
        title, body, i = "prompt", [], 0
        while i < len(lines):
            if i + 2 < len(lines) and SECTION_RULE.fullmatch(lines[i]) and SECTION_RULE.fullmatch(lines[i + 2]) \
                    and lines[i + 1].startswith("# "):
                if any(line.strip() for line in body):
                    sections.append([title, "\n".join(body).strip("\n")])
                title, body, i = lines[i + 1][2:].strip(), [], i + 3
                continue
            body.append(lines[i])
            i += 1
        if any(line.strip() for line in body):
            sections.append([title, "\n".join(body).strip("\n")])
    return sections


def _calls(trace: dict, purpose: str) -> list[dict]:
    return [c for c in trace["llm"] if isinstance(c, dict) and isinstance(c.get("request"), dict)
            and c["request"].get("purpose") == purpose]


def _camera(call: dict | None) -> tuple[list[str], list[str]]:
    """The reporter's images, before and after (each half of the user message's images), PNG data URLs only."""
    if call is None:
        return [], []
    images = [i for m in call["request"].get("messages", []) if isinstance(m, dict)
              for i in m.get("images", []) if isinstance(i, str) and PNG_DATA_URL.fullmatch(i)]
    half = len(images) // 2
    return images[:half], images[half:]


def _scene(views: list, index: int, instruction: str, title: str) -> str | None:
    if index >= len(views) or not isinstance(views[index], list):
        return None
    svg = render_scene_svg(views[index], instruction, title)
    return "data:image/svg+xml;base64," + base64.b64encode(svg.encode("utf-8")).decode("ascii")


def dahlia_episode(trace: dict) -> dict:
    """The viewer's document (nodes, steps, episodes) of one `lhref dahlia --trace` record."""
    for key in ("task", "seed", "variant", "instruction", "episodes", "llm", "success", "reported_success"):
        if key not in trace:
            raise ViewerError(f"not a DAHLIA trace: no {key!r} field (write one with lhref dahlia --trace)")
    plans, reports = _calls(trace, "code_plan"), _calls(trace, "report")
    if len(plans) != len(trace["episodes"]):
        raise ViewerError(f"llm: {len(plans)} code_plan call(s) for {len(trace['episodes'])} episode(s)")
    views = trace.get("views", [])
    nodes = [{"id": "", "label": f"task {trace['task']}, seed {trace['seed']}, {trace['variant']}", "parent": None,
              "born": 0, "visits": []}]
    steps: list[dict] = []
    episodes = []
    judged = iter(reports)
    for e, record in enumerate(trace["episodes"]):
        number = e + 1
        call = next(judged, None) if record.get("report") is not None else None
        before, after = _camera(call)
        episodes.append({
            "prompt": prompt_sections(plans[e]["request"].get("messages", [])), "code": record["code"],
            "helpers": record.get("helpers", []), "status": record["status"], "error": record.get("error"),
            "code_status": record.get("code_status", record["status"]),
            "actions": [{"text": a.get("text", a.get("call", "?")), "ok": bool(a.get("ok"))}
                        for a in record.get("actions", [])],
            "printed": record.get("printed", ""), "report": record.get("report"),
            "feedback": record.get("feedback", []),
            "before": {"camera": before, "scene": _scene(views, 2 * e, trace["instruction"],
                                                         f"episode {number}, before")},
            "after": {"camera": after, "scene": _scene(views, 2 * e + 1, trace["instruction"],
                                                       f"episode {number}, after")},
        })
        verdict = bool((record.get("report") or {}).get("success"))
        head = len(steps)
        episode_node = len(nodes)
        nodes.append({"id": "", "label": f"episode {number}: {record.get('code_status', record['status'])}; reporter: "
                      f"{'task done' if verdict else 'task not done'}", "parent": 0, "born": head, "visits": []})
        replanning = number > 1 and trace["variant"] in ("full", "random")
        parts = [("prompt", "DAHLIA Sec. III-B", f"episode {number}: the planner's prompt",
                  "Method explanations, axes, requirements, progressive examples, the task" +
                  ("; a replanning prompt also carries the previous plan and the reporter's feedback." if replanning
                   else ".")),
                 ("code", "DAHLIA Sec. III-C", f"episode {number}: the code plan runs",
                  "The whole plan runs open loop in the sandbox against the manipulation API; each action is logged."),
                 ("report", "DAHLIA Sec. III-D", f"episode {number}: the reporter judges",
                  "The reporter compares the observations before and after with the instruction.")]
        if record.get("report") is None:  # the planner's call failed: no plan ran, nobody judged
            parts = parts[:2]
        if record.get("feedback") and not verdict:
            parts.append(("feedback", "DAHLIA Sec. III-D", f"episode {number}: feedback",
                          "What goes into the next episode's prompt." if replanning or trace["variant"] in
                          ("full", "random") else "Open loop: this variant does not replan, the feedback is unused."))
        for part, ref, title, text in parts:
            nodes.append({"id": "", "label": title.split(": ", 1)[1], "parent": episode_node, "born": len(steps),
                          "visits": [], "link": len(steps)})
            steps.append({"phase": ref.split(" ", 1)[1], "title": title, "text": text, "refs": [ref], "lines": [],
                          "node": len(nodes) - 1, "episode": e, "part": part})
        nodes[episode_node]["visits"].append([head, len(steps) - 1, number, verdict])
    truth = "done" if trace["success"] else "not done"
    steps.append({"phase": "result", "title": f"ground truth: task {truth}",
                  "text": f"The reporter said {'done' if trace['reported_success'] else 'not done'} after "
                          f"{len(trace['episodes'])} episode(s); ground truth is scored on the final scene, outside "
                          "the loop.", "refs": ["DAHLIA Sec. III-D"], "lines": [], "node": 0})
    return {"kind": "dahlia", "task": trace["task"], "goal": trace["instruction"], "nodes": nodes, "steps": steps,
            "episodes": episodes, "strings": [], "visits": []}
