"""DAHLIA's in-context curriculum (Sec. III-B.4, Appendix A "Task Examples"): plans ordered simple -> complex.

"Earlier examples demonstrate basic compositions (e.g. stack_blocks(objs, pos)), while
later ones introduce richer constraints (e.g. color-conditioned stacking via
stack_blocks_by_color(objs, pos, target_color)), and may further include alignment
requirements such as rotation-aware placements." Each example is written against our
API (worlds/tabletop/api.py as documented in the prompt) and the LMPs of Table II;
its comments are the chain-of-thought cues. `scene` names the tabletop task and
seed the example was written on: tests/test_dahlia_examples.py runs every example
there in the sandbox. Examples never use the instructions of G1-G10 (unseen tasks).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Example:
    complexity: int  # the curriculum rank: 1 is the simplest
    title: str  # Appendix A: "# 1. example with block placement at the target position"
    scene: tuple[str, int]  # (task, seed) whose initial objects the example was written for
    objects: tuple[str, ...]
    instruction: str
    code: str  # the plan; every comment line is a chain-of-thought cue

    def render(self, cot: bool = True) -> str:
        """The example as the prompt shows it; ``cot=False`` drops the reasoning comments (DAHLIA (random))."""
        body = self.code if cot else strip_cot(self.code)
        return f"objects = {list(self.objects)!r}\n# {self.instruction}\n{body.rstrip()}"


def strip_cot(code: str) -> str:
    """Remove the chain-of-thought comment lines of an example (DAHLIA Sec. IV: 'omits CoT guidance')."""
    return "\n".join(line for line in code.splitlines() if not line.strip().startswith("#")) + "\n"


CURRICULUM: tuple[Example, ...] = (
    Example(1, "example with block placement at the target position", ("F", 1),
            ("small yellow block with obj_id 1", "small yellow block with obj_id 2", "small orange block with obj_id 3",
             "small yellow block with obj_id 4", "small purple block with obj_id 5", "small green block with obj_id 6",
             "small cyan block with obj_id 7"),
            "Put the yellow blocks in the top right area.",
            """\
# Think: which objects? Only the yellow blocks; ask parse_obj_name for a list of names.
blocks = parse_obj_name('movable yellow blocks, return result as list of object names', f'objects = {get_obj_names()}')
# Think: where? The top right area as a box [x_min, y_min, x_max, y_max].
area = parse_position('the 2d bounding box of the top right area, return result as list of [x_min, y_min, x_max, y_max]')
# Think: each block needs its own free spot inside the area.
for block in blocks:
    pos = get_random_free_pos(targ=None, search_area=area)
    put_first_on_second(block, pos)
"""),
    Example(2, "example with multiple blocks stacked on each other in a target zone", ("A", 0),
            ("blue zone with obj_id 1", "pink zone with obj_id 2", "small red block with obj_id 3",
             "small blue block with obj_id 4", "small yellow block with obj_id 5", "small orange block with obj_id 6"),
            "Stack all the blocks in the blue zone.",
            """\
# Think: a stack is built bottom-up: the first block goes on the zone, each next one on the block before.
def stack_blocks(objs, base):
    below = base
    for obj in objs:
        put_first_on_second(obj, below)
        below = obj
# Think: the blocks are every name with 'block'; the zone is the blue one.
blocks = [name for name in get_obj_names() if 'block' in name]
zone = parse_obj_name('the blue zone, return one object name', f'objects = {get_obj_names()}')
stack_blocks(blocks, zone)
"""),
    Example(3, "example with blocks sorted by size into two zones", ("B", 1),
            ("orange zone with obj_id 1", "cyan zone with obj_id 2", "red zone with obj_id 3",
             "big orange block with obj_id 4", "small red block with obj_id 5", "small yellow block with obj_id 6",
             "small yellow block with obj_id 7", "small purple block with obj_id 8"),
            "Stack the big blocks in the orange zone and the small blocks in the cyan zone.",
            """\
def stack_blocks(objs, base):
    below = base
    for obj in objs:
        put_first_on_second(obj, below)
        below = obj
# Think: the size is the first word of a block's name ('big' 0.06 m, 'small' 0.04 m).
names = get_obj_names()
big = [n for n in names if n.startswith('big ') and 'block' in n]
small = [n for n in names if n.startswith('small ') and 'block' in n]
# Think: two independent stacks, one per zone; the red zone is a distractor.
stack_blocks(big, 'orange zone with obj_id 1')
stack_blocks(small, 'cyan zone with obj_id 2')
"""),
    Example(4, "example with color-conditioned stacking", ("C", 3),
            ("green zone with obj_id 1", "purple zone with obj_id 2", "red zone with obj_id 3",
             "small green block with obj_id 4", "small purple block with obj_id 5", "small red block with obj_id 6",
             "small green block with obj_id 7", "small purple block with obj_id 8", "small red block with obj_id 9",
             "small yellow block with obj_id 10"),
            "Stack the green blocks in the green zone.",
            """\
def stack_blocks(objs, base):
    below = base
    for obj in objs:
        put_first_on_second(obj, below)
        below = obj
# Think: reuse stack_blocks, but first keep only the blocks whose colour word matches.
def stack_blocks_by_color(objs, base, target_color):
    chosen = [o for o in objs if 'block' in o and o.split(' ')[1] == target_color]
    stack_blocks(chosen, base)
# Think: the colour is the second word of 'small green block with obj_id 3'; leave the other blocks alone.
stack_blocks_by_color(get_obj_names(), 'green zone with obj_id 1', 'green')
"""),
    Example(5, "example with blocks put into bowls of the same color", ("H", 2),
            ("pink bowl with obj_id 1", "orange bowl with obj_id 2", "cyan bowl with obj_id 3",
             "small pink block with obj_id 4", "small orange block with obj_id 5", "small cyan block with obj_id 6",
             "small yellow block with obj_id 7"),
            "Put each block into the bowl of the same color.",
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
    Example(6, "example with rotation-aware placement in a zone", ("A", 1),
            ("green zone with obj_id 1", "red zone with obj_id 2", "small blue block with obj_id 3",
             "small green block with obj_id 4", "small yellow block with obj_id 5"),
            "Put the blocks in a row inside the green zone, aligned with the zone.",
            """\
zone = 'green zone with obj_id 1'
# Think: the zone is rotated; turn its quaternion into a yaw angle about z+.
cx, cy, cz = get_obj_pos(zone)[0]
q = get_obj_rot(zone)[0]
yaw = math.atan2(2 * (q[3] * q[2] + q[0] * q[1]), 1 - 2 * (q[1] ** 2 + q[2] ** 2))
blocks = [n for n in get_obj_names() if 'block' in n]
# Think: sizes matter: a block's edge comes from its bounding box; leave a 5 mm gap between blocks.
bb = get_bbox(blocks[0])
step = (bb[5] - bb[2]) + 0.005
for i, block in enumerate(blocks):
    # Think: offset i along the zone's own x axis, centred on the zone, and keep the zone's rotation.
    d = (i - (len(blocks) - 1) / 2) * step
    pose = [[cx + math.cos(yaw) * d, cy + math.sin(yaw) * d, 0.0], q]
    put_first_on_second(block, pose)
"""),
    Example(7, "example with hidden objects uncovered before stacking", ("A", 2),
            ("orange zone with obj_id 1", "yellow zone with obj_id 2", "small red block with obj_id 3",
             "small orange block with obj_id 5", "gray cloth with obj_id 6"),
            "Stack all the blocks, also the hidden ones, in the orange zone.",
            """\
def stack_blocks(objs, base):
    below = base
    for obj in objs:
        put_first_on_second(obj, below)
        below = obj
# Think: a cloth or a basket may hide blocks; move every cover to a free spot first.
for cover in [n for n in get_obj_names() if 'cloth' in n or 'basket' in n]:
    put_first_on_second(cover, get_random_free_pos(targ=None))
# Think: only now ask for the names again, so the uncovered blocks are included.
blocks = [n for n in get_obj_names() if 'block' in n]
stack_blocks(blocks, 'orange zone with obj_id 1')
"""),
    Example(8, "example with a geometric pattern: an evenly spaced line", ("A", 3),
            ("pink zone with obj_id 1", "orange zone with obj_id 2", "small blue block with obj_id 3",
             "small pink block with obj_id 4", "small yellow block with obj_id 5", "small purple block with obj_id 6",
             "small orange block with obj_id 7"),
            "Arrange the blocks on a line through the table centre from left to right, with a gap of one block "
            "size between neighbours.",
            """\
# Think: the table centre in table coordinates comes from denormalize([0.5, 0.5]).
cx, cy = denormalize([0.5, 0.5])
blocks = [n for n in get_obj_names() if 'block' in n]
# Think: left to right is y- to y+; centre-to-centre spacing = edge + gap = 2 * edge.
bb = get_bbox(blocks[0])
edge = bb[4] - bb[1]
n = len(blocks)
for i in range(n):
    # Think: slot i is offset by (i - (n - 1) / 2) spacings, so the row is centred; i runs 0..n-1, not 1..n.
    y = cy + (i - (n - 1) / 2) * 2 * edge
    put_first_on_second(blocks[i], [cx, y, edge / 2])
"""),
)
