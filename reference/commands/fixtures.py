"""`lhref fixtures record|verify`: recorded LLM transcripts that replay offline, and drift detection.

`fixtures/recorded/MANIFEST.json` lists each recording: the command that made it, which scripted
LLM answered, and the SHA-256 of the command's output. `verify` checks, for every recording, that

1. replaying it (`--llm replay:FILE`) reproduces the recorded output byte for byte (a prompt template
   that changed shows up as a replay miss naming the request), and
2. the scripted LLM still gives every recorded answer (a changed error model shows up as a
   response that no longer matches, naming the file, line and purpose); a real model's transcript
   (``"stub": null`` and its ``"model"``, recorded with `--llm openai:...`) is only replayed;

and, for every `tta.episode` and `dahlia.episode` vector, that re-recording it gives the same LLM
transcript (the first differing call is named).
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import os
import tempfile
from pathlib import Path

from reference.commands import CommandError
from reference.harness import files

RECORDED = Path(__file__).resolve().parents[2] / "fixtures" / "recorded"
GOLDEN = Path(__file__).resolve().parents[2] / "fixtures" / "golden"

# name -> (scripted LLM, command); one per kind of run: the demo, TTA* episodes, DAHLIA runs, one seed of each
# table (Tables I and II on the first tasks of each split: a whole split's calls would be hundreds of megabytes)
RECORDINGS = {
    "demo": ("household", ["demo", "--json"]),
    "tta-base-hard-0003": ("household", ["tta", "--split", "base", "--difficulty", "hard", "--task", "3", "--json"]),
    "tta-novel_scene-simple-0001": ("household", ["tta", "--split", "novel_scene", "--difficulty", "simple",
                                                  "--task", "1", "--json"]),
    "dahlia-A-seed1-full": ("tabletop", ["dahlia", "--task", "A", "--seed", "1", "--json"]),
    "dahlia-G3-seed2-planner-only": ("tabletop", ["dahlia", "--task", "G3", "--seed", "2", "--variant",
                                                  "planner-only", "--json"]),
    "table1-one-seed": ("household", ["bench", "table1", "--seeds", "1", "--limit", "1", "--json"]),
    "table2-one-seed": ("household", ["bench", "table2", "--seeds", "1", "--limit", "3", "--json"]),
    "table3-one-seed": ("tabletop", ["bench", "table3", "--seeds", "1", "--json"]),
    "table4-one-seed": ("tabletop", ["bench", "table4", "--seeds", "1", "--json"]),
    "table5-one-seed": ("tabletop", ["bench", "table5", "--seeds", "1", "--json"]),
}

# name -> command: transcripts of a real model (SmolLM2-135M-Instruct, Q4_1, on llama.cpp's server), named by
# model and quantisation; `fixtures record --real` starts the local server and re-records them
REAL_MODEL = "smollm2-135m-instruct-q4_1"
REAL_RECORDINGS = {
    f"{REAL_MODEL}-tta-base-simple-0000": ["tta", "--split", "base", "--difficulty", "simple", "--task", "0",
                                            "--json"],
    f"{REAL_MODEL}-dahlia-A-seed0-1episode": ["dahlia", "--task", "A", "--seed", "0", "--max-episodes", "1",
                                               "--json"],
}


def register(sub) -> None:
    parser = sub.add_parser("fixtures", help="record LLM transcripts, or verify that they still replay",
                            description="Recorded transcripts in fixtures/recorded/ (MANIFEST.json lists them).")
    fixtures_sub = parser.add_subparsers(dest="fixtures_command", metavar="ACTION", required=True)
    record = fixtures_sub.add_parser("record", help="re-run every recorded command with the scripted LLM, recording",
                                     description="Rewrites fixtures/recorded/*.jsonl and MANIFEST.json.")
    record.add_argument("--only", metavar="NAME", help=f"record this one only (default: all of {', '.join(RECORDINGS)})")
    record.add_argument("--real", action="store_true",
                        help="re-record the real model's transcripts instead (starts `lhref local-llm`'s server)")
    record.set_defaults(handler=_record)
    verify = fixtures_sub.add_parser("verify", help="replay every recording and report any drift",
                                     description="Exit status 1 when a replay differs, a request is no longer "
                                                 "recorded, or the scripted LLM now answers differently. The "
                                                 "replays run --workers at a time (default: one per CPU); the "
                                                 "report is in the same order for any count.")
    verify.add_argument("--workers", type=int, default=None,
                        help="replays run side by side in worker processes (default: the CPU count; 1: in this one)")
    verify.set_defaults(handler=_verify)


def _run(argv: list[str]) -> tuple[int, str, str]:
    from reference.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


VOLATILE = ("wall_s",)  # timings: the only output fields that may differ between a run and its replay


def _digest(text: str) -> str:
    """SHA-256 of a command's output; in JSON output the timing fields are left out first."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError:
        return hashlib.sha256(text.encode("utf-8")).hexdigest()
    return hashlib.sha256(json.dumps(_without_timings(data), sort_keys=True).encode("utf-8")).hexdigest()


def _without_timings(value):
    if isinstance(value, dict):
        return {k: _without_timings(v) for k, v in value.items() if k not in VOLATILE}
    if isinstance(value, list):
        return [_without_timings(v) for v in value]
    return value


def _record(args) -> int:
    jobs = REAL_RECORDINGS if args.real else RECORDINGS
    if args.only is not None and args.only not in jobs:  # '' names no recording: it must not mean "all"
        raise CommandError(f"unknown recording {args.only!r}; known: {', '.join(jobs)}")
    RECORDED.mkdir(parents=True, exist_ok=True)
    manifest = _manifest() if (RECORDED / "MANIFEST.json").exists() else {}
    if not args.real:
        _record_staged([(name, {"stub": stub}, argv, []) for name, (stub, argv) in RECORDINGS.items()
                        if not args.only or name == args.only], manifest)
        return 0
    from llm_stub.local_server import LocalServer, LocalServerError
    try:
        with LocalServer() as server:
            real = ["--llm", f"openai:{server.base_url}", "--model", server.name, "--llm-timeout", "900",
                    "--llm-text-only"]
            _record_staged([(name, {"stub": None, "model": server.name}, argv, real)
                            for name, argv in REAL_RECORDINGS.items() if not args.only or name == args.only], manifest)
    except LocalServerError as exc:
        raise CommandError(str(exc)) from None
    return 0


def _record_staged(jobs, manifest: dict) -> None:
    """Run each (name, source, command, LLM flags) recording into a temporary file beside its final one; move
    them all in, and rewrite the manifest, only when every command succeeded (Ctrl-C leaves all as they were)."""
    fresh: dict[Path, Path] = {}  # final recording -> its new text
    try:
        for name, source, argv, llm_argv in jobs:
            path = RECORDED / f"{name}.jsonl"
            handle, temp = tempfile.mkstemp(dir=RECORDED, prefix=f".{path.name}.", suffix=".tmp")
            os.close(handle)
            fresh[path] = Path(temp)
            status, out, err = _run([*argv, *llm_argv, "--record", temp])
            if status != 0:
                raise CommandError(f"{name}: the command failed: {err.strip()}")
            manifest[name] = {"file": path.name, **source, "command": argv, "output_sha256": _digest(out)}
            print(f"{name}: {len(Path(temp).read_text(encoding='utf-8').splitlines())} calls", flush=True)
        for path, temp in fresh.items():
            os.replace(temp, path)
        text = json.dumps(dict(sorted(manifest.items())), indent=2, sort_keys=True) + "\n"
        files.atomic_write_text(RECORDED / "MANIFEST.json", text)
    finally:
        for temp in fresh.values():
            temp.unlink(missing_ok=True)


MANIFEST_FIELDS = {"file": str, "command": list, "output_sha256": str}


def _manifest() -> dict:
    """MANIFEST.json, checked: an object of name -> {file, stub, command, output_sha256}."""
    path = RECORDED / "MANIFEST.json"
    try:
        data = files.load_json(path, "manifest")
    except files.InputError as exc:
        raise CommandError(f"cannot read the manifest: {exc}") from None
    if not isinstance(data, dict):
        raise CommandError(f"{path}: the manifest must be a JSON object of name -> entry, got {type(data).__name__}")
    for name, entry in data.items():
        if not isinstance(entry, dict):
            raise CommandError(f"{path}: entry {name!r} must be an object")
        if entry.get("stub") not in ("household", "tabletop") and not (entry.get("stub") is None
                                                                       and isinstance(entry.get("model"), str)):
            raise CommandError(f"{path}: entry {name!r}: field 'stub' must be 'household' or 'tabletop', or null "
                               "with the real model's name in 'model'")
        for field, kind in MANIFEST_FIELDS.items():
            if not isinstance(entry.get(field), kind):
                raise CommandError(f"{path}: entry {name!r}: field {field!r} must be a {kind.__name__}")
        if not all(isinstance(a, str) for a in entry["command"]):
            raise CommandError(f"{path}: entry {name!r}: field 'command' must be a list of strings")
        if Path(entry["file"]).name != entry["file"]:
            raise CommandError(f"{path}: entry {name!r}: field 'file' must be a file name in {RECORDED.name}/")
    return data


def _stub(kind: str):
    if kind == "household":
        from llm_stub.household import ScriptedHouseholdLLM
        return ScriptedHouseholdLLM()
    from llm_stub.tabletop import ScriptedTabletopLLM
    return ScriptedTabletopLLM()


def stub_drift(records, stub, where: str) -> str | None:
    """The first recorded answer the scripted LLM no longer gives, described; None when all agree."""
    for number, (request, response) in enumerate(records, start=1):
        if stub.complete(request).texts != response.texts:
            return (f"{where} call {number}: the scripted LLM now answers the {request.purpose!r} request "
                    f"(key {request.key()[:12]}) differently")
    return None


def verify_recording(name: str, entry: dict) -> list[str]:
    from llm_stub.recorded import load_records
    from reference.llm import LLMError

    problems = []
    path = RECORDED / entry["file"]
    status, out, err = _run([*entry["command"], "--llm", f"replay:{path}"])
    if status != 0:
        reason = err.strip().removeprefix("lhref: error: ").removeprefix("the LLM failed: ")
        problems.append(f"{path.name}: the replay failed: {reason}")
    elif _digest(out) != entry["output_sha256"]:
        problems.append(f"{path.name}: the replayed output differs from the recorded run")
    if entry.get("stub") is None:  # a real model's transcript (entry["model"]): no scripted LLM to compare with
        return problems
    try:
        drift = stub_drift(load_records(path), _stub(entry["stub"]), path.name)
    except LLMError as exc:
        drift = str(exc)
    if drift:
        problems.append(drift)
    return problems


def verify_vector_transcripts(suites=("tta.episode", "dahlia.episode")) -> list[str]:
    """Re-record each episode vector's LLM transcript and name the first call that differs from the committed one."""
    from reference.golden import all_suites

    problems = []
    for name in suites:
        for case in all_suites()[name].cases():
            path = GOLDEN / name / f"{case.case}.json"
            if not path.exists():
                problems.append(f"{name}/{path.name}: not committed (run `lhref golden regen`)")
                continue
            committed = json.loads(path.read_text(encoding="utf-8"))["input"]["llm"]
            fresh = case.input["llm"]
            for number, (old, new) in enumerate(zip(committed, fresh), start=1):
                if old != new:
                    what = "request" if old.get("request", old.get("sha256")) != new.get("request", new.get("sha256")) \
                        else "response"
                    purpose = (old.get("request") or old).get("purpose")
                    problems.append(f"{name}/{path.name} call {number} ({purpose!r}): the {what} differs from what "
                                    "the scripted LLM and the world give now")
                    break
            else:
                if len(committed) != len(fresh):
                    problems.append(f"{name}/{path.name}: {len(committed)} recorded calls, {len(fresh)} now")
    return problems


def _verify(args) -> int:
    from reference.harness import bounds
    manifest = _manifest()
    if args.workers is not None and args.workers < 1:
        raise CommandError("--workers must be at least 1")
    workers = bounds.cap_workers(args.workers or bounds.cpu_count())
    # the longest replays first (by recording size), so that the last one to start is a short one
    jobs = sorted(manifest, key=lambda name: -(RECORDED / manifest[name]["file"]).stat().st_size
                  if (RECORDED / manifest[name]["file"]).exists() else 0)
    found = dict(_verify_jobs([None, *jobs], workers))  # None: the vectors' transcripts, the longest of all
    problems = []
    for name, entry in sorted(manifest.items()):
        print(f"{'DRIFT' if found[name] else 'ok   '} {entry['file']}")
        problems += found[name]
    print(f"{'DRIFT' if found[None] else 'ok   '} tta.episode and dahlia.episode vector transcripts")
    problems += found[None]
    for problem in problems:
        print(f"  {problem}")
    print(f"fixtures verify: {len(problems)} problem(s)")
    return 1 if problems else 0


def _verify_jobs(jobs: list, workers: int):
    """(job, its problems) for every job, ``workers`` processes at a time (in this one when 1)."""
    if workers == 1 or len(jobs) == 1:
        yield from map(_verify_one, jobs)
        return
    import multiprocessing

    from reference.harness.bounds import ignore_interrupts
    pool = multiprocessing.get_context("spawn").Pool(workers, initializer=ignore_interrupts)
    try:
        yield from pool.imap_unordered(_verify_one, jobs)
        pool.close()  # every job done: let the workers finish on their own
    except BaseException:
        pool.terminate()  # Ctrl-C or a failure: stop them now
        raise
    finally:
        pool.join()


def _verify_one(name: str | None) -> tuple[str | None, list[str]]:
    if name is None:
        return None, verify_vector_transcripts()
    return name, verify_recording(name, _manifest()[name])


