"""Code-plan skills of the scripted tabletop LLM: one template per task family, with its slips.

Each skill writes a complete Python plan against DAHLIA's API (Table I) the way the
prompt documents it, modelled on the tabletop oracle solutions
(worlds/tabletop/tasks/skills.py). A `Slips` value says which documented mistakes
this sample makes (docs/llm-stub.md, tabletop card): wrong colour or size parsing,
off-by-one geometry, a concept error (a misread constraint), forgetting hidden
objects, calling a helper it does not define, a syntax error.
"""

from __future__ import annotations

from dataclasses import dataclass

from llm_stub.tabletop.tasks import AREAS, COOL, SIZES, WARM

STACK_DEF = """\
def stack_blocks(objs, base):
    below = base
    for obj in objs:
        put_first_on_second(obj, below)
        below = obj
"""
REVEAL = """\
# Think: covers may hide blocks; move them away first, then read the names again.
for cover in [n for n in get_obj_names() if 'cloth' in n or 'basket' in n]:
    put_first_on_second(cover, get_random_free_pos(targ=None))
"""
YAW_OF = """\
def yaw_of(name):
    q = get_obj_rot(name)[0]
    return math.atan2(2 * (q[3] * q[2] + q[0] * q[1]), 1 - 2 * (q[1] ** 2 + q[2] ** 2))
"""
PLACE_IN_FRAME = """\
def place_in_frame(block, origin, lx, ly):
    ox, oy, oz = get_obj_pos(origin)[0]
    a = yaw_of(origin)
    put_first_on_second(block, [[ox + math.cos(a) * lx - math.sin(a) * ly, oy + math.sin(a) * lx + math.cos(a) * ly, 0.0], get_obj_rot(origin)[0]])
"""
HELPERS = {"stack_blocks": STACK_DEF, "yaw_of": YAW_OF, "place_in_frame": PLACE_IN_FRAME}


@dataclass(frozen=True)
class Slips:
    colour: bool = False
    size: bool = False
    geometry: bool = False
    concept: bool = False
    forget: bool = False
    helper: bool = False
    syntax: bool = False

    def names(self) -> list[str]:
        return [k for k in ("colour", "size", "geometry", "concept", "forget", "helper", "syntax") if getattr(self, k)]


OF_COLOUR = "' ' + colour + ' block' in n"  # a plan-side filter on its variable `colour`


def _blocks(cond: str = "") -> str:
    return f"[n for n in get_obj_names() if ' block ' in n{' and ' + cond if cond else ''}]"


def _zone(colour: str) -> str:
    return f"[n for n in get_obj_names() if n.startswith('{colour} zone')][0]"


def _zone_by_lmp(colour: str) -> str:
    """Appendix A's advice: 'When you are not sure about objects ... use parse_obj_name()'."""
    return f"parse_obj_name('the {colour} zone, return one object name', f'objects = {{get_obj_names()}}')"


def _trim(expr: str, slip: bool) -> str:
    """Off-by-one: the last element is dropped."""
    return f"{expr}[:-1]" if slip else expr


class Writer:
    """Builds one plan: slots from the instruction, the slips, other colours the plan could confuse."""

    def __init__(self, slots: tuple[str, ...], slips: Slips, colours_in_scene: list[str], has_covers: bool,
                 use_lmps: bool = False):
        self.slots, self.slips, self.colours, self.covers = slots, slips, colours_in_scene, has_covers
        self.use_lmps = use_lmps  # the prompt's rules advise parse_obj_name(): zones are resolved through it

    def zone(self, colour: str) -> str:
        return _zone_by_lmp(colour) if self.use_lmps else _zone(colour)

    def colour(self, colour: str) -> str:
        """Wrong colour parsing: another colour of the scene (the nearest in the list)."""
        if not self.slips.colour:
            return colour
        others = [c for c in self.colours if c != colour]
        return others[0] if others else colour

    def size(self, size: str) -> str:
        return {"big": "small", "small": "big"}[size] if self.slips.size else size

    def header(self, helpers: tuple[str, ...]) -> str:
        text = "" if self.slips.helper else "".join(HELPERS[h] for h in helpers)
        if self.covers and not self.slips.forget:
            text += REVEAL
        return text

    # -- original pool (A-J) ---------------------------------------------------------------
    def stack_all(self) -> str:
        (colour,) = self.slots
        return self.header(("stack_blocks",)) + (
            "# Think: all blocks, bottom-up, in the target zone.\n"
            f"blocks = {_trim(_blocks(), self.slips.geometry or self.slips.concept)}\n"
            f"stack_blocks(blocks, {self.zone(self.colour(colour))})\n")

    def stack_by_size(self) -> str:
        big_zone, small_zone = self.slots
        if self.slips.concept:
            big_zone, small_zone = small_zone, big_zone
        big_prefix, small_prefix = self.size("big") + " ", self.size("small") + " "
        return self.header(("stack_blocks",)) + (
            "# Think: the size is the first word of a block name; one stack per size.\n"
            f"big = {_blocks(f'n.startswith({big_prefix!r})')}\n"
            f"small = {_blocks(f'n.startswith({small_prefix!r})')}\n"
            f"stack_blocks({_trim('big', self.slips.geometry)}, {self.zone(self.colour(big_zone))})\n"
            f"stack_blocks(small, {self.zone(small_zone)})\n")

    def stack_by_colour(self) -> str:
        zones = "[n for n in get_obj_names() if ' zone ' in n]"
        return self.header(("stack_blocks",)) + (
            "# Think: one stack per zone, of the blocks sharing the zone's colour word.\n"
            f"for zone in {_trim(zones, self.slips.geometry)}:\n"
            f"    colour = zone.split(' ')[{1 if self.slips.concept else 0}]\n"
            f"    stack_blocks({_blocks(OF_COLOUR)}, zone)\n")

    def stack_selected(self) -> str:
        size_word, colour_type, zone_colour = self.slots
        size = self.size(SIZES.get(size_word, "small"))
        palette = list(WARM if colour_type == "warm" else COOL)
        if self.slips.colour:
            palette = palette[:-2] + list((COOL if colour_type == "warm" else WARM)[:1])
        cond = f"n.startswith('{size} ')" + ("" if self.slips.concept else f" and n.split(' ')[1] in {palette!r}")
        return self.header(("stack_blocks",)) + (
            f"# Think: only {size_word} blocks whose colour is {colour_type}; leave the others alone.\n"
            f"chosen = {_trim(_blocks(cond), self.slips.geometry)}\n"
            f"stack_blocks(chosen, {self.zone(zone_colour)})\n")

    def stack_relative(self) -> str:
        rel, ref, _, threshold, zone_colour = self.slots
        axis, sign = {"left": (1, -1), "right": (1, 1), "front": (0, 1), "rear": (0, -1)}.get(rel, (1, 1))
        if self.slips.geometry:
            sign = -sign  # left/right (or front/rear) confused with the other side
        limit = "0.0" if self.slips.concept else threshold
        return self.header(("stack_blocks",)) + (
            f"ref = {_blocks(repr(' ' + self.colour(ref) + ' block') + ' in n')}[0]\n"
            "ref_pos = get_obj_pos(ref)[0]\n"
            f"# Think: '{rel}' is axis {'xy'[axis]} with sign {sign:+d}; keep blocks farther than {threshold}.\n"
            f"chosen = [n for n in {_blocks()} if n != ref and {sign} * (get_obj_pos(n)[0][{axis}] - ref_pos[{axis}]) > {limit}]\n"
            f"stack_blocks(chosen, {self.zone(zone_colour)})\n")

    def move_area(self, size: str | None = None, pos1: str = "", pos2: str = "") -> str:
        if size is None:
            pos1, pos2 = self.slots
        src = list(AREAS.get(pos1, AREAS["top left"]))
        if self.slips.geometry:  # top/bottom confused: the source box is mirrored in x
            src = [1.0 - src[2], src[1], 1.0 - src[0], src[3]]
        dst = AREAS.get(pos2, AREAS["top left"])
        if self.slips.concept:  # the two areas swapped: moves from POS2 to POS1
            src, dst = list(dst), AREAS.get(pos1, AREAS["top left"])
        dst = [dst[0] + 0.02, dst[1] + 0.02, dst[2] - 0.02, dst[3] - 0.02]
        cond = f"n.startswith('{self.size(size)} ')" if size else ""
        return self.header(()) + (
            f"src = {src!r}\ndst = {dst!r}\n"
            "# Think: a block is in the source area when its x and y fall inside the box.\n"
            f"for block in {_blocks(cond)}:\n"
            "    x, y, z = get_obj_pos(block)[0]\n"
            "    if src[0] <= x < src[2] and src[1] <= y < src[3]:\n"
            "        put_first_on_second(block, get_random_free_pos(targ=None, search_area=dst))\n")

    def move_size_area(self) -> str:
        size_word, pos1, pos2 = self.slots
        return self.move_area(SIZES.get(size_word, "small"), pos1, pos2)

    def bowls_matching(self) -> str:
        word = 2 if self.slips.concept else 1  # off by one word: 'block' instead of the colour
        return self.header(()) + (
            "bowls = [n for n in get_obj_names() if ' bowl ' in n]\n"
            f"for block in {_trim(_blocks(), self.slips.geometry)}:\n"
            f"    matching = [b for b in bowls if b.split(' ')[0] == block.split(' ')[{word}]]\n"
            "    if matching:\n"
            "        put_first_on_second(block, matching[0])\n")

    def bowls_mismatching(self) -> str:
        distinct = "" if self.slips.concept else " and b not in used"
        return self.header(()) + (
            "# Think: every block needs a bowl of another colour, and no bowl takes two blocks.\n"
            "bowls = [n for n in get_obj_names() if ' bowl ' in n]\n"
            "used = []\n"
            f"for block in {_trim(_blocks(), self.slips.geometry)}:\n"
            f"    options = [b for b in bowls if b.split(' ')[0] != block.split(' ')[1]{distinct}]\n"
            "    if options:\n"
            "        used.append(options[-1])\n"
            "        put_first_on_second(block, options[-1])\n")

    def alternating(self) -> str:
        zone_colour, start = self.slots
        start = self.colour(start) if self.slips.colour else start
        first = f"{_blocks(repr(' ' + start + ' block') + ' in n')}"
        return self.header(("stack_blocks",)) + (
            f"first = {first}\n"
            "second = [n for n in " + _blocks() + " if n not in first]\n"
            + ("order = second + first\n" if self.slips.concept else
               "order = []\nfor i in range(max(len(first), len(second))):\n"
               "    order += first[i:i + 1] + second[i:i + 1]\n")
            + f"stack_blocks({_trim('order', self.slips.geometry)}, {self.zone(zone_colour)})\n")

    # -- generated tasks (G1-G10) ----------------------------------------------------------
    def _majority(self) -> str:
        return ("counts = {}\n"
                f"for n in {_blocks()}:\n"
                "    counts[n.split(' ')[1]] = counts.get(n.split(' ')[1], 0) + 1\n"
                "colour = sorted(counts, key=lambda c: (-counts[c], c))[0]\n"
                f"blocks = {_blocks(OF_COLOUR)}\n")

    def _grid(self, slots: str) -> str:
        place = ("    put_first_on_second(block, [cx + lx, cy + ly, 0.0])\n" if self.slips.geometry
                 else "    place_in_frame(block, zone, lx, ly)\n")
        return self.header(("yaw_of", "place_in_frame")) + self._majority() + (
            "zone = [n for n in get_obj_names() if ' zone ' in n][0]\n"
            "cx, cy, cz = get_obj_pos(zone)[0]\n"
            "p = 0.042  # block edge + 2 mm\n"
            f"slots = {slots}\n"
            "# Think: build level by level in the zone's frame, so every slot is rotated with the zone.\n"
            "for block, (lx, ly) in zip(blocks, slots):\n" + place)

    def pyramid(self) -> str:
        middle = "[(i * p, j * p) for i in (-1, 1) for j in (-1, 1)]" if self.slips.concept else \
            "[(i * p / 2, j * p / 2) for i in (-1, 1) for j in (-1, 1)]"
        return self._grid(f"[(i * p, j * p) for i in (-1, 0, 1) for j in (-1, 0, 1)] + {middle} + [(0.0, 0.0)]")

    def cube(self) -> str:
        half = "p" if self.slips.concept else "p / 2"
        return self._grid(f"[(i * {half}, j * {half}) for level in (0, 1) for i in (-1, 1) for j in (-1, 1)]")

    def _ring(self, centre: str, colours: tuple[str, str], radius: float) -> str:
        c1, c2 = colours
        order = ("order = first + second\n" if self.slips.concept else
                 "order = []\nfor a, b in zip(first, second):\n    order += [a, b]\n")
        k = "(k + 1)" if self.slips.geometry else "k"
        n = "(len(order) + 1)" if self.slips.geometry else "len(order)"
        return self.header(()) + (
            f"first = {_blocks(repr(' ' + c1 + ' block') + ' in n')}\n"
            f"second = {_blocks(repr(' ' + c2 + ' block') + ' in n')}\n" + order +
            f"cx, cy, cz = get_obj_pos({centre})[0]\n"
            f"r = {radius}\n"
            "# Think: n blocks evenly on the circle: angle 2*pi*k/n for k = 0..n-1.\n"
            "for k, block in enumerate(order):\n"
            f"    a = 2 * math.pi * {k} / {n}\n"
            "    put_first_on_second(block, [cx + r * math.cos(a), cy + r * math.sin(a), 0.02])\n")

    def circle_zone(self) -> str:
        return self._ring("[n for n in get_obj_names() if ' zone ' in n][0]", self.slots, 0.1)

    def circle_ball(self) -> str:
        return self._ring("[n for n in get_obj_names() if ' ball ' in n][0]", self.slots, 0.15)

    def concentric(self) -> str:
        _, c1, _, c2 = self.slots
        radii = (0.15, 0.07) if self.slips.concept else (0.07, 0.15)
        n = "(len(ring) + 1)" if self.slips.geometry else "len(ring)"
        return self.header(()) + (
            "zone = [n for n in get_obj_names() if ' zone ' in n][0]\n"
            "cx, cy, cz = get_obj_pos(zone)[0]\n"
            "# Think: the inner ring takes the fewer blocks; the outer ring must leave a block's width.\n"
            f"for colour, r in [('{c1}', {radii[0]}), ('{c2}', {radii[1]})]:\n"
            f"    ring = {_blocks(OF_COLOUR)}\n"
            "    for k, block in enumerate(ring):\n"
            f"        a = 2 * math.pi * k / {n}\n"
            "        put_first_on_second(block, [cx + r * math.cos(a), cy + r * math.sin(a), 0.02])\n")

    def groups(self) -> str:
        (num,) = self.slots
        size = f"{num} + 1" if self.slips.geometry else num
        return self.header(("stack_blocks",)) + (
            f"blocks = {_blocks()}\n"
            "zones = [n for n in get_obj_names() if ' zone ' in n]\n"
            f"num = {size}\n"
            "# Think: consecutive groups of num blocks, the last one may be smaller; one zone each.\n"
            + ("stack_blocks(blocks, zones[0])\n" if self.slips.concept else
               "for i, zone in enumerate(zones):\n    stack_blocks(blocks[i * num:(i + 1) * num], zone)\n"))

    def odd_counts(self) -> str:
        keep = "len(mine) - len(mine) % 2" if self.slips.geometry else "len(mine) - (1 - len(mine) % 2)"
        if self.slips.concept:
            keep = "len(mine)"
        return self.header(("stack_blocks",)) + (
            "for zone in [n for n in get_obj_names() if ' zone ' in n]:\n"
            "    colour = zone.split(' ')[0]\n"
            f"    mine = {_blocks(OF_COLOUR)}\n"
            "    # Think: the largest odd number not above the count.\n"
            f"    stack_blocks(mine[:{keep}], zone)\n")

    def majority(self) -> str:
        chosen = _blocks() if self.slips.concept else "blocks"
        return self.header(("stack_blocks",)) + self._majority() + (
            f"stack_blocks({_trim(chosen, self.slips.geometry)}, [n for n in get_obj_names() if ' zone ' in n][0])\n")

    def bisector(self) -> str:
        k = "(k + 1)" if self.slips.geometry else "k"
        direction = "ux, uy = dx / d, dy / d" if self.slips.concept else "ux, uy = -dy / d, dx / d"
        return self.header(()) + (
            "z1, z2 = [n for n in get_obj_names() if ' zone ' in n][:2]\n"
            "x1, y1, h1 = get_obj_pos(z1)[0]\nx2, y2, h2 = get_obj_pos(z2)[0]\n"
            "mx, my = (x1 + x2) / 2, (y1 + y2) / 2\n"
            "dx, dy = x2 - x1, y2 - y1\nd = math.hypot(dx, dy)\n"
            "# Think: the bisector is perpendicular to the line joining the zone centres, through its midpoint.\n"
            f"{direction}\n"
            f"blocks = {_blocks()}\n"
            "n = len(blocks)\n"
            "for k, block in enumerate(blocks):\n"
            f"    t = ({k} - (n - 1) / 2) * 0.08\n"
            "    put_first_on_second(block, [mx + t * ux, my + t * uy, 0.02])\n")

    def fixtures(self) -> str:
        pick = ("colours = sorted(left, key=lambda c: (-len(left[c]), c))[:1] * 3" if self.slips.concept else
                "colours = sorted(left, key=lambda c: (-len(left[c]), c))[:3]")
        place = ("        put_first_on_second(block, [fx + lx, fy + ly, 0.0])\n" if self.slips.geometry else
                 "        place_in_frame(block, fixture, lx, ly)\n")
        return self.header(("yaw_of", "place_in_frame")) + (
            "left = {}\n"
            f"for n in {_blocks()}:\n"
            "    left.setdefault(n.split(' ')[1], []).append(n)\n"
            "a = 0.04\n"
            "for fixture in [n for n in get_obj_names() if 'fixture' in n]:\n"
            "    fx, fy, fz = get_obj_pos(fixture)[0]\n"
            "    # Think: three different colours, the ones with most blocks left, into (0,0), (a,0), (0,a).\n"
            f"    {pick}\n"
            "    for colour, (lx, ly) in zip(colours, [(0.0, 0.0), (a, 0.0), (0.0, a)]):\n"
            "        if not left.get(colour):\n"
            "            continue\n"
            "        block = left[colour].pop(0)\n" + place +
            "    left = {c: v for c, v in left.items() if v}\n")


def break_syntax(code: str) -> str:
    """A syntax error: the colon of the first compound statement is dropped."""
    lines = code.splitlines()
    for i, line in enumerate(lines):
        if line.rstrip().endswith(":") and not line.lstrip().startswith("#"):
            lines[i] = line.rstrip()[:-1]
            break
    return "\n".join(lines) + "\n"
