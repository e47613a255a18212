"""`lhref golden regen` under PYTHONHASHSEED 0 and 4242, beside the suite (tests/beside.py).

python THIS OUT_DIR: each regen writes OUT_DIR/<seed>/ in a process of its own, one after the other;
OUT_DIR/result.json holds each one's exit status, stderr and folder. tests/test_golden.py compares the
folders with fixtures/golden byte for byte.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

SEEDS = ("0", "4242")
ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    out = Path(sys.argv[1])
    result = {}
    for seed in SEEDS:
        folder = out / seed
        done = subprocess.run([sys.executable, "-m", "reference", "golden", "regen", "--out", str(folder)],
                              cwd=ROOT, capture_output=True, text=True, stdin=subprocess.DEVNULL,
                              env={**os.environ, "PYTHONHASHSEED": seed})
        result[seed] = {"status": done.returncode, "err": done.stderr, "folder": str(folder)}
    (out / "result.json").write_text(json.dumps(result), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
