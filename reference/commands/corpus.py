"""`lhref corpus collect|rates`: a real model's answers to the project's own requests, and their parse rates.

``collect`` takes the requests of existing recordings (every purpose the algorithms ask: plans,
alternatives, action lines, futures, CoT and ProgPrompt plans, DAHLIA code plans, reports, LMPs),
picks up to ``--per-purpose`` distinct requests of each purpose (those with the smallest keys: a
fixed, content-addressed choice), asks ``--llm`` for them with ``--concurrency`` in flight, and
writes the answers as a recording in that fixed order; with ``--format-examples`` each request
first gains a worked example answer in its purpose's format (`reference.harness.format_examples`),
a variant recorded as sent. ``rates`` reads such a recording and prints
the parse rate of each purpose (`reference.harness.parse_audit`) and, with ``--log``, every answer
that did not parse with the reason.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

from reference.commands import CommandError


def register(sub) -> None:
    from reference.harness.llm_flags import add_llm_arguments

    parser = sub.add_parser("corpus", help="collect a real model's answers to recorded requests; their parse rates",
                            description="A corpus of real answers for every purpose, and the parse rate per purpose.")
    actions = parser.add_subparsers(dest="corpus_action", metavar="ACTION", required=True)
    collect = actions.add_parser("collect", help="ask --llm the requests of recordings, write a recording")
    collect.add_argument("sources", nargs="+", type=Path, metavar="RECORDING", help="recordings to take requests from")
    collect.add_argument("--per-purpose", type=int, default=20, help="distinct requests per purpose (default 20)")
    collect.add_argument("--concurrency", type=int, default=1, help="requests in flight (default 1)")
    collect.add_argument("--purposes", metavar="LIST", help="comma-separated purposes to ask (default: all)")
    collect.add_argument("--out", required=True, help="the corpus file to write (JSON Lines)")
    collect.add_argument("--format-examples", action="store_true",
                         help="append a worked example answer in the purpose's format to each request (household "
                              "purposes only; reference.harness.format_examples) and record the changed requests")
    collect.add_argument("--resume", action="store_true",
                         help="keep the requests --out already answers and append the others")
    add_llm_arguments(collect)
    collect.set_defaults(handler=_collect)
    rates = actions.add_parser("rates", help="the parse rate per purpose of a recording")
    rates.add_argument("corpus", type=Path, help="a recording (JSON Lines)")
    rates.add_argument("--log", metavar="FILE", help="write every unparsed answer with its reason")
    rates.add_argument("--json", action="store_true", help="print one JSON object")
    rates.set_defaults(handler=_rates)


def pick_requests(records, per_purpose: int) -> list:
    """Up to ``per_purpose`` distinct requests of each purpose, smallest keys first; purposes in name order."""
    by_purpose: dict[str, dict] = {}
    for request, _ in records:
        by_purpose.setdefault(request.purpose, {})[request.key()] = request
    return [table[key] for purpose, table in sorted(by_purpose.items()) for key in sorted(table)[:per_purpose]]


def _load(paths) -> list:
    from llm_stub.recorded import load_records
    from reference.llm import LLMError

    try:
        return [r for path in paths for r in load_records(path)]
    except LLMError as exc:
        raise CommandError(str(exc)) from None


def _collect(args) -> int:
    from llm_stub.recorded import record_line
    from reference.harness import bounds, files
    from reference.harness.llm_flags import replay_input
    from reference.harness.llms import make_llm
    from reference.llm import LLMError

    if args.per_purpose < 1 or args.concurrency < 1:
        raise CommandError("--per-purpose and --concurrency must be at least 1")
    if args.llm == "scripted":
        raise CommandError("corpus collect needs a model: --llm openai:URL --model NAME (or replay:FILE)")
    files.check_paths({"--out": args.out, "--record": args.record},
                      {**replay_input(args.llm), **{f"the source recording {s}": s for s in args.sources}})
    requests = pick_requests(_load(args.sources), args.per_purpose)
    if args.purposes is not None:
        wanted = [p.strip() for p in args.purposes.split(",")]
        known = sorted({r.purpose for r in requests})
        unknown = [p for p in wanted if p not in known]
        if unknown:
            raise CommandError(f"--purposes: {unknown[0]!r} is not a purpose of the recordings; they have "
                               f"{', '.join(known) or 'none'}")
        requests = [r for r in requests if r.purpose in wanted]
    if args.format_examples:
        from reference.harness.format_examples import EXAMPLES, with_format_example

        requests = [with_format_example(r) for r in requests if r.purpose in EXAMPLES]
    if args.resume and os.path.exists(args.out):
        done = {request.key() for request, _ in _load([args.out])}
        requests = [r for r in requests if r.key() not in done]
    try:
        llm = make_llm(args.llm, args.model, args.record, None, args.api_key_env, args.llm_timeout,
                       text_only=args.llm_text_only)
    except LLMError as exc:
        raise CommandError(str(exc)) from None

    def ask(request):
        try:
            return record_line(request, llm.complete(request))
        except LLMError as exc:  # a model that did not answer: the corpus would be a list of its failures
            raise CommandError(f"corpus collect: the LLM failed on a {request.purpose} request, so nothing was "
                               f"written (--resume keeps what an earlier run wrote): {exc}") from None

    # Staged: the corpus lands whole when every request was answered; Ctrl-C or a failure leaves --out as it was.
    staged = files.staged_append(args.out, keep=args.resume)
    written, start = 0, time.perf_counter()
    with open(staged, "a", encoding="utf-8", newline="\n") as out:
        for line in bounds.ordered_map(ask, requests, args.concurrency):  # in the fixed order
            out.write(line + "\n")
            written += 1
    wall = time.perf_counter() - start
    print(f"corpus: {written} of {len(requests)} requests answered into {args.out} in {wall:.1f} s "
          f"({written / wall if wall > 0 else 0.0:.3f} calls/s, {args.concurrency} in flight)")
    return 0


def _rates(args) -> int:
    from reference.harness import files
    from reference.harness.parse_audit import audit

    rates, log = audit(_load([args.corpus]))
    table = {purpose: rate.as_dict() for purpose, rate in rates.items()}
    if args.log:
        files.check_paths({"--log": args.log}, {"the corpus read": args.corpus})
        files.atomic_write_text(args.log, "".join(json.dumps(e, sort_keys=True) + "\n" for e in log))
    if args.json:
        print(json.dumps({"corpus": args.corpus.name, "parse_rate": table}, sort_keys=True))
        return 0
    print(f"{'purpose':18s} {'rate':>5s} {'parsed':>7s}  reasons")
    for purpose, rate in table.items():
        shown = "-" if rate["rate"] is None else f"{rate['rate']:.2f}"
        reasons = "; ".join(f"{k} x{v}" for k, v in rate["reasons"].items())
        print(f"{purpose:18s} {shown:>5s} {rate['parsed']:>3d}/{rate['answers']:<3d}  {reasons}")
    return 0
