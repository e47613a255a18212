"""`lhref sandbox run`: one code plan file against a task's initial scene, in the sandbox (docs/sandbox.md).

Whatever the plan does, the command exits 0 and (with --json) prints exactly one
strict JSON object: the SandboxResult (status, error, one-line reason, action
log, printed text, the plan process's own output) and the final object positions.
"""

from __future__ import annotations

import dataclasses
import json
import sys

from reference.commands import CommandError
from reference.harness import files
from reference.sandbox.budgets import Budgets

BUDGET_FIELDS = {f.name: f.type for f in dataclasses.fields(Budgets)}
MAX_PLAN_BYTES = 1024 * 1024  # a plan is source code; a megabyte is far beyond any the planner writes


def register(subparsers) -> None:
    sandbox = subparsers.add_parser("sandbox", help="run a code plan file in the DAHLIA sandbox",
                                    description="The code-plan sandbox of DAHLIA (docs/sandbox.md).")
    sub = sandbox.add_subparsers(dest="sandbox_command", metavar="SUBCOMMAND", required=True)
    plan = sub.add_parser("run", help="run PLAN.py against a task's initial scene",
                          description="Runs a plan file against the initial scene of TASK/SEED with the API of "
                                      "DAHLIA Table I only (no LMPs). Exits 0 whatever the plan did.")
    plan.add_argument("plan", help="the plan file (Python source)")
    plan.add_argument("--task", required=True, help="task label: A-J or G1-G10")
    plan.add_argument("--seed", type=files.seed_arg, default=0, help="episode seed (default 0)")
    plan.add_argument("--budget", action="append", default=[], metavar="NAME=VALUE",
                      help="override one budget (repeatable); names: " + ", ".join(BUDGET_FIELDS))
    plan.add_argument("--isolation", choices=("process", "in-process"), default="process",
                      help="process: a child process under OS limits (default); in-process: the interpreter only")
    plan.add_argument("--json", action="store_true", help="print one JSON object")
    plan.set_defaults(handler=_sandbox_run)


MAX_BUDGET = 2 ** 53  # any count or size above this is no limit at all, and past what JSON carries exactly


def parse_budgets(specs: list[str]) -> Budgets:
    """--budget NAME=VALUE overrides; a bad name or value is a one-line error."""
    values: dict[str, object] = {}
    for spec in specs:
        name, sep, raw = spec.partition("=")
        if not sep or name not in BUDGET_FIELDS:
            raise CommandError(f"--budget {spec!r}: expected NAME=VALUE with NAME one of {', '.join(BUDGET_FIELDS)}")
        kind = float if BUDGET_FIELDS[name] in (float, "float") else int
        try:
            value = kind(raw)
        except ValueError:
            raise CommandError(f"--budget {spec!r}: {raw!r} is not a number") from None
        if not value > 0 or value != value or value == float("inf"):
            raise CommandError(f"--budget {spec!r}: must be a positive finite number")
        high = files.MAX_SECONDS if "seconds" in name else MAX_BUDGET
        if value > high:  # the OS limits and the wall clock take far smaller values; huge ones would overflow
            raise CommandError(f"--budget {spec!r}: at most {high:g}" + (" (a week)" if "seconds" in name else ""))
        values[name] = value
    return Budgets(**values)


def _sandbox_run(args) -> int:
    from reference.sandbox.run import run_plan
    from reference.harness.tabletop import plan_interface, tabletop_env
    try:
        code = files.read_text(args.plan, "plan", limit=MAX_PLAN_BYTES)
    except files.InputError as exc:
        raise CommandError(str(exc)) from None
    budgets = parse_budgets(args.budget)
    env = tabletop_env(args.task, args.seed)
    interface = plan_interface(env.api)
    outcome = run_plan(code, interface.callables, set(interface.action_names), budgets,
                       error_types=interface.error_types, isolation=args.isolation)
    objects = {o["name"]: o["pos"] for o in env.state()["objects"]}  # final positions, hidden objects included
    report = {**outcome.as_dict(), "output": outcome.output, "objects": dict(sorted(objects.items()))}
    report.pop("steps", None)
    if args.json:
        try:
            text = json.dumps(report, sort_keys=True, allow_nan=False)
        except ValueError:  # a non-finite number reached the report: say so, still as one strict object
            text = json.dumps({"status": "error", "error": {"type": "NonFiniteOutput", "message": "the result holds "
                                                            "NaN or infinity", "line": None},
                               "reason": "error: NonFiniteOutput", "actions": [], "printed": "", "output": "",
                               "limits": outcome.limits, "objects": {}}, sort_keys=True)
        print(text)
    else:
        lines = [f"status: {outcome.reason}"]
        if outcome.limits:  # an inherited OS limit was lower than the plan's budget
            in_force = ", ".join(f"{name}={value}" for name, value in sorted(outcome.limits.items()))
            lines.append(f"inherited limits in force: {in_force}")
        lines += [f"  line {a['line']}: {a['call']}{tuple(a['args'])}" + ("" if a["ok"] else "  FAILED")
                  for a in outcome.actions]
        if outcome.printed:
            lines.append("printed:\n" + outcome.printed.rstrip())
        print(_printable("\n".join(lines)))
    return 0


def _printable(text: str) -> str:
    """The text as the terminal's encoding can carry it: what it cannot (a lone surrogate the plan printed, an
    emoji on an ASCII terminal) as a backslash escape, so that any plan's output prints and the command exits 0."""
    encoding = sys.stdout.encoding or "utf-8"
    return text.encode(encoding, "backslashreplace").decode(encoding)
