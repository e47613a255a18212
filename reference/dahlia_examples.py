"""DAHLIA's in-context examples (Sec. III-B.4, Appendix A "Task Examples"): a curriculum and a wider pool.

"Earlier examples demonstrate basic compositions (e.g. stack_blocks(objs, pos)), while
later ones introduce richer constraints (e.g. color-conditioned stacking via
stack_blocks_by_color(objs, pos, target_color))". Each example is written against our
API (worlds/tabletop/api.py as documented in the prompt) and the LMPs of Table II;
its comments are the chain-of-thought cues.

Apart from the test (Sec. IV: "No task-specific examples from this set are included in
the in-context prompts"): every example is written on a scene of the original pool
(A-J) generated at a seed of its own range (`EXAMPLE_SEEDS`, which no benchmark
reaches), with an instruction of its own wording; none teaches the structure of an
unseen task (grids, circles, lines, L-fixtures, groups, counting). `scene` names the
(task, seed) it was written on: tests/test_dahlia_examples.py runs every example
there and checks that no example nearly equals any benchmark episode.

`CURRICULUM` is the ordered set DAHLIA's prompt shows; `POOL` is the larger set the
random variants draw from (DAHLIA (random): "randomly selected in-context examples").
"""

from __future__ import annotations

from dataclasses import dataclass

from reference.quoting import quote_list

# Seeds of the example scenes; benchmarks use seeds 0..N-1 with N below this (reference/commands/dahlia.py).
EXAMPLE_SEEDS = range(1_000_000, 1_001_000)


@dataclass(frozen=True)
class Example:
    complexity: int  # the curriculum rank: 1 is the simplest
    title: str  # Appendix A: "# 1. example with block placement at the target position"
    scene: tuple[str, int]  # (task, seed) whose initial objects the example was written for
    objects: tuple[str, ...]
    instruction: str
    code: str  # the plan; every comment line is a chain-of-thought cue

    def render(self, cot: bool = True) -> str:
        """The example as the prompt shows it; ``cot=False`` drops the reasoning comments."""
        body = self.code if cot else strip_cot(self.code)
        return f"objects = {quote_list(self.objects)}\n# {self.instruction}\n{body.rstrip()}"


def strip_cot(code: str) -> str:
    """Remove the chain-of-thought comment lines of an example (DAHLIA Sec. IV: 'omits CoT guidance')."""
    return "\n".join(line for line in code.splitlines() if not line.strip().startswith("#")) + "\n"


STACK_BLOCKS = """\
def stack_blocks(objs, base):
    below = base
    for obj in objs:
        put_first_on_second(obj, below)
        below = obj
"""

CURRICULUM: tuple[Example, ...] = (
    Example(1, "example with block placement at the target position", ("F", 1_000_001),
            ("small purple block with obj_id 1", "small blue block with obj_id 2", "small purple block with obj_id 3",
             "small blue block with obj_id 4", "small green block with obj_id 5"),
            "Put the purple blocks somewhere in the top right area.",
            """\
# Think: which objects? Only the purple blocks; ask parse_obj_name for a list of names.
blocks = parse_obj_name('movable purple blocks, return result as list of object names', f'objects = {get_obj_names()}')
# Think: where? The top right area as a box [x_min, y_min, x_max, y_max].
area = parse_position('the 2d bounding box of the top right area, return result as list of [x_min, y_min, x_max, y_max]')
# Think: each block needs its own free spot inside the area.
for block in blocks:
    pos = get_random_free_pos(targ=None, search_area=area)
    put_first_on_second(block, pos)
"""),
    Example(2, "example with multiple blocks stacked on each other in a target zone", ("A", 1_000_000),
            ("pink zone with obj_id 1", "green zone with obj_id 2", "small pink block with obj_id 3",
             "small green block with obj_id 4", "small yellow block with obj_id 5", "small orange block with obj_id 6"),
            "Build one tower out of every block, standing on the green zone.",
            "# Think: a stack is built bottom-up: the first block goes on the zone, each next one on the block before.\n"
            + STACK_BLOCKS + """\
# Think: the blocks are every name with 'block'; the zone is the green one.
blocks = [name for name in get_obj_names() if 'block' in name]
zone = parse_obj_name('the green zone, return one object name', f'objects = {get_obj_names()}')
stack_blocks(blocks, zone)
"""),
    Example(3, "example with blocks sorted by size into two zones", ("B", 1_000_002),
            ("purple zone with obj_id 1", "blue zone with obj_id 2", "brown zone with obj_id 3",
             "big orange block with obj_id 4", "big blue block with obj_id 5", "big red block with obj_id 6",
             "big yellow block with obj_id 7", "small yellow block with obj_id 8", "small blue block with obj_id 9"),
            "Make a tower of the big blocks on the brown zone and a tower of the small ones on the purple zone.",
            STACK_BLOCKS + """\
# Think: the size is the first word of a block's name ('big' 0.06 m, 'small' 0.04 m).
names = get_obj_names()
big = [n for n in names if n.startswith('big ') and 'block' in n]
small = [n for n in names if n.startswith('small ') and 'block' in n]
# Think: two independent stacks, one per zone; the blue zone is a distractor.
stack_blocks(big, 'brown zone with obj_id 3')
stack_blocks(small, 'purple zone with obj_id 1')
"""),
    Example(4, "example with color-conditioned stacking", ("C", 1_000_000),
            ("red zone with obj_id 1", "blue zone with obj_id 2", "small red block with obj_id 3",
             "small blue block with obj_id 4", "small red block with obj_id 5", "small blue block with obj_id 6",
             "small cyan block with obj_id 7", "small yellow block with obj_id 8"),
            "Pile up the blue blocks on the blue zone and leave everything else alone.",
            STACK_BLOCKS + """\
# Think: reuse stack_blocks, but first keep only the blocks whose colour word matches.
def stack_blocks_by_color(objs, base, target_color):
    chosen = [o for o in objs if 'block' in o and o.split(' ')[1] == target_color]
    stack_blocks(chosen, base)
# Think: the colour is the second word of 'small blue block with obj_id 4'; the other blocks stay.
stack_blocks_by_color(get_obj_names(), 'blue zone with obj_id 2', 'blue')
"""),
    Example(5, "example with blocks put into bowls of the same color", ("H", 1_000_002),
            ("blue bowl with obj_id 1", "orange bowl with obj_id 2", "green bowl with obj_id 3",
             "small blue block with obj_id 4", "small orange block with obj_id 5", "small green block with obj_id 6",
             "small pink block with obj_id 7"),
            "Drop each block into the bowl that shares its color, if there is one.",
            """\
names = get_obj_names()
bowls = [n for n in names if 'bowl' in n]
# Think: pair every block with the bowl that shares its colour word; a block without such a bowl stays.
for block in [n for n in names if 'block' in n]:
    color = block.split(' ')[1]
    matching = [b for b in bowls if b.split(' ')[0] == color]
    if matching:
        put_first_on_second(block, matching[0])
"""),
    Example(6, "example with blocks of one size moved between areas", ("G", 1_000_001),
            ("big yellow block with obj_id 1", "big purple block with obj_id 2", "big pink block with obj_id 3",
             "big purple block with obj_id 4", "small green block with obj_id 5", "big red block with obj_id 6"),
            "Carry the big blocks that lie in the right half of the table over to the bottom left area.",
            """\
# Think: the right half is y > 0 (right: y+); 'big' is the first word of a block's name.
area = parse_position('the 2d bounding box of the bottom left area, return result as list of [x_min, y_min, x_max, y_max]')
for block in [n for n in get_obj_names() if n.startswith('big ') and 'block' in n]:
    # Think: read the position first; only blocks that start on the right move.
    x, y, z = get_obj_pos(block)[0]
    if y > 0:
        put_first_on_second(block, get_random_free_pos(targ=None, search_area=area))
"""),
    Example(7, "example with hidden objects uncovered before stacking", ("A", 1_000_001),
            ("pink zone with obj_id 1", "purple zone with obj_id 2", "small orange block with obj_id 4",
             "small red block with obj_id 5", "gray cloth with obj_id 6"),
            "Put every block into a single tower on the purple zone, the ones under covers too.",
            STACK_BLOCKS + """\
# Think: a cloth or a basket may hide blocks; move every cover to a free spot first.
for cover in [n for n in get_obj_names() if 'cloth' in n or 'basket' in n]:
    put_first_on_second(cover, get_random_free_pos(targ=None))
# Think: only now ask for the names again, so the uncovered blocks are included.
blocks = [n for n in get_obj_names() if 'block' in n]
stack_blocks(blocks, 'purple zone with obj_id 2')
"""),
    Example(8, "example with blocks selected by size and color family", ("D", 1_000_002),
            ("green zone with obj_id 1", "big yellow block with obj_id 2", "small red block with obj_id 3",
             "big yellow block with obj_id 4", "big green block with obj_id 5", "big red block with obj_id 6",
             "big purple block with obj_id 7", "big cyan block with obj_id 8"),
            "Build a tower on the green zone from the large blocks whose colors are warm; leave the rest in place.",
            STACK_BLOCKS + """\
# Think: warm colours are red, orange, yellow, pink and brown; the others are not.
warm = ['red', 'orange', 'yellow', 'pink', 'brown']
names = get_obj_names()
# Think: two conditions at once: the size word first, then the colour word.
chosen = [n for n in names if 'block' in n and n.startswith('big ') and n.split(' ')[1] in warm]
stack_blocks(chosen, 'green zone with obj_id 1')
"""),
)

# The wider pool the random variants draw from: the curriculum and four more examples of the original pool.
EXTRA: tuple[Example, ...] = (
    Example(9, "example with blocks chosen by their position relative to a reference block", ("E", 1_000_001),
            ("orange zone with obj_id 1", "small red block with obj_id 2", "small blue block with obj_id 3",
             "small green block with obj_id 4", "small yellow block with obj_id 5", "small orange block with obj_id 6"),
            "Make a tower in the orange zone of the blocks whose y is more than 0.05 above the red block's y.",
            STACK_BLOCKS + """\
# Think: the reference block's position first; then compare the y coordinate of every other block.
ref = 'small red block with obj_id 2'
ref_y = get_obj_pos(ref)[0][1]
chosen = [n for n in get_obj_names() if 'block' in n and n != ref and get_obj_pos(n)[0][1] - ref_y > 0.05]
stack_blocks(chosen, 'orange zone with obj_id 1')
"""),
    Example(10, "example with blocks put into bowls of another color", ("I", 1_000_002),
            ("cyan bowl with obj_id 1", "red bowl with obj_id 2", "blue bowl with obj_id 3", "orange bowl with obj_id 4",
             "small cyan block with obj_id 5", "small red block with obj_id 6", "small blue block with obj_id 7"),
            "Give every block a bowl whose color differs from its own, one block per bowl.",
            """\
names = get_obj_names()
bowls = [n for n in names if 'bowl' in n]
used = []
# Think: a bowl qualifies when its colour word differs and no block went into it yet.
for block in [n for n in names if 'block' in n]:
    options = [b for b in bowls if b.split(' ')[0] != block.split(' ')[1] and b not in used]
    if options:
        used.append(options[0])
        put_first_on_second(block, options[0])
"""),
    Example(11, "example with a stack whose colors alternate", ("J", 1_000_002),
            ("orange zone with obj_id 1", "small purple block with obj_id 2", "small pink block with obj_id 3",
             "small purple block with obj_id 4", "small pink block with obj_id 5", "small purple block with obj_id 6"),
            "Build a tower on the orange zone whose color switches between purple and pink at every level, purple "
            "at the bottom.",
            STACK_BLOCKS + """\
# Think: two lists by colour, then interleave them starting with purple.
purple = [n for n in get_obj_names() if ' purple block' in n]
pink = [n for n in get_obj_names() if ' pink block' in n]
order = []
for i in range(max(len(purple), len(pink))):
    order += purple[i:i + 1] + pink[i:i + 1]
stack_blocks(order, 'orange zone with obj_id 1')
"""),
    Example(12, "example with every block moved out of one area", ("F", 1_000_002),
            ("small pink block with obj_id 1", "small blue block with obj_id 2", "small orange block with obj_id 3",
             "small blue block with obj_id 4", "small orange block with obj_id 5", "small orange block with obj_id 6",
             "small green block with obj_id 7"),
            "Clear the rear half of the table: every block there goes to the front right area.",
            """\
# Think: rear is x- so the rear half is x < 0.5; the front right area is x > 0.5, y > 0.
area = parse_position('the 2d bounding box of the bottom right area, return result as list of [x_min, y_min, x_max, y_max]')
for block in [n for n in get_obj_names() if 'block' in n]:
    x, y, z = get_obj_pos(block)[0]
    if x < 0.5:
        put_first_on_second(block, get_random_free_pos(targ=None, search_area=area))
"""),
)

POOL: tuple[Example, ...] = CURRICULUM + EXTRA
