"""Immutable snapshots of the scene: a shared `graph.Graph` plus a small overlay.

A `State` is the loaded base plus what actions changed (edge lists of the touched
(node, relation) keys, node states, and VirtualHome's grab memory). Search branches on states
freely: deriving a state copies only the overlay, never the base.

Saving (`State.to_dict`) reproduces the input document unchanged when nothing changed: surviving
edges keep their original order and new edges follow in the order they were added.
"""

from __future__ import annotations

from itertools import filterfalse

from .errors import GraphError
from .graph import EMPTY, NO_EDGES, RELATION_SPELLING, Graph, Node

__all__ = ["State", "Edit", "Graph", "Node"]


class State:
    """An immutable snapshot of the scene: base `Graph` + overlay. Never mutate one; derive with `edit()`.

    `char` is the acting character's node id. Equality and hashing are by content of the overlay
    relative to the same base, so identical histories compare equal.
    """

    __slots__ = ("graph", "char", "_out", "_in_add", "_in_del", "_states", "_grabbed", "_key")

    def __init__(self, graph: Graph, char: int, out=None, in_add=None, in_del=None, states=None, grabbed=None):
        self.graph = graph
        self.char = char
        self._out = out if out is not None else {}          # (from, rel) -> tuple of targets (touched keys only)
        self._in_add = in_add if in_add is not None else {}  # (to, rel) -> frozenset of sources added
        self._in_del = in_del if in_del is not None else {}  # (to, rel) -> frozenset of base sources removed
        self._states = states if states is not None else {}  # node id -> tuple of states (touched nodes only)
        self._grabbed = grabbed if grabbed is not None else {}  # obj id -> (dest id, relation): VirtualHome executor_data
        self._key = None

    # --- construction -------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, document: dict, char_id: int | None = None) -> "State":
        """Load a VirtualHome scene-graph document; the character is `char_id` or the node of class `character`."""
        graph = Graph(document)
        if char_id is None:
            candidates = sorted(graph.ids_of_class("character"))
            if not candidates:
                raise GraphError("nodes", "no node of class 'character' (pass char_id)")
            char_id = candidates[0]
        elif char_id not in graph.node_ids:
            raise GraphError("char_id", f"no node with id {char_id}")
        return cls(graph, char_id)

    # --- queries ------------------------------------------------------------------------------
    def node(self, node_id: int) -> Node:
        return self.graph.nodes[node_id]

    def has_node(self, node_id) -> bool:
        return node_id in self.graph.node_ids

    def targets(self, node_id: int, relation: str) -> tuple:
        """Nodes `t` with an edge (node_id, relation, t), in edge order."""
        return tuple(self.targets_view(node_id, relation))  # an overlay tuple comes back as it is

    def targets_view(self, node_id: int, relation: str):
        """The same nodes as `targets`, as a read-only sequence that may be the base index's own
        list (no copy): for membership tests and loops in the hot paths of actions."""
        found = self._out.get((node_id, relation))
        return found if found is not None else self.graph.index.get(relation, NO_EDGES).get(node_id, EMPTY)

    def sources(self, node_id: int, relation: str) -> tuple:
        """Nodes `f` with an edge (f, relation, node_id): base sources in base order, then added ones sorted."""
        return _sources(self.graph, self._in_add, self._in_del, node_id, relation)

    def has_edge(self, f: int, relation: str, t: int) -> bool:
        return t in self.targets_view(f, relation)

    def states_of(self, node_id: int) -> tuple:
        found = self._states.get(node_id)
        return found if found is not None else self.graph.initial_states[node_id]

    def has_state(self, node_id: int, state: str) -> bool:
        return state in self.states_of(node_id)

    def grab_origin(self, node_id: int):
        """VirtualHome's memory of where a grabbed object came from: (node id, relation) or None."""
        return self._grabbed.get(node_id)

    def nodes_of_class(self, class_name: str) -> tuple:
        return self.graph.ids_of_class(class_name)

    def held(self) -> tuple:
        """Objects in the character's hands: right hand first."""
        return self.targets(self.char, "HOLDS_RH") + self.targets(self.char, "HOLDS_LH")

    def room_of(self, node_id: int):
        """The room a node is in (VirtualHome `_get_room_node`): itself if a room, else the room its
        INSIDE edges lead to. With several INSIDE targets a direct room wins; otherwise the chain is
        followed through the lowest-id container. Returns None when no room is reachable."""
        nodes = self.graph.nodes
        if nodes[node_id].is_room:
            return node_id
        seen = {node_id}
        current = node_id
        while True:
            inside = self.targets_view(current, "INSIDE")
            if not inside:
                return None
            lowest_room = None
            for n in inside:  # a plain loop: a list comprehension costs a frame in CPython 3.11
                if nodes[n].is_room and (lowest_room is None or n < lowest_room):
                    lowest_room = n
            if lowest_room is not None:
                return lowest_room
            current = min(inside)
            if current in seen:
                return None
            seen.add(current)

    def is_close(self, node_id: int) -> bool:
        """VirtualHome `_is_character_close_to`: CLOSE(char, x), or CLOSE(char, y) with CLOSE(y, x)
        or ON(x, y)."""
        close = self.targets_view(self.char, "CLOSE")
        if node_id in close:
            return True
        on = self.targets_view(node_id, "ON")
        targets_view = self.targets_view
        for other in close:
            if node_id in targets_view(other, "CLOSE") or other in on:
                return True
        return False

    def is_facing(self, node_id: int) -> bool:
        """VirtualHome `_is_character_face_to`: FACING(char, x), or FACING(char, y) and FACING(y, x)."""
        facing = self.targets_view(self.char, "FACING")
        if node_id in facing:
            return True
        for other in facing:  # a loop: `any(...)` costs a generator
            if node_id in self.targets_view(other, "FACING"):
                return True
        return False

    def inside_closed(self, node_id: int) -> bool:
        """VirtualHome `_is_inside`: directly INSIDE a CLOSED node that is not a room."""
        nodes = self.graph.nodes
        for container in self.targets_view(node_id, "INSIDE"):  # a loop: `any(...)` costs a generator
            if not nodes[container].is_room and "CLOSED" in self.states_of(container):
                return True
        return False

    # --- derivation ---------------------------------------------------------------------------
    def edit(self) -> "Edit":
        return Edit(self)

    # --- identity -----------------------------------------------------------------------------
    def _identity(self):
        if self._key is None:
            self._key = (
                self.char,
                tuple(sorted((k, v) for k, v in self._out.items() if tuple(self.graph.base_targets(*k)) != v)),
                tuple(sorted((k, v) for k, v in self._states.items() if self.graph.initial_states[k] != v)),
                tuple(sorted(self._grabbed.items())),
            )
        return self._key

    def __eq__(self, other) -> bool:
        if not isinstance(other, State):
            return NotImplemented
        return self.graph is other.graph and self._identity() == other._identity()

    def __hash__(self) -> int:
        return hash((id(self.graph), self._identity()))

    # --- saving -------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        """The VirtualHome scene-graph document of this state (input fields kept, order kept)."""
        nodes = []
        for raw in self.graph.document["nodes"]:
            states = self._states.get(raw["id"])
            if states is None:
                nodes.append(dict(raw))
            else:
                nodes.append(dict(raw, states=list(states)))
        edges = []
        touched = self._out
        for edge in self.graph.document["edges"]:
            key = (edge["from_id"], RELATION_SPELLING.get(edge["relation_type"]) or edge["relation_type"].upper())
            current = touched.get(key)
            if current is None or edge["to_id"] in current:
                edges.append(dict(edge))
        emitted = set()
        for (f, r), current in touched.items():
            base = self.graph.base_targets(f, r)
            for t in current:
                if t not in base and (f, r, t) not in emitted:
                    emitted.add((f, r, t))
                    edges.append({"from_id": f, "relation_type": r, "to_id": t})
        return {"nodes": nodes, "edges": edges}

    def edge_set(self) -> frozenset:
        """All current edges as (from, relation, to) triples (for tests and comparisons)."""
        keys = set(self.graph.base_keys()) | set(self._out)
        return frozenset((f, r, t) for (f, r) in keys for t in self.targets(f, r))


def _sources(graph: Graph, in_add: dict, in_del: dict, node_id: int, relation: str) -> tuple:
    """`State.sources` on the reverse overlay `in_add`/`in_del` (a state's, or an edit's so far)."""
    key = (node_id, relation)
    base = graph._sources.get(key)  # the graph's cache of base_sources, read here first: most calls hit it
    if base is None:
        base = graph.base_sources(node_id, relation)  # a tuple
    removed = in_del.get(key)
    added = in_add.get(key)
    if not removed and not added:
        return base
    kept = list(filterfalse(removed.__contains__, base)) if removed else list(base)  # C-level: no comprehension frame
    if added:
        kept.extend(sorted(added - set(kept)))
    return tuple(kept)


class Edit:
    """A transaction that derives a new `State`; actions check preconditions first, then edit.

    Copy on write: the edit shares the base state's overlay dicts and copies the edge dicts or
    the states or the grab memory only when it first writes them (a search tries many actions
    that change little, on states whose overlays grow along a trajectory)."""

    __slots__ = ("base", "_index", "_out", "_in_add", "_in_del", "_states", "_grabbed", "_edges_owned", "_owned")

    _STATES, _GRABBED = 1, 2

    def __init__(self, state: State):
        self.base = state
        self._index = state.graph.index
        self._out = state._out
        self._in_add = state._in_add
        self._in_del = state._in_del
        self._states = state._states
        self._grabbed = state._grabbed
        self._edges_owned = False  # the three edge dicts are copied together, on the first edge write
        self._owned = 0

    def _own_edges(self) -> None:
        self._out, self._in_add, self._in_del = dict(self._out), dict(self._in_add), dict(self._in_del)
        self._edges_owned = True

    # --- the state as edited so far (effects read it, as VirtualHome's state changers do) -----
    def targets(self, node_id: int, relation: str) -> tuple:
        found = self._out.get((node_id, relation))
        return found if found is not None else tuple(self._index.get(relation, NO_EDGES).get(node_id, EMPTY))

    def sources(self, node_id: int, relation: str) -> tuple:
        return _sources(self.base.graph, self._in_add, self._in_del, node_id, relation)

    # --- edges --------------------------------------------------------------------------------
    def add(self, f: int, relation: str, t: int, both: bool = False) -> None:
        """Add edge (f, relation, t) (and the reverse when `both`); adding an existing edge is a no-op."""
        self._add(f, relation, t)
        if both:
            self._add(t, relation, f)

    def _add(self, f, r, t) -> None:
        key = (f, r)
        current = self._out.get(key)
        if current is None:
            current = self._index.get(r, NO_EDGES).get(f, EMPTY)  # the base list itself: read, not copied
        if t in current:
            return
        if not self._edges_owned:
            self._own_edges()
        self._out[key] = (*current, t)
        rkey = (t, r)
        removed = self._in_del.get(rkey)
        if removed and f in removed:
            self._in_del[rkey] = removed - {f}
        else:
            added = self._in_add.get(rkey)
            self._in_add[rkey] = added | {f} if added else frozenset((f,))

    def delete(self, f: int, relation: str, t: int, both: bool = False) -> None:
        self._delete(f, relation, t)
        if both:
            self._delete(t, relation, f)

    def _delete(self, f, r, t) -> None:
        if self._drop(f, r, t):
            self._note_deleted(f, r, t)

    def _drop(self, f, r, t) -> bool:
        """The forward half of deleting edge (f, r, t): False when there is no such edge."""
        key = (f, r)
        current = self._out.get(key)
        if current is None:
            current = self._index.get(r, NO_EDGES).get(f, EMPTY)
        try:
            i = current.index(t)
        except ValueError:
            return False
        if not self._edges_owned:
            self._own_edges()
        kept = list(current)  # one copy, one deletion, one tuple: fewer objects than slicing
        del kept[i]
        if t in kept:  # a repeated loaded edge: every copy goes
            kept = [x for x in kept if x != t]
        self._out[key] = tuple(kept)
        return True

    def _note_deleted(self, f, r, t) -> None:
        """The reverse bookkeeping of deleting edge (f, r, t) (the edge dicts are owned)."""
        rkey = (t, r)
        added = self._in_add.get(rkey)
        if added and f in added:
            self._in_add[rkey] = added - {f}
        else:
            removed = self._in_del.get(rkey)
            self._in_del[rkey] = removed | {f} if removed else frozenset((f,))

    def delete_all(self, node_id: int, relations, reverse: bool) -> None:
        """Delete every edge from `node_id` with these relations (and into it when `reverse`),
        relation by relation, each reading the edges as deleted so far."""
        if not self._edges_owned:
            self._own_edges()
        out, index, in_add, in_del = self._out, self._index, self._in_add, self._in_del
        graph = self.base.graph
        for r in relations:
            key = (node_id, r)
            current = out.get(key)
            if current is None:
                current = index.get(r, NO_EDGES).get(node_id, EMPTY)
            if current:
                out[key] = EMPTY  # all at once, not one tuple per deleted edge
                for t in current:  # `_note_deleted(node_id, r, t)`, inlined: the hottest loop of a Walk
                    rkey = (t, r)
                    added = in_add.get(rkey)
                    if added and node_id in added:
                        in_add[rkey] = added - {node_id}
                    else:
                        removed = in_del.get(rkey)
                        in_del[rkey] = removed | {node_id} if removed else frozenset((node_id,))
            if reverse:
                sources = _sources(graph, in_add, in_del, node_id, r)
                if sources:
                    for f in sources:
                        self._drop(f, r, node_id)
                    # The reverse half, once for all: no edge of r into node_id is left, so every
                    # base source is removed and no added one remains.
                    rkey = (node_id, r)
                    in_add.pop(rkey, None)
                    base = graph.base_sources(node_id, r)
                    if base:
                        in_del[rkey] = frozenset(base)
                    else:
                        in_del.pop(rkey, None)

    def set_states(self, node_id: int, remove=(), add=()) -> None:
        current = self._states.get(node_id)  # the node's states as edited so far
        if current is None:
            current = self.base.graph.initial_states[node_id]
        states = list(filterfalse(remove.__contains__, current))
        for name in add:
            if name not in states:
                states.append(name)
        if not self._owned & Edit._STATES:
            self._states = dict(self._states)
            self._owned |= Edit._STATES
        self._states[node_id] = tuple(states)

    def _own_grabbed(self) -> None:
        if not self._owned & Edit._GRABBED:
            self._grabbed = dict(self._grabbed)
            self._owned |= Edit._GRABBED

    def remember_grab(self, obj: int, origin) -> None:
        self._own_grabbed()
        self._grabbed[obj] = origin

    def forget_grab(self, obj: int) -> None:
        if obj in self._grabbed:
            self._own_grabbed()
            del self._grabbed[obj]

    def view(self) -> State:
        """The state as edited so far (effects that read the partly changed state, as VirtualHome's do)."""
        return State(self.base.graph, self.base.char, self._out, self._in_add, self._in_del,
                     self._states, self._grabbed)

    def commit(self) -> State:
        """The new snapshot. An `Edit` commits once: it hands its overlay to the new state."""
        return State(self.base.graph, self.base.char, self._out, self._in_add, self._in_del,
                     self._states, self._grabbed)
