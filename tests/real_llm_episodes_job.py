"""The work of tests/test_real_llm_episodes.py, run beside the suite (tests/beside.py): python THIS OUT_DIR.

Starts SmolLM2-135M on llama.cpp's server (or uses the one `lhref local-llm run -- pytest` passes in
LHREF_LLM_URL), runs one TTA* and one open-loop DAHLIA episode against it with --record, replays each recording
with --llm replay:, and writes every status, output and recording path to OUT_DIR/result.json. The
server gets every core but one, the one pytest runs on. Each command runs as its own process, as a
user runs it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from real_llm import missing_real_llm  # tests/, this script's folder, is on sys.path

EPISODES = {
    "tta": ["tta", "--split", "base", "--difficulty", "simple", "--task", "0", "--json"],
    # Open loop (planner-only): the code plan and the helper programs it asks for. A reporter call would
    # add a 4,800-token prompt, about two minutes of one core here (~50 prompt tokens/s, measured), for a
    # path the recorded transcripts replay (fixtures/recorded/) and fake servers test (test_openai_compat).
    "dahlia": ["dahlia", "--task", "A", "--seed", "0", "--variant", "planner-only", "--json"],
}
ROOT = Path(__file__).resolve().parent.parent


def lhref(argv: list[str]) -> dict:
    done = subprocess.run([sys.executable, "-m", "reference", *argv], capture_output=True, text=True, cwd=ROOT,
                          stdin=subprocess.DEVNULL)
    return {"status": done.returncode, "out": done.stdout, "err": done.stderr}


def record_then_replay(base_url: str, model: str, argv: list[str], path: Path) -> dict:
    record = lhref([*argv, "--llm", f"openai:{base_url}", "--model", model, "--llm-timeout", "600",
                    "--llm-text-only", "--record", str(path)])
    replay = lhref([*argv, "--llm", f"replay:{path}"]) if record["status"] == 0 else None
    return {"record": record, "replay": replay, "recording": str(path)}


def run(out: Path, base_url: str, model: str) -> dict:
    return {name: record_then_replay(base_url, model, argv, out / f"{name}.jsonl") for name, argv in EPISODES.items()}


def main() -> int:
    out = Path(sys.argv[1])
    missing = missing_real_llm()
    if missing:
        result = {"missing": missing}
    elif os.environ.get("LHREF_LLM_URL"):
        from llm_stub.local_server import SMOLLM2_NAME
        result = run(out, os.environ["LHREF_LLM_URL"], os.environ.get("LHREF_LLM_MODEL", SMOLLM2_NAME))
    else:
        from llm_stub.local_server import LocalServer
        with LocalServer(threads=max(1, (os.cpu_count() or 2) - 1), log=out / "server.log") as server:
            result = run(out, server.base_url, server.name)
    (out / "result.json").write_text(json.dumps(result), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
