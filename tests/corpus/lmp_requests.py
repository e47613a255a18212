"""A scripted recording of the LMP requests no benchmark recording holds (parse_position, parse_completion).

The scripted plans never call these two LMPs (only the curriculum examples do), so the corpus takes
their requests from this recording instead: `dahlia.LMPs` itself builds each request (the same
prompt a plan's call would send) on the scene of each seen task, answered by the scripted tabletop
LLM. Run from the repository root: ``python tests/corpus/lmp_requests.py OUT.jsonl``.
"""

import sys
from pathlib import Path

from llm_stub.recorded import RecordingLLM
from llm_stub.tabletop import ScriptedTabletopLLM
from reference import dahlia
from reference.harness.tabletop import TabletopWorld, plan_interface, tabletop_env

TASKS = "ABCDEFGHIJ"
AREAS = ("top left", "top right", "bottom left", "bottom right", "middle")


def main(out: Path) -> None:
    out.unlink(missing_ok=True)
    llm = RecordingLLM(ScriptedTabletopLLM(), out)
    for number, task in enumerate(TASKS):
        env = tabletop_env(task, 0)
        world = TabletopWorld(env)
        lmps = dahlia.LMPs(llm, plan_interface(env.api), 0)
        area = AREAS[number % len(AREAS)]
        for call in (
                lambda: lmps.parse_position(f"the 2d bounding box of the {area} area, return result as list of "
                                            "[x_min, y_min, x_max, y_max]"),
                lambda: lmps.parse_position(f"the position 0.1 m left of the centre of the {area} area as [x, y, z]"),
                lambda: lmps.parse_completion(world.instruction, f"objects = {world.object_names()}")):
            try:
                call()
            except dahlia.LMPError:
                pass  # the request is recorded either way


if __name__ == "__main__":
    main(Path(sys.argv[1]))
