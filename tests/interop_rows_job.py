"""The interop rows of tests/household/test_household_interop.py, computed beside the suite (tests/beside.py).

python THIS OUT_DIR: replays every gold program of virtualhome-eval through VirtualHome's evolving_graph
and through worlds.household (`worlds.household.interop.compare`) and writes the rows to OUT_DIR/result.json,
or which package is missing.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path


def main() -> int:
    missing = [name for name in ("virtualhome_eval", "networkx") if importlib.util.find_spec(name) is None]
    if missing:
        result = {"missing": missing}
    else:
        from worlds.household import interop

        programs = interop.load_programs()
        result = {"programs": len(programs), "rows": interop.compare(programs)}
    (Path(sys.argv[1]) / "result.json").write_text(json.dumps(result), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
