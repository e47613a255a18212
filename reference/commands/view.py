"""`lhref view TRACE --html FILE`: the episode viewer's page of a saved run (reference/pictures/viewer.py).

TRACE is what `lhref tta --trace` or `lhref dahlia --trace` wrote, or a recording (`--record`) that
the MANIFEST.json beside it lists with the command that made it (fixtures/recorded/): the command is
run again on the replayed recording, with `--html`, so the page is the one the run would have written.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

from reference.commands import CommandError
from reference.harness import files

VIEWABLE = ("tta", "demo", "dahlia")  # the commands with --html


def register(sub) -> None:
    parser = sub.add_parser(
        "view", help="write the episode viewer's HTML page of a saved TTA* or DAHLIA trace",
        description="Reads a trace written by `lhref tta --trace` or `lhref dahlia --trace` (or a recording listed "
                    "in the MANIFEST.json beside it, replayed with the command that made it) and writes one "
                    "self-contained HTML page that steps through the run. Open it in any browser; it fetches "
                    "nothing.")
    parser.add_argument("trace", type=Path, metavar="TRACE",
                        help="the trace (JSON) or a recording (JSON Lines) listed in the MANIFEST.json beside it")
    parser.add_argument("--html", metavar="FILE", required=True, help="the page to write (required)")
    parser.set_defaults(handler=_view)


def _view(args) -> int:
    files.check_paths({"--html": args.html}, {"the trace it reads": args.trace})
    if args.trace.suffix == ".jsonl":
        return _replay(args)
    trace = files.load_json(args.trace, "trace")
    if not isinstance(trace, dict):
        raise CommandError(f"{args.trace}: a trace is a JSON object, got {type(trace).__name__}")
    try:
        if "tree" in trace:
            from reference.commands.tta import write_viewer
            write_viewer(args.html, trace, f"TTA* on {trace.get('task')}", str(args.trace))
        elif "episodes" in trace:
            from reference.commands.dahlia import write_viewer
            write_viewer(args.html, trace, str(args.trace))
        else:
            raise CommandError(f"{args.trace}: neither a TTA* trace (no 'tree') nor a DAHLIA trace (no 'episodes'); "
                               "write one with lhref tta --trace or lhref dahlia --trace")
    except (KeyError, TypeError, AttributeError, IndexError, ValueError) as exc:  # a hand-edited or foreign file
        raise CommandError(f"{args.trace}: a malformed trace ({type(exc).__name__}: {exc})") from None
    return 0


def _replay(args) -> int:
    """A recording: run the command the manifest names on its replay, with --html."""
    from reference.cli import main

    manifest_path = args.trace.parent / "MANIFEST.json"
    manifest = files.load_json(manifest_path, "manifest") if manifest_path.is_file() else {}
    entries = [e for e in manifest.values() if isinstance(e, dict) and e.get("file") == args.trace.name] \
        if isinstance(manifest, dict) else []
    if not entries or not isinstance(entries[0].get("command"), list):
        raise CommandError(f"{args.trace}: a recording says nothing of the task it ran and no MANIFEST.json beside "
                           "it lists it; replay it with the command that made it: lhref tta|dahlia ... --llm "
                           f"replay:{args.trace} --html FILE")
    command = [str(word) for word in entries[0]["command"] if word != "--json"]
    if not command or command[0] not in VIEWABLE:
        raise CommandError(f"{args.trace}: recorded by `lhref {' '.join(command)}`; the viewer shows runs of "
                           f"{', '.join(VIEWABLE)}")
    with contextlib.redirect_stdout(io.StringIO()):  # the command's own account is not what was asked for
        return main(command + ["--llm", f"replay:{args.trace}", "--html", str(args.html)])
