"""What an exploration returns: its violations, the reduced state graph, and views of the loops' storage.

The loops store states, edges and null Looks in compact forms (ints, flat
arrays, bit masks); the views here decode them on access, so every loop returns
the same ``Exploration`` and every consumer reads one shape.
"""

from __future__ import annotations

from array import array
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from model.geometry import Transform
from model.verdicts import Verdict
from scheduler_explorer.domain.off_grid import OffGridState
from scheduler_explorer.domain.properties import PROPERTIES, PROPERTY_NAMES
from scheduler_explorer.domain.semantics import Semantics
from scheduler_explorer.loops.settings import ExploreSettings
from scheduler_explorer.codecs.trace import build_trace
from scheduler_explorer.domain.violations import Violation

KINDS = {p.name: p.kind for p in PROPERTIES}


@dataclass
class Exploration:
    """Everything one exploration found; ``trace(prop)`` builds a counterexample."""

    settings: ExploreSettings
    sem: Semantics
    start: tuple[int, ...]
    start_polygons: tuple[tuple[int, ...], ...]
    group: tuple[Transform, ...]
    states: list
    parent: list[int]
    edges: list[tuple[int, int, int]]  # (src, dst, actor) without self-loops
    self_loops: dict[int, set]
    violations: dict[str, Violation]
    violation_counts: dict[str, int]
    complete: bool
    goal_states: int
    deadlocks: int
    collision_states: int
    oracle: object
    canonicalizer: object
    summary: tuple | None = None  # (canonical bit set, targets, goal positions, flags): see "summaries of explored starts"
    leaves: int = 0  # all-idle states not explored further, being summarised starts
    off_grid: OffGridState | None = None  # the first state with a Look off the grid (``off_grid``)

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_transitions(self) -> int:
        if isinstance(self.self_loops, ActorSets):
            return len(self.edges) + len(self.self_loops)  # no empty entries
        return len(self.edges) + sum(1 for s in self.self_loops.values() if s)

    def verdict(self, prop: str) -> Verdict:
        if prop in self.violations and (self.off_grid is None or KINDS[prop] == "always"):
            return Verdict.REFUTED
        return Verdict.HOLDS if self.complete and self.off_grid is None else Verdict.UNKNOWN

    def unknown_reason(self) -> str | None:
        """Why a verdict of this exploration is UNKNOWN, if one is: an off-grid move, or the state bound."""
        if self.off_grid is not None:
            return self.off_grid.reason()
        return None if self.complete else f"state bound of {self.settings.max_states:,} reached"

    def verdicts(self) -> dict[str, Verdict]:
        return {p: self.verdict(p) for p in PROPERTY_NAMES}

    def to_networkx(self):
        import networkx as nx

        g = nx.MultiDiGraph()
        for i, s in enumerate(self.states):
            g.add_node(i, state=repr(s), positions=",".join(str(r[0]) for r in s))
        for (a, b, actor) in self.edges:
            g.add_edge(a, b, actor=actor)
        for a, actors in self.self_loops.items():
            for actor in sorted(actors):
                g.add_edge(a, a, actor=actor)
        return g

    def trace(self, prop: str) -> dict | None:
        if self.verdict(prop) is not Verdict.REFUTED:  # an off-grid move can leave a recorded violation UNKNOWN
            return None
        return build_trace(self, self.violations[prop])



def _sequence_eq(self, other):
    """A stored sequence equals any sequence of the same items (the loops store them differently)."""
    if not isinstance(other, Sequence):
        return NotImplemented
    return len(self) == len(other) and all(a == b for a, b in zip(self, other))


class PackedStates(Sequence):
    """The reduced states of a compact exploration, decoded (tuples of robots) on access."""

    def __init__(self, codec, packed: list[int]):  # codec: ``semantics.AsyncCodec``
        self.codec, self.packed = codec, packed

    def __len__(self) -> int:
        return len(self.packed)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self.codec.unpack(s) for s in self.packed[k]]
        return self.codec.unpack(self.packed[k])

    def __iter__(self):
        unpack = self.codec.unpack
        return (unpack(s) for s in self.packed)

    __eq__ = _sequence_eq
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"PackedStates({len(self)} states)"


class FlatEdges(Sequence):
    """Edges ``(src, dst, actor)`` stored flat in an int array (12 bytes an edge)."""

    def __init__(self, flat: array):
        self.flat = flat

    def __len__(self) -> int:
        return len(self.flat) // 3

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(len(self)))]
        if k < 0:
            k += len(self)
        if not 0 <= k < len(self):
            raise IndexError(k)
        f = self.flat
        return (f[3 * k], f[3 * k + 1], f[3 * k + 2])

    def __iter__(self):
        f = self.flat
        return zip(f[0::3], f[1::3], f[2::3])

    __eq__ = _sequence_eq
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"FlatEdges({len(self)} edges)"


class ActorSets(Mapping):
    """state id -> set of robots with a null Look there, stored as bit masks."""

    def __init__(self, bits: dict[int, int]):
        self.bits = bits

    def __getitem__(self, k) -> set:
        b = self.bits[k]
        return {i for i in range(b.bit_length()) if b >> i & 1}

    def __iter__(self):
        return iter(self.bits)

    def __len__(self) -> int:
        return len(self.bits)



class RowStates(Sequence):
    """The reduced states of a compiled exploration: rows of robot codes, decoded on access."""

    def __init__(self, codes, rows):  # codes: the kernel's ``BitCodes``
        self.codes, self.rows = codes, rows

    def __len__(self) -> int:
        return len(self.rows)

    def _decode(self, row) -> tuple:
        robot = self.codes.robot
        return tuple(robot(c) for c in row)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self._decode(r) for r in self.rows[k].tolist()]
        return self._decode(self.rows[int(k)].tolist())

    def __iter__(self):
        for r in self.rows.tolist():
            yield self._decode(r)

    __eq__ = _sequence_eq
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"RowStates({len(self)} states)"


class ArrayActorSets(ActorSets):
    """``ActorSets`` over an array of bit masks indexed by state (zero: no null Look)."""

    def __init__(self, arr):
        self.arr = arr
        self._n = int(np.count_nonzero(arr))
        self.bits = self

    def __getitem__(self, k) -> set:
        k = int(k)
        if not 0 <= k < len(self.arr) or not self.arr[k]:
            raise KeyError(k)
        b = int(self.arr[k])
        return {i for i in range(b.bit_length()) if b >> i & 1}

    def get(self, k, default=None):
        try:
            return self[k]
        except KeyError:
            return default

    def __contains__(self, k) -> bool:
        return isinstance(k, int) and 0 <= k < len(self.arr) and bool(self.arr[k])

    def __iter__(self):
        return iter(np.flatnonzero(self.arr).tolist())

    def __len__(self) -> int:
        return self._n

