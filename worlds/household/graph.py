"""Loading a VirtualHome scene graph: validation that names the bad field, and the immutable
indexed base every state shares.

A VirtualHome environment graph is `{"nodes": [...], "edges": [...]}` (VirtualHome
`EnvironmentGraph`). `Graph` validates and indexes it once; `scene.State` snapshots sit on top.
"""

from __future__ import annotations

from itertools import chain, compress, repeat
from operator import contains, eq, methodcaller
from types import MappingProxyType

from .errors import GraphError
from .vocabulary import PROPERTIES, RELATIONS, ROOM_CATEGORY, STATES

EMPTY: tuple = ()
NO_EDGES = MappingProxyType({})  # the index of a relation that is not in the vocabulary
_NO_RELATION = object()
RELATION_SPELLING = {r: r for r in RELATIONS} | {r.lower(): r for r in RELATIONS}
_KNOWN_STATES = frozenset(STATES)
_KNOWN_PROPERTIES = frozenset(PROPERTIES)
_ONLY_INT = {int}
_ONLY_LIST = {list}
_ONLY_STR = {str}


class Node:
    """One scene-graph node; `properties` is a frozenset, `states` are in `State.states_of`;
    `is_room` says whether its category is Rooms."""

    __slots__ = ("id", "class_name", "category", "properties", "raw", "is_room", "_label")

    def __init__(self, node_id: int, class_name: str, category, properties: frozenset, raw: dict):
        self.id = node_id
        self.class_name = class_name
        self.category = category
        self.properties = properties
        self.raw = raw  # the input dict, re-emitted on save so unknown fields survive
        self.is_room = category == ROOM_CATEGORY  # a plain attribute: room_of and Walk read it per hop
        self._label = None

    def __repr__(self) -> str:
        # Failure messages name nodes: a search prints the same few nodes thousands of times.
        label = self._label
        if label is None:
            label = self._label = f"<{self.class_name}> ({self.id})"
        return label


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
    if type(value) is not int:  # bool is an int subclass and 1.0 == 1: only an exact int is an id
        raise GraphError(field, f"must be an integer node id, got {value!r}")
    return value


_NODE_FIELDS = ("id", "class_name", "properties", "states", "category")
_CATEGORY_TYPES = {str, type(None)}


class NodeTable(dict):
    """id -> `Node` for every node of a graph. A program touches a few dozen of a VirtualHome
    graph's ~300 nodes, so a `Node` is made on first access; membership, iteration and length
    are over every id from the start, as for a plain dict of all nodes."""

    __slots__ = ("_raw", "_normalised")

    def __init__(self, raw_by_id: dict, normalised: dict | None):
        super().__init__()
        self._raw = raw_by_id          # id -> the validated input dict
        self._normalised = normalised  # id -> (properties, states) upper-cased, when the input needed it

    def __missing__(self, node_id) -> Node:
        raw = self._raw[node_id]  # KeyError for an id that is not in the graph
        properties = self._normalised[node_id][0] if self._normalised else raw["properties"]
        node = self[node_id] = Node(node_id, raw["class_name"], raw.get("category"), frozenset(properties), raw)
        return node

    def __contains__(self, node_id) -> bool:
        return node_id in self._raw

    def __iter__(self):
        return iter(self._raw)

    def __len__(self) -> int:
        return len(self._raw)

    def keys(self):
        return self._raw.keys()

    def values(self):
        return [self[i] for i in self._raw]

    def items(self):
        return [(i, self[i]) for i in self._raw]

    def get(self, node_id, default=None):
        return self[node_id] if node_id in self._raw else default


class InitialStates(dict):
    """id -> the node's loaded states as a tuple (a repeated state once, as VirtualHome's set),
    made on first access like `NodeTable`."""

    __slots__ = ("_raw", "_normalised")

    def __init__(self, raw_by_id: dict, normalised: dict | None):
        super().__init__()
        self._raw = raw_by_id
        self._normalised = normalised

    def __missing__(self, node_id) -> tuple:
        states = self._normalised[node_id][1] if self._normalised else self._raw[node_id]["states"]
        found = self[node_id] = tuple(dict.fromkeys(states)) if len(states) > 1 else tuple(states)
        return found


class Graph:
    """An immutable, validated, indexed VirtualHome scene graph (the base every state shares).

    Loading validates every field of every node and edge (an id is an exact `int`, names are
    known, edges do not dangle) and builds one forward index, `index[relation][from_id] ->
    [to_id, ...]` (every relation of the vocabulary has its dict; from_ids in order of their first
    edge of that relation). Both are done in bulk on the valid path: nodes column by column at C
    level, edges in one loop that touches the index only where a run of edges with the same
    `(from_id, relation)` starts, and the relation's dict only where the relation changes.
    Anything unusual (a bad field, names in another case) falls back to a slow path that names the
    first bad field or normalises the names. Reverse lookups are answered per (node, relation) on
    demand and cached: the per-relation target sets built while validating answer "none" at once.
    """

    def __init__(self, document: dict):
        if not isinstance(document, dict):
            raise GraphError("graph", "must be a JSON object with 'nodes' and 'edges'")
        for key in ("nodes", "edges"):
            if not isinstance(document.get(key), list):
                raise GraphError(key, "missing or not a list")
        self.document = document
        self._load_nodes(document["nodes"])
        self.index: dict[str, dict[int, list]] = {relation: {} for relation in RELATIONS}
        self._targets_of: dict[str, set] = {}   # relation -> every to_id of that relation
        self._sources: dict[tuple, tuple] = {}   # (node, relation) -> base sources, filled on demand
        self._load_edges(document["edges"])

    # --- nodes --------------------------------------------------------------------------------
    def _load_nodes(self, raws: list) -> None:
        try:
            # `dict.get` by column: a missing field reads None, which fails its type check below.
            ids, classes, properties, states, categories = (list(map(dict.get, raws, repeat(key))) for key in _NODE_FIELDS)
            raw_by_id = dict(zip(ids, raws))
            valid = (set(map(type, ids)) <= _ONLY_INT and len(raw_by_id) == len(ids)
                     and set(map(type, classes)) <= _ONLY_STR and all(classes)
                     and set(map(type, properties)) <= _ONLY_LIST and set(map(type, states)) <= _ONLY_LIST
                     and _KNOWN_PROPERTIES.issuperset(chain.from_iterable(properties))
                     and _KNOWN_STATES.issuperset(chain.from_iterable(states))
                     and set(map(type, categories)) <= _CATEGORY_TYPES)
            normalised = None
        except TypeError:  # a node that is not a dict, an unhashable id
            valid = False
        if not valid:
            ids, classes, normalised = self._diagnose_nodes(raws)
            properties = [names[0] for names in normalised.values()]
            raw_by_id = dict(zip(ids, raws))
        self._ids, self._classes, self._properties = ids, classes, properties
        self._body_parts = None
        self.node_ids = raw_by_id.keys()
        self.nodes: dict[int, Node] = NodeTable(raw_by_id, normalised)
        self.initial_states: dict[int, tuple] = InitialStates(raw_by_id, normalised)
        self._by_class: dict[str, tuple] = {}
        self._rooms = None

    def _diagnose_nodes(self, raws: list) -> tuple:
        """The slow path of node validation: the first bad field raises; otherwise the ids, the
        class names and {id: (properties, states)} with the names upper-cased."""
        ids, classes, normalised = [], [], {}
        for i, raw in enumerate(raws):
            field = f"nodes[{i}]"
            if not isinstance(raw, dict):
                raise GraphError(field, "must be an object")
            for key in ("id", "class_name", "properties", "states"):
                if key not in raw:
                    raise GraphError(f"{field}.{key}", "missing")
            node_id = _node_id(raw["id"], f"{field}.id")
            if node_id in normalised:
                raise GraphError(f"{field}.id", f"duplicate node id {node_id}")
            if not isinstance(raw["class_name"], str) or not raw["class_name"]:
                raise GraphError(f"{field}.class_name", "must be a non-empty string")
            category = raw.get("category")
            if category is not None and not isinstance(category, str):
                raise GraphError(f"{field}.category", f"must be a string or null, got {category!r}")
            normalised[node_id] = (_names(raw["properties"], f"{field}.properties", _KNOWN_PROPERTIES, "property"),
                                   _names(raw["states"], f"{field}.states", _KNOWN_STATES, "state"))
            ids.append(node_id)
            classes.append(raw["class_name"])
        return ids, classes, normalised

    @property
    def body_parts(self) -> tuple:
        """Ids of the nodes with property BODY_PART, in document order (one C-level pass, on the
        first Walk: a graph that is only loaded or searched without walking never pays it)."""
        if self._body_parts is None:
            self._body_parts = tuple(compress(self._ids, map(contains, self._properties, repeat("BODY_PART"))))
        return self._body_parts

    @property
    def rooms(self) -> tuple:
        """Ids of the nodes of category Rooms, in document order."""
        if self._rooms is None:
            categories = map(methodcaller("get", "category"), self.nodes._raw.values())
            self._rooms = tuple(compress(self._ids, map(eq, categories, repeat(ROOM_CATEGORY))))
        return self._rooms

    def ids_of_class(self, class_name: str) -> tuple:
        """Node ids of this class, in document order (cached)."""
        found = self._by_class.get(class_name)
        if found is None:
            found = self._by_class[class_name] = tuple(compress(self._ids, map(eq, self._classes, repeat(class_name))))
        return found

    # --- edges --------------------------------------------------------------------------------
    def _load_edges(self, edges: list) -> None:
        if not self._index_edges(edges):
            for i, edge in enumerate(edges):
                self._check_edge(i, edge)
            self._index_edges_any_case(edges)

    def _index_edges(self, edges: list) -> bool:
        """The hot loop of loading: per edge, read the three fields, check that the to_id is an
        exact int (1.0 and True equal 1) and compare with the previous edge; the index is touched
        only where a run of one (from_id, relation) starts, and the from_id's type and membership
        are checked there; the relation is looked up (which checks it) only where it changes. In a
        run the from_id is still checked to be an exact int. That the to_ids are nodes is checked
        in bulk afterwards, per relation: these sets are kept to answer reverse lookups. False on
        anything the slow path must look at (it then names the field)."""
        index, nodes = self.index, self.node_ids
        last_from = targets = by_from = None
        last_relation = _NO_RELATION  # equal to no input (a null relation_type must be looked up too)
        exact_int = int  # a local: `type(x) is exact_int` is the cheapest exact-type test
        try:
            for edge in edges:
                f = edge["from_id"]
                r = edge["relation_type"]
                t = edge["to_id"]
                if type(t) is not exact_int:  # here, not in bulk afterwards: one pass fewer
                    return False
                if f == last_from and r == last_relation and type(f) is exact_int:
                    targets.append(t)  # `list.append` by name: CPython's specialised call
                    continue
                if type(f) is not exact_int or f not in nodes:
                    return False
                if r != last_relation:
                    by_from = index.get(r)  # None for a name not spelled as in the vocabulary
                    if by_from is None:
                        return False
                    last_relation = r
                targets = by_from.get(f)
                if targets is None:
                    targets = by_from[f] = []
                last_from = f
                targets.append(t)
        except (KeyError, TypeError):  # not a dict, a missing key, an unhashable name
            return False
        return self._check_targets()

    def _check_targets(self) -> bool:
        """The to_ids in bulk: nodes of the graph (the per-relation sets are kept)."""
        for relation, by_from in self.index.items():
            if by_from:
                targets = self._targets_of[relation] = set().union(*by_from.values())
                if not self.node_ids >= targets:
                    return False
        return True

    def _index_edges_any_case(self, edges: list) -> None:
        """The slow path for relation names in other cases (VirtualHome reads `relation_type.upper()`)."""
        self.index = {relation: {} for relation in RELATIONS}
        self._targets_of.clear()
        for edge in edges:
            by_from = self.index[edge["relation_type"].upper()]
            found = by_from.get(edge["from_id"])
            if found is None:
                found = by_from[edge["from_id"]] = []
            found.append(edge["to_id"])
        self._check_targets()  # every edge was checked by `_check_edge`: this keeps the target sets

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
            if node_id not in self.node_ids:
                raise GraphError(f"{field}.{key}", f"dangling edge: no node with id {node_id}")

    # --- queries ------------------------------------------------------------------------------
    def base_targets(self, node_id: int, relation: str):
        """Nodes `t` with a loaded edge (node_id, relation, t), in edge order (the index's own list)."""
        return self.index.get(relation, NO_EDGES).get(node_id, EMPTY)

    def base_keys(self):
        """Every loaded (from_id, relation) with an edge."""
        return [(f, relation) for relation, by_from in self.index.items() for f in by_from]

    def base_sources(self, node_id: int, relation: str) -> tuple:
        """Base nodes with an edge (f, relation, node_id), in order of their first edge of that
        relation: a node that is no target of the relation answers at once; otherwise one C-level
        scan of the relation's target lists, cached."""
        key = (node_id, relation)
        found = self._sources.get(key)
        if found is None:
            targets = self._targets_of.get(relation)
            if targets is None or node_id not in targets:
                found = EMPTY
            else:
                by_from = self.index[relation]
                found = tuple(compress(by_from, map(contains, by_from.values(), repeat(node_id))))
            self._sources[key] = found
        return found
