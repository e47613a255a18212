"""Loading a VirtualHome scene graph: validation that names the bad field, and the immutable
indexed base every state shares.

A VirtualHome environment graph is `{"nodes": [...], "edges": [...]}` (VirtualHome
`EnvironmentGraph`). `Graph` validates and indexes it once; `scene.State` snapshots sit on top.
"""

from __future__ import annotations

from itertools import compress, repeat
from operator import contains, itemgetter

from .errors import GraphError
from .vocabulary import PROPERTIES, RELATIONS, ROOM_CATEGORY, STATES

EMPTY: tuple = ()
RELATION_SPELLING = {r: r for r in RELATIONS} | {r.lower(): r for r in RELATIONS}
_KNOWN_STATES = frozenset(STATES)
_KNOWN_PROPERTIES = frozenset(PROPERTIES)


class Node:
    """One scene-graph node; `properties` is a frozenset, `states` are in `State.states_of`."""

    __slots__ = ("id", "class_name", "category", "properties", "raw")

    def __init__(self, node_id: int, class_name: str, category, properties: frozenset, raw: dict):
        self.id = node_id
        self.class_name = class_name
        self.category = category
        self.properties = properties
        self.raw = raw  # the input dict, re-emitted on save so unknown fields survive

    @property
    def is_room(self) -> bool:
        return self.category == ROOM_CATEGORY

    def __repr__(self) -> str:
        return f"<{self.class_name}> ({self.id})"


def _names(value, field: str, known: frozenset, what: str) -> tuple:
    """Validate a list of property/state names (VirtualHome accepts any case: `Property[s.upper()]`)."""
    if not isinstance(value, list):
        raise GraphError(field, f"must be a list of {what} names")
    out = []
    for i, name in enumerate(value):
        if not isinstance(name, str):
            raise GraphError(f"{field}[{i}]", f"must be a string, got {type(name).__name__}")
        if name.upper() not in known:
            raise GraphError(f"{field}[{i}]", f"unknown {what} {name!r}")
        out.append(name.upper())
    return tuple(out)


def _node_id(value, field: str) -> int:
    if type(value) is not int:  # bool is an int subclass: reject it explicitly
        raise GraphError(field, f"must be an integer node id, got {value!r}")
    return value


_EDGE_FIELDS = itemgetter("from_id", "relation_type", "to_id")
_NODE_FIELDS = itemgetter("id", "class_name", "properties", "states")


class Graph:
    """An immutable, validated, indexed VirtualHome scene graph (the base every state shares).

    Loading is one pass over the edges into a forward index per relation; reverse lookups are
    derived on demand and cached (the base never changes). Most of a VirtualHome graph's ~5,700
    edges are CLOSE edges, and only the few nodes an action touches are ever looked up backwards
    by CLOSE, so those are answered per node instead of by a full reverse index.
    """

    def __init__(self, document: dict):
        if not isinstance(document, dict):
            raise GraphError("graph", "must be a JSON object with 'nodes' and 'edges'")
        for key in ("nodes", "edges"):
            if not isinstance(document.get(key), list):
                raise GraphError(key, "missing or not a list")
        self.document = document
        self.nodes: dict[int, Node] = {}
        self.initial_states: dict[int, tuple] = {}
        self.by_class: dict[str, list[int]] = {}
        self._add_nodes(document["nodes"])
        self.rooms = tuple(n.id for n in self.nodes.values() if n.is_room)
        self.body_parts = tuple(n.id for n in self.nodes.values() if "BODY_PART" in n.properties)
        self.out: dict[str, dict[int, list]] = {r: {} for r in RELATIONS}
        self._reverse: dict[str, dict[int, list]] = {}
        self._reverse_one: dict[tuple, tuple] = {}
        self._index_edges(document["edges"])

    def _add_nodes(self, raws: list) -> None:
        # Hot loop of loading (VirtualHome graphs carry ~300 nodes): validate by set inclusion,
        # fall back to `_diagnose_node` for a precise error or for names in other cases.
        nodes, initial_states, by_class = self.nodes, self.initial_states, self.by_class
        known_properties, known_states = _KNOWN_PROPERTIES, _KNOWN_STATES
        for i, raw in enumerate(raws):
            try:
                node_id, class_name, properties, states = _NODE_FIELDS(raw)
                valid = (type(node_id) is int and node_id not in nodes and type(class_name) is str and class_name
                         and type(properties) is list and type(states) is list
                         and known_properties.issuperset(properties) and known_states.issuperset(states))
            except (KeyError, TypeError):
                valid = False
            if not valid:
                node_id, class_name, properties, states = self._diagnose_node(i, raw)
            nodes[node_id] = Node(node_id, class_name, raw.get("category"), frozenset(properties), raw)
            initial_states[node_id] = tuple(dict.fromkeys(states)) if len(states) > 1 else tuple(states)
            found = by_class.get(class_name)
            if found is None:
                by_class[class_name] = [node_id]
            else:
                found.append(node_id)

    def _diagnose_node(self, i: int, raw):
        """The slow path of node validation: names the bad field, or normalises name case."""
        field = f"nodes[{i}]"
        if not isinstance(raw, dict):
            raise GraphError(field, "must be an object")
        for key in ("id", "class_name", "properties", "states"):
            if key not in raw:
                raise GraphError(f"{field}.{key}", "missing")
        node_id = _node_id(raw["id"], f"{field}.id")
        if node_id in self.nodes:
            raise GraphError(f"{field}.id", f"duplicate node id {node_id}")
        if not isinstance(raw["class_name"], str) or not raw["class_name"]:
            raise GraphError(f"{field}.class_name", "must be a non-empty string")
        properties = frozenset(_names(raw["properties"], f"{field}.properties", _KNOWN_PROPERTIES, "property"))
        states = _names(raw["states"], f"{field}.states", _KNOWN_STATES, "state")
        return node_id, raw["class_name"], properties, states

    def _index_edges(self, edges: list) -> None:
        # The hot loop of loading: C-level field extraction, one dict append per edge.
        by_spelling = {r: self.out[r] for r in RELATIONS} | {r.lower(): self.out[r] for r in RELATIONS}
        try:
            for f, r, t in map(_EDGE_FIELDS, edges):
                index = by_spelling[r]
                targets = index.get(f)
                if targets is None:
                    index[f] = [t]
                else:
                    targets.append(t)
        except (KeyError, TypeError):
            for i, edge in enumerate(edges):
                self._check_edge(i, edge)
            self._index_edges_any_case(edges)
        node_ids = self.nodes.keys()
        for index in self.out.values():
            try:
                valid = not index or (node_ids >= index.keys() and node_ids >= set().union(*index.values())
                                      and set(map(type, index)) == {int})
            except TypeError:  # an unhashable id
                valid = False
            if not valid:
                for i, edge in enumerate(edges):
                    self._check_edge(i, edge)

    def _index_edges_any_case(self, edges: list) -> None:
        """The slow path for relation names in other cases (VirtualHome reads `relation_type.upper()`)."""
        for index in self.out.values():
            index.clear()
        for edge in edges:
            self.out[edge["relation_type"].upper()].setdefault(edge["from_id"], []).append(edge["to_id"])

    def _check_edge(self, i: int, edge) -> None:
        field = f"edges[{i}]"
        if not isinstance(edge, dict):
            raise GraphError(field, "must be an object")
        for key in ("from_id", "relation_type", "to_id"):
            if key not in edge:
                raise GraphError(f"{field}.{key}", "missing")
        relation = edge["relation_type"]
        if not isinstance(relation, str) or relation.upper() not in RELATIONS:
            raise GraphError(f"{field}.relation_type", f"unknown relation {relation!r}")
        for key in ("from_id", "to_id"):
            node_id = _node_id(edge[key], f"{field}.{key}")
            if node_id not in self.nodes:
                raise GraphError(f"{field}.{key}", f"dangling edge: no node with id {node_id}")

    def base_targets(self, node_id: int, relation: str):
        return self.out[relation].get(node_id, EMPTY)

    def base_sources(self, node_id: int, relation: str):
        """Base nodes with an edge (f, relation, node_id). CLOSE is answered per node by a scan
        (cached); the other relations get a full reverse index on first use."""
        if relation == "CLOSE":
            key = (node_id, relation)
            found = self._reverse_one.get(key)
            if found is None:
                index = self.out["CLOSE"]
                found = tuple(compress(index, map(contains, index.values(), repeat(node_id))))
                self._reverse_one[key] = found
            return found
        reverse = self._reverse.get(relation)
        if reverse is None:
            reverse = {}
            for f, ts in self.out[relation].items():
                for t in ts:
                    reverse.setdefault(t, []).append(f)
            self._reverse[relation] = reverse
        return reverse.get(node_id, EMPTY)
