"""Breadth-first exploration of every adversarial execution from one start.

The model (``semantics``) and the checker (this module) are separate: the
checker only calls ``successors`` and reads the transitions.  Breadth-first
order makes the first violation of each property found also a shortest one.
The state graph is kept (adjacency lists; ``to_networkx`` exports it) so
cycles and strongly connected components can be analysed.

Fairness for ``terminates``: every robot is activated infinitely often and
every phase is finite (the paper's model), so a cycle is a counterexample
only if every robot acts in it — a null Look counts, since it can be
inserted wherever that robot is idle with nothing to do.  A strongly
connected component is searched for such a cycle by lifting a closed walk
through all its transitions to concrete robot identities.
"""

from __future__ import annotations

import os
from array import array
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from model.algorithms.registry import Algorithm
from model.classes import class_of
from model.costs import matching_cost
from model.geometry import Ring, Segment, Transform
from model.segment import targets as segment_targets
from model.symmetry import symmetry_group
from scheduler_explorer.oracle import CachedOracle, DomainSpec, NaiveOracle
from scheduler_explorer.properties import PROPERTY_NAMES
from scheduler_explorer.reduction import FastCanonicalizer, Identity, NaiveCanonicalizer, stabiliser
from scheduler_explorer.semantics import (
    LOOK, MOVE, SELF, AsyncCodec, Semantics, Step, all_idle, initial_state, positions_of, successors,
)

HOLDS, VIOLATED, UNKNOWN = "holds", "violated", "unknown"

# ASYNC with the fast reduction and the cached oracle runs on packed states:
# compiled (``_explore_async_compiled``, numba) when numba is installed, else
# in pure Python (``_explore_async_compact``).  COMPACT = False forces the
# generic loop below; KERNEL (or the environment variable MINSUM_KERNEL)
# = "python" forces the pure-Python compact loop, "numba" the compiled one
# everywhere; "auto" lets a sweep start in Python (``sweep.PYTHON_BUDGET``).
# Tests compare all three.
COMPACT = True
KERNEL = os.environ.get("MINSUM_KERNEL", "auto")

# The state bound per start.  The largest starts of 6 @ 24 (the default ticks for n = 6) have up to
# 3,357,973 reduced states, and at this bound they are decided (about 1.1 GiB resident each); the
# heavy starts of 6 @ 36 still stop at it (one has more than 25,000,000: README, "Speed").
DEFAULT_MAX_STATES = 4_000_000


def kernel() -> str:
    """The compact loop in use: "numba" or "python"."""
    if KERNEL == "python" or _nb is None:
        return "python"
    return "numba"


def summaries_supported(settings: "ExploreSettings") -> bool:
    """Whether explorations with these settings can use and make summaries (``explore_with(summarise=True)``)."""
    return compact_loop(settings) and kernel() == "numba" and settings.domain == "circle"


def compact_loop(settings: "ExploreSettings") -> bool:
    """Whether ``explore_with`` runs these settings on a compact loop (Python or compiled)."""
    return COMPACT and settings.scheduler == "async" and settings.reduction == "fast" and settings.cache


@dataclass(frozen=True)
class ExploreSettings:
    """How to explore; everything that changes the answer is here."""

    algorithm: Algorithm
    domain: str = "circle"
    scheduler: str = "async"
    rigid: bool = False
    delta: int = 1
    reduction: str = "fast"  # "fast" | "naive" | "none"
    cache: bool = True
    max_states: int = DEFAULT_MAX_STATES


@dataclass
class Violation:
    prop: str
    src: int  # state index where it shows (the state itself for state properties)
    dst: object = None  # canonical successor for transition properties
    detail: dict = field(default_factory=dict)
    cycle: list | None = None  # reduced state ids of a closed walk, for lassos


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

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_transitions(self) -> int:
        if isinstance(self.self_loops, ActorSets):
            return len(self.edges) + len(self.self_loops)  # no empty entries
        return len(self.edges) + sum(1 for s in self.self_loops.values() if s)

    def verdict(self, prop: str) -> str:
        if prop in self.violations:
            return VIOLATED
        return HOLDS if self.complete else UNKNOWN

    def verdicts(self) -> dict[str, str]:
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
        from scheduler_explorer.trace import build_trace

        if prop not in self.violations:
            return None
        return build_trace(self, self.violations[prop])


def start_context(alg: Algorithm, spec: DomainSpec, positions: tuple[int, ...], oracle):
    """The polygon(s) the algorithm fixes at the start, and the symmetries of the start."""
    choices = oracle.choices(positions)
    polys = sorted({c[2] for cs in choices for c in cs if c is not None})
    if spec.domain == "circle":
        group = symmetry_group(Ring(spec.ticks, positions))
    else:
        m = spec.ticks
        mirrored = tuple(sorted(m - x for x in positions))
        group = (Transform(1, 0),) + ((Transform(-1, m),) if mirrored == positions else ())
    g = group
    for poly in polys:
        g = stabiliser(g, poly, spec.ticks, spec.domain == "circle")
    return tuple(polys), g


def _is_goal(spec: DomainSpec, pos) -> bool:
    if spec.domain == "circle":
        return Ring(spec.ticks, tuple(sorted(pos))).is_uniform()
    return tuple(sorted(pos)) == segment_targets(Segment(spec.ticks, tuple(sorted(pos))))


def explore_start(ticks: int, positions, settings: ExploreSettings, oracle=None, *, loop: str | None = None,
                  limit: int | None = None, summarise: bool = False) -> Exploration:
    spec = DomainSpec(settings.domain, ticks)
    sem = Semantics(spec, settings.scheduler, settings.rigid, settings.delta)
    if oracle is None:
        oracle = (CachedOracle if settings.cache else NaiveOracle)(settings.algorithm, spec)
    return explore_with(tuple(sorted(positions)), settings, sem, oracle, loop=loop, limit=limit, summarise=summarise)


def explore_with(start: tuple[int, ...], settings: ExploreSettings, sem: Semantics, oracle, *,
                 loop: str | None = None, limit: int | None = None, summarise: bool = False) -> Exploration:
    """``loop="python"`` keeps a compact exploration out of the compiled kernel; ``limit`` (the
    pure-Python compact loop only) stops it after that many states, as an incomplete run.
    ``summarise`` (the compiled kernel on the circle only; see "summaries of explored starts") uses
    the summaries registered with ``oracle`` and returns this start's in ``Exploration.summary``."""
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    spec.config(start)  # validates
    polys, group = start_context(settings.algorithm, spec, start, oracle)
    if settings.reduction == "fast":
        canon = FastCanonicalizer(group, m, circle)
    elif settings.reduction == "naive":
        canon = NaiveCanonicalizer((start,) + polys, m, circle)
    else:
        canon = Identity()
    d_start = oracle.d_star(start)
    allowed = set(polys[0]) if len(polys) == 1 else None
    if COMPACT and sem.scheduler == "async" and settings.reduction == "fast" and isinstance(oracle, CachedOracle):
        if loop != "python" and kernel() == "numba" and len(start) <= 30 and m + 2 < 63 and _BitCodes.get(m, circle, sem.delta).CB * len(start) <= 128:
            return _explore_async_compiled(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                                           summarise and circle)
        return _explore_async_compact(start, settings, sem, oracle, polys, group, canon, d_start, allowed, limit)

    s0 = initial_state(start)
    c0 = canon.canon(s0)
    index = {c0: 0}
    states = [c0]
    parent = [-1]
    edges: list[tuple[int, int, int]] = []
    self_loops: dict[int, set] = {}
    violations: dict[str, Violation] = {}
    counts = {p: 0 for p in PROPERTY_NAMES}
    goal = dead = coll = 0
    terminal = set()

    def flag(prop, v):
        counts[prop] += 1
        if prop not in violations:
            violations[prop] = v

    if len(polys) > 1:
        flag("target_invariance", Violation("target_invariance", 0, None, {
            "text": f"at the start the robots' Looks name {len(polys)} different polygons, so the algorithm fixes no single one",
            "polygons": [list(p) for p in polys]}))

    complete = True
    queue = deque([0])
    while queue:
        idx = queue.popleft()
        if idx in terminal:
            continue
        s = states[idx]
        pos = positions_of(s)
        trans = list(successors(sem, oracle, s))
        real = [t for t in trans if not t.self_loop]
        if all_idle(s):
            if _is_goal(spec, pos):
                goal += 1
                if circle and matching_cost(start, pos, m) != d_start:
                    flag("reaches_optimum", Violation("reaches_optimum", idx, None, {
                        "text": f"the robots stop on the polygon {sorted(pos)}, which costs {matching_cost(start, pos, m)} from the start, more than D* = {d_start}",
                        "polygon": sorted(pos), "cost": matching_cost(start, pos, m), "d_star": d_start}))
                continue
            if not real:
                dead += 1
                cfg = spec.config(pos)
                detail = {"text": f"deadlock: every robot is idle and none would move, but {sorted(pos)} is not a regular {len(pos)}-gon",
                          "positions": sorted(pos), "d_star": oracle.d_star(pos)}
                if circle:
                    detail["class"] = class_of(cfg)
                flag("terminates", Violation("terminates", idx, None, detail))
                continue
        dpos = oracle.d_star(pos) if any(t.moved_ticks for t in real) else None
        for t in trans:
            if t.self_loop:
                self_loops.setdefault(idx, set()).update(t.actors)
                continue
            nxt = canon.canon(t.next)
            j = index.get(nxt)
            if j is None:
                if len(states) >= settings.max_states:
                    complete = False
                    queue.clear()
                    break
                j = len(states)
                index[nxt] = j
                states.append(nxt)
                parent.append(idx)
                if t.collision is None:
                    queue.append(j)
                else:
                    terminal.add(j)
                    coll += 1
            edges.append((idx, j, t.actors[0]))
            if t.collision is not None:
                a, b = t.collision
                flag("collision_free", Violation("collision_free", idx, nxt, {
                    "text": f"robots {a} and {b} meet at tick {t.next[a][0]}" if sem.scheduler == "async"
                    else f"robots {a} and {b} sweep overlapping arcs in one round",
                    "robots": [a, b]}))
                continue
            if allowed is not None:
                for (r, tg, poly) in t.commits:
                    if tg not in allowed:
                        flag("target_invariance", Violation("target_invariance", idx, nxt, {
                            "text": f"robot {r} commits to {tg}, not a vertex of the polygon {sorted(allowed)} fixed at the start",
                            "robot": r, "target": tg, "polygon": sorted(allowed), "its_polygon": list(poly)}))
            if t.moved_ticks:
                after = oracle.d_star(positions_of(t.next))
                if dpos - after != t.moved_ticks:
                    flag("min_sum", Violation("min_sum", idx, nxt, {
                        "text": f"a move of {t.moved_ticks} tick(s) changes D* from {dpos} to {after}",
                        "d_star_before": dpos, "d_star_after": after, "ticks_moved": t.moved_ticks}))
    if complete and "terminates" not in violations:  # a deadlock decided it already
        cyc = _find_fair_cycle(states, edges, self_loops, terminal, canon, sem, oracle, start, index)
        if cyc is not None:
            flag("terminates", cyc)
    return Exploration(settings, sem, start, polys, group, states, parent, edges, self_loops, violations,
                       counts, complete, goal, dead, coll, oracle, canon)


class PackedStates(Sequence):
    """The reduced states of a compact exploration, decoded (tuples of robots) on access."""

    def __init__(self, codec: AsyncCodec, packed: list[int]):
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

    def __eq__(self, other):
        if not isinstance(other, Sequence):
            return NotImplemented
        return len(self) == len(other) and all(a == b for a, b in zip(self, other))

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

    def __eq__(self, other):
        if not isinstance(other, Sequence):
            return NotImplemented
        return len(self) == len(other) and all(a == b for a, b in zip(self, other))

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


_GOALS: dict = {}


def _goal_masks(spec: DomainSpec, n: int) -> frozenset:
    """Bit sets of the goal configurations (what ``_is_goal`` accepts), for all-idle states."""
    key = (spec, n)
    got = _GOALS.get(key)
    if got is None:
        m = spec.ticks
        if spec.domain == "circle":
            side = m // n
            cands = [tuple(sorted((r + k * side) % m for k in range(n))) for r in range(side)]
        else:
            cands = [segment_targets(Segment(m, tuple(range(n))))]
        got = _GOALS[key] = frozenset(sum(1 << x for x in c) for c in cands if _is_goal(spec, c))
    return got


def _acyclic(n_nodes: int, flat: array) -> bool:
    """True when the edges (self-loops ignored) have no cycle.

    Breadth-first numbering makes most graphs of terminating runs point
    forwards only (src < dst), which is checked in C; otherwise Kahn decides.
    """
    src, dst = flat[0::3], flat[1::3]
    if not any(map(int.__ge__, src, dst)):
        return True
    indeg = [0] * n_nodes
    succ: list[list[int]] = [[] for _ in range(n_nodes)]
    for a, b in zip(src, dst):
        if a != b:
            succ[a].append(b)
            indeg[b] += 1
    q = [i for i in range(n_nodes) if indeg[i] == 0]
    seen = 0
    while q:
        u = q.pop()
        seen += 1
        for v in succ[u]:
            indeg[v] -= 1
            if indeg[v] == 0:
                q.append(v)
    return seen == n_nodes


def _explore_async_compact(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                           limit=None) -> Exploration:
    """``explore_with`` for ASYNC with the fast reduction, on packed states.

    Same states in the same order, same edges, same verdicts and first
    violations as the generic loop of ``explore_with``: successors come from
    ``AsyncCodec.expand`` (``_async``'s order), decisions and D* from the
    oracle's exact-position caches.  States are stored as ints (see
    ``semantics``), edges in a flat int array, null Looks as bit masks.
    """
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    n = len(start)
    codec = AsyncCodec.get(sem, n)
    BIT, IS_IDLE = codec.BIT, codec.IS_IDLE
    pack_codes, codes_of = codec.pack_codes, codec.codes
    tables = [codec.transform_table(g.sign, g.shift) for g in canon.group]
    expand = codec.expand
    choices_mask, dstar_mask = oracle.choices_mask, oracle.d_star_mask
    exact_choices, exact_dstar = oracle.exact_choices, oracle.exact_dstar
    goal_masks = _goal_masks(spec, n)
    max_states = settings.max_states if limit is None else min(limit, settings.max_states)
    unpack = codec.unpack

    s0 = codec.pack(canon.canon(initial_state(start)))
    index = {s0: 0}
    states = [s0]
    parent = array("i", [-1])
    edges = array("i")
    push_edge = edges.extend
    loops: dict[int, int] = {}
    violations: dict[str, Violation] = {}
    counts = {p: 0 for p in PROPERTY_NAMES}
    goal = dead = coll = 0
    terminal: set[int] = set()
    sorted_allowed = sorted(allowed) if allowed is not None else None

    if len(polys) > 1:
        counts["target_invariance"] += 1
        violations["target_invariance"] = Violation("target_invariance", 0, None, {
            "text": f"at the start the robots' Looks name {len(polys)} different polygons, so the algorithm fixes no single one",
            "polygons": [list(p) for p in polys]})

    complete = True
    idx = 0
    while idx < len(states):
        if terminal and idx in terminal:
            idx += 1
            continue
        s = states[idx]
        codes = codes_of(s)
        mask = sum(map(BIT.__getitem__, codes))
        n_idle = sum(map(IS_IDLE.__getitem__, codes))
        if n_idle == n:
            if mask in goal_masks:
                goal += 1
                if circle:
                    pos = tuple(r[0] for r in unpack(s))
                    cost = matching_cost(start, pos, m)
                    if cost != d_start:
                        counts["reaches_optimum"] += 1
                        if "reaches_optimum" not in violations:
                            violations["reaches_optimum"] = Violation("reaches_optimum", idx, None, {
                                "text": f"the robots stop on the polygon {sorted(pos)}, which costs {cost} from the start, more than D* = {d_start}",
                                "polygon": sorted(pos), "cost": cost, "d_star": d_start})
                idx += 1
                continue
            ch = exact_choices.get(mask)
            if ch is None:
                ch = choices_mask(mask)
            if all(c is None for cs in ch for c in cs):
                dead += 1
                pos = tuple(r[0] for r in unpack(s))
                counts["terminates"] += 1
                if "terminates" not in violations:
                    detail = {"text": f"deadlock: every robot is idle and none would move, but {sorted(pos)} is not a regular {len(pos)}-gon",
                              "positions": sorted(pos), "d_star": oracle.d_star(pos)}
                    if circle:
                        detail["class"] = class_of(spec.config(pos))
                    violations["terminates"] = Violation("terminates", idx, None, detail)
                idx += 1
                continue
            dpos = None
        else:
            if n_idle:
                ch = exact_choices.get(mask)
                if ch is None:
                    ch = choices_mask(mask)
            else:
                ch = None
            dpos = exact_dstar.get(mask)
            if dpos is None:
                dpos = dstar_mask(mask)
        for tr in expand(s, codes, mask, ch):
            kind = tr[0]
            if kind == SELF:
                loops[idx] = loops.get(idx, 0) | (1 << tr[1])
                continue
            nxt = tr[2]
            if tables:
                # The smallest image under the start's symmetries (FastCanonicalizer.canon).
                cs = list(codes_of(nxt))
                best = min([sorted(map(tb.__getitem__, cs)) for tb in tables])
                if best < cs:
                    nxt = pack_codes(best)
            j = index.get(nxt)
            if j is None:
                if len(states) >= max_states:
                    complete = False
                    break
                j = len(states)
                index[nxt] = j
                states.append(nxt)
                parent.append(idx)
                if kind == MOVE and tr[4] >= 0:
                    terminal.add(j)
                    coll += 1
            push_edge((idx, j, tr[1]))
            if kind == MOVE:
                if tr[4] >= 0:
                    counts["collision_free"] += 1
                    if "collision_free" not in violations:
                        a, b = tr[1], tr[4]
                        violations["collision_free"] = Violation("collision_free", idx, unpack(nxt), {
                            "text": f"robots {a} and {b} meet at tick {tr[3]}", "robots": [a, b]})
                    continue
                after = exact_dstar.get(tr[5])
                if after is None:
                    after = dstar_mask(tr[5])
                if dpos - after != 1:
                    counts["min_sum"] += 1
                    if "min_sum" not in violations:
                        violations["min_sum"] = Violation("min_sum", idx, unpack(nxt), {
                            "text": f"a move of 1 tick(s) changes D* from {dpos} to {after}",
                            "d_star_before": dpos, "d_star_after": after, "ticks_moved": 1})
            elif kind == LOOK and allowed is not None and tr[3] not in allowed:
                counts["target_invariance"] += 1
                if "target_invariance" not in violations:
                    r, tg, poly = tr[1], tr[3], tr[4]
                    violations["target_invariance"] = Violation("target_invariance", idx, unpack(nxt), {
                        "text": f"robot {r} commits to {tg}, not a vertex of the polygon {sorted_allowed} fixed at the start",
                        "robot": r, "target": tg, "polygon": sorted(allowed), "its_polygon": list(poly)})
        else:
            idx += 1
            continue
        break  # the state bound was hit
    state_seq = PackedStates(codec, states)
    edge_seq = FlatEdges(edges)
    self_loops = ActorSets(loops)
    # Without a min_sum violation the graph is acyclic: every edge then lowers
    # 3 * D* + sum(2 idle, 1 committed but not moved, 3 moved) (a Look by 1, a
    # Stop by 1, a Move by at least 3 - 2), and that is invariant under the
    # reduction; so the cycle search runs only where it can find something.
    # (A Stop needs delta >= 1 moved ticks for this.)  A deadlock already decides terminates, and a
    # cycle would come after it in the order violations are reported, so it is not searched for.
    if (complete and "terminates" not in violations and (counts["min_sum"] or sem.delta < 1)
            and not _acyclic(len(states), edges)):
        cyc = _fair_cycle_in_components(_scc_labels_py(len(states), edges), edges, state_seq, canon, sem, oracle, start)
        if cyc is not None:
            counts["terminates"] += 1
            violations["terminates"] = cyc
    return Exploration(settings, sem, start, polys, group, state_seq, parent, edge_seq, self_loops, violations,
                       counts, complete, goal, dead, coll, oracle, canon)


def _scc_labels_py(n_nodes: int, flat: array) -> list[int]:
    """Strongly connected component label of every node (edges src == dst ignored); iterative Tarjan."""
    succ: list[list[int]] = [[] for _ in range(n_nodes)]
    for a, b in zip(flat[0::3], flat[1::3]):
        if a != b:
            succ[a].append(b)
    index = [-1] * n_nodes
    low = [0] * n_nodes
    onstack = [False] * n_nodes
    label = [-1] * n_nodes
    stack: list[int] = []
    counter = nlab = 0
    for root in range(n_nodes):
        if index[root] >= 0:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        onstack[root] = True
        work = [(root, iter(succ[root]))]
        while work:
            v, it = work[-1]
            for w in it:
                if index[w] < 0:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    onstack[w] = True
                    work.append((w, iter(succ[w])))
                    break
                if onstack[w] and index[w] < low[v]:
                    low[v] = index[w]
            else:
                work.pop()
                if low[v] == index[v]:
                    while True:
                        w = stack.pop()
                        onstack[w] = False
                        label[w] = nlab
                        if w == v:
                            break
                    nlab += 1
                if work:
                    u = work[-1][0]
                    if low[v] < low[u]:
                        low[u] = low[v]
    return label


def _components_with_cycles(label, flat: array):
    """[(nodes, edges)] of the SCCs with at least two nodes, by smallest node.

    Nodes ascending, edges (src != dst, inside the component) in exploration order.
    """
    if _np is not None:
        lab = _np.asarray(label, _np.int64)
        if not len(lab):
            return []
        cnt = _np.bincount(lab)
        if not (cnt >= 2).any():
            return []
        keep = cnt[lab] >= 2
        nodes_all = _np.flatnonzero(keep)
        e = _np.frombuffer(flat, _np.int32).reshape(-1, 3) if isinstance(flat, array) else flat
        src, dst = e[:, 0].astype(_np.int64), e[:, 1].astype(_np.int64)
        sel = _np.flatnonzero(keep[src] & (lab[src] == lab[dst]) & (src != dst))
        by_lab_n = nodes_all[_np.argsort(lab[nodes_all], kind="stable")]
        by_lab_e = sel[_np.argsort(lab[src[sel]], kind="stable")]
        out = []
        n_lab = lab[by_lab_n]
        e_lab = lab[src[by_lab_e]]
        n_cuts = _np.flatnonzero(_np.diff(n_lab)) + 1
        e_bounds = {}
        if len(by_lab_e):
            e_cuts = _np.flatnonzero(_np.diff(e_lab)) + 1
            starts = _np.concatenate(([0], e_cuts))
            ends = _np.concatenate((e_cuts, [len(by_lab_e)]))
            for s0, s1 in zip(starts.tolist(), ends.tolist()):
                e_bounds[int(e_lab[s0])] = (s0, s1)
        for chunk in _np.split(by_lab_n, n_cuts):
            lb = int(lab[chunk[0]])
            s0, s1 = e_bounds.get(lb, (0, 0))
            ed = by_lab_e[s0:s1]
            out.append((chunk.tolist(), list(zip(src[ed].tolist(), dst[ed].tolist()))))
        out.sort(key=lambda ce: ce[0][0])
        return out
    label = list(label)
    size: dict[int, int] = {}
    for lb in label:
        size[lb] = size.get(lb, 0) + 1
    big = {lb for lb, k in size.items() if k >= 2}
    if not big:
        return []
    nodes: dict[int, list[int]] = {lb: [] for lb in big}
    for v, lb in enumerate(label):
        if lb in big:
            nodes[lb].append(v)
    comp_edges: dict[int, list[tuple[int, int]]] = {lb: [] for lb in big}
    for a, b in zip(flat[0::3], flat[1::3]):
        if a != b:
            la = label[a]
            if la in big and la == label[b]:
                comp_edges[la].append((a, b))
    return sorted(((nodes[lb], comp_edges[lb]) for lb in big), key=lambda ce: ce[0][0])


def _fair_cycle_in_components(label, flat: array, states, canon, sem, oracle, start):
    """``_find_fair_cycle`` given the SCC labels: networkx sees only the components with a cycle.

    Each component's graph is built with its nodes in increasing order and its
    edges in exploration order, which is how ``g.subgraph(comp)`` of the whole
    graph presents them, so the covering walks are the same.
    """
    comps = _components_with_cycles(label, flat)
    if not comps:
        return None
    import networkx as nx

    from scheduler_explorer.trace import lift_cycle

    for comp, edges in comps:
        g = nx.DiGraph()
        g.add_nodes_from(comp)
        g.add_edges_from(edges)
        walk = _covering_walk(g, comp[0])
        lifted = lift_cycle(states, walk, canon, sem, oracle, start, None)
        if lifted is not None and lifted["fair"]:
            return Violation("terminates", walk[0], None, {
                "text": f"a fair cycle of {lifted['cycle_steps']} steps through {len(comp)} states never reaches a regular n-gon",
                "cycle_states": len(comp)}, cycle=walk)
    return None


# --- compiled kernel (numba) -------------------------------------------------
#
# ``_explore_async_compiled`` is ``_explore_async_compact`` with the loop in
# machine code: states are rows of robot codes (the codes of ``semantics``),
# the visited set an open-addressing table, decisions come from a table of
# configuration classes (canonical bit set -> the oracle's decisions and D*)
# and are mapped back to the configuration by the same canonical form and
# transform as ``CachedOracle``.  The algorithm itself and D* are never
# computed in compiled code: when the loop needs a class it has not got, it
# stops before touching the state, lists the missing classes (scanning ahead
# through the queue), and Python fills them in from the oracle and resumes.
# The same happens when the arrays are full.  Results are identical to the
# pure-Python path (tests/test_parallel.py compares them).

try:  # pragma: no cover - depends on the installation
    import numba as _nb
    import numpy as _np
except ImportError:  # pragma: no cover
    _nb = None
    _np = None

_K_DONE, _K_NEED_CLASS, _K_NEED_SPACE = 0, 1, 2
# counters
_C_NS, _C_NE, _C_IDX, _C_NGOAL, _C_DEAD, _C_COLL, _C_COMPLETE, _C_NEED = range(8)
_P_COLL, _P_MIN, _P_TI, _P_TERM = 0, 1, 2, 3
# acc: targets committed here, and what the summarised starts reached add ("summaries of explored starts")
_A_TLOCAL, _A_TLEAF, _A_PLEAF, _A_FLEAF, _A_LEAVES = range(5)
_NEED_MAX = 512

if _nb is not None:
    _njit = _nb.njit(cache=True, nogil=True)

    @_njit
    def _k_mask_positions(mask, n, pos):
        k = 0
        x = 0
        while mask:
            if mask & 1:
                pos[k] = x
                k += 1
            mask >>= 1
            x += 1
        return k

    @_njit
    def _k_canon(mask, n, m, circle, pos, gr, canon):
        """``_k_canon_pos`` of the configuration with bit set ``mask``."""
        _k_mask_positions(mask, n, pos)
        return _k_canon_pos(pos, n, m, circle, gr, canon)

    @_njit
    def _k_canon_pos(pos, n, m, circle, gr, canon):
        """Canonical bit set of the configuration ``mask``, the transform onto it (as oracle._canon)
        and the anchor: canonical robot k is robot (anchor + sign * k) mod n of the configuration.

        Circle: the first smallest of the 2n candidate gap sequences (robot i
        clockwise, then counter-clockwise, for i = 0..n-1), read from ``gr`` =
        gaps twice then reversed gaps twice, exactly as ``ring_canonical``.
        """
        if circle:
            n2 = 2 * n
            for i in range(n):
                g = pos[i + 1] - pos[i] if i < n - 1 else pos[0] - pos[n - 1] + m
                gr[i] = g
                gr[i + n] = g
                gr[n2 + n - 1 - i] = g  # reversed gaps: rg[k] = gaps[n-1-k]
                gr[n2 + n2 - 1 - i] = g
            best = 0  # offset of the best candidate in gr
            best_k = 0
            for k in range(1, n2):
                i = k >> 1
                if k & 1:
                    off = n2 + (n - i if i else 0)
                else:
                    off = i
                for j in range(n):
                    a = gr[off + j]
                    b = gr[best + j]
                    if a != b:
                        if a < b:
                            best = off
                            best_k = k
                        break
            sign = 1 if best_k % 2 == 0 else -1
            anchor = best_k >> 1
            shift = (-sign * pos[anchor]) % m
            c = 0
            cmask = 1
            canon[0] = 0
            for j in range(n - 1):
                c += gr[best + j]
                canon[j + 1] = c
                cmask |= 1 << c
            return cmask, sign, shift, anchor
        less = False
        for j in range(n):
            a = m - pos[n - 1 - j]
            if a != pos[j]:
                less = a < pos[j]
                break
        cmask = 0
        if less:
            for j in range(n):
                canon[j] = m - pos[n - 1 - j]
                cmask |= 1 << canon[j]
            return cmask, -1, m, n - 1
        for j in range(n):
            canon[j] = pos[j]
            cmask |= 1 << canon[j]
        return cmask, 1, 0, 0

    @_njit
    def _k_mix(h):
        # murmur3's finaliser: every input bit reaches the low bits used as the slot
        h ^= h >> _np.uint64(33)
        h *= _np.uint64(0xFF51AFD7ED558CCD)
        h ^= h >> _np.uint64(33)
        h *= _np.uint64(0xC4CEB9FE1A85EC53)
        h ^= h >> _np.uint64(33)
        return h

    @_njit
    def _k_class_lookup(ckeys, cvals, cmask):
        size = ckeys.shape[0]
        h = _np.int64(_k_mix(_np.uint64(cmask)) & _np.uint64(size - 1))
        while True:
            k = ckeys[h]
            if k == cmask:
                return cvals[h]
            if k == 0:
                return -1
            h = (h + 1) & (size - 1)

    @_njit
    def _k_class_insert(ckeys, cvals, cmask, e):
        size = ckeys.shape[0]
        h = _np.int64(_k_mix(_np.uint64(cmask)) & _np.uint64(size - 1))
        while ckeys[h] != 0 and ckeys[h] != cmask:
            h = (h + 1) & (size - 1)
        ckeys[h] = cmask
        cvals[h] = e

    @_njit
    def _k_world_options(e, sign, shift, anchor, n, m, circle, copt_cnt, copt_t, copt_d, wcnt, wt, wd):
        """The class entry's decisions mapped back onto the robots of the configuration, as CachedOracle.choices."""
        if circle:
            isg, ish = sign, (-sign * shift) % m
        else:
            isg, ish = sign, shift
        for k in range(n):
            j = (anchor + sign * k) % n
            c = copt_cnt[e, k]
            wcnt[j] = c
            for o in range(c):
                t = copt_t[e, k, o]
                if t < 0:
                    wt[j, o] = -1
                    wd[j, o] = 0
                else:
                    v = isg * t + ish
                    wt[j, o] = v % m if circle else v
                    wd[j, o] = isg * copt_d[e, k, o]

    @_njit
    def _k_hash_row(row, n):
        h = _np.uint64(14695981039346656037)
        for j in range(n):
            h = (h ^ _np.uint64(row[j])) * _np.uint64(1099511628211)
        return _k_mix(h)

    @_njit
    def _k_pack(row, n, CB):
        """The codes of a sorted state as a 128-bit key (two int64 bit patterns)."""
        hi = _np.uint64(0)
        lo = _np.uint64(0)
        sh = _np.uint64(CB)
        back = _np.uint64(64 - CB)
        for q in range(n):
            hi = (hi << sh) | (lo >> back)
            lo = (lo << sh) | _np.uint64(row[q])
        return _np.int64(hi), _np.int64(lo)

    @_njit
    def _k_slot(hi, lo, size):
        h = _k_mix(_k_mix(_np.uint64(lo)) ^ _np.uint64(hi))
        return _np.int64(h & _np.uint64(size - 1))

    @_njit
    def _k_find_or_add(S, htab, row, n, CB, ctr, parent, src, max_states):
        """Index of state ``row`` (added if new); -1 if new and the bound is reached. Second value: added.

        A slot holds the state's 128-bit key and its index, so a probe reads one place.
        """
        size = htab.shape[0]
        hi, lo = _k_pack(row, n, CB)
        slot = _k_slot(hi, lo, size)
        while True:
            v = htab[slot, 2]
            if v < 0:
                break
            if htab[slot, 1] == lo and htab[slot, 0] == hi:
                return v, False
            slot = (slot + 1) & (size - 1)
        ns = ctr[_C_NS]
        if ns >= max_states:
            return -1, False
        for q in range(n):
            S[ns, q] = row[q]
        htab[slot, 0] = hi
        htab[slot, 1] = lo
        htab[slot, 2] = ns
        parent[ns] = src
        ctr[_C_NS] = ns + 1
        return ns, True

    @_njit
    def _k_rehash(S, ns, n, CB, htab):
        size = htab.shape[0]
        for j in range(ns):
            hi, lo = _k_pack(S[j], n, CB)
            slot = _k_slot(hi, lo, size)
            while htab[slot, 2] >= 0:
                slot = (slot + 1) & (size - 1)
            htab[slot, 0] = hi
            htab[slot, 1] = lo
            htab[slot, 2] = j

    @_njit
    def _k_sort_row(row, n):
        for a in range(1, n):
            v = row[a]
            b = a - 1
            while b >= 0 and row[b] > v:
                row[b + 1] = row[b]
                b -= 1
            row[b + 1] = v

    @_njit
    def _k_canon_state(row, n, m, circle, F, garr, img, best):
        """Replace ``row`` (sorted) by its smallest image under the group (FastCanonicalizer.canon).

        ``garr`` holds the (sign, shift) of the start's symmetries other than the identity;
        ``F`` = (shift of x, shift of target + 1, shift of direction + 1, target mask).
        """
        ng = garr.shape[0]
        if ng == 0:
            return
        SX, ST, SD, TM = F[0], F[1], F[2], F[3]
        for q in range(n):
            best[q] = row[q]
        for g in range(ng):
            sg = garr[g, 0]
            sh = garr[g, 1]
            for q in range(n):
                c = row[q]
                x = c >> SX
                tg1 = (c >> ST) & TM
                d1 = (c >> SD) & 3
                mv = c & ((1 << SD) - 1)
                x2 = sg * x + sh
                if circle:
                    x2 %= m
                t2 = 0
                if tg1:
                    t2 = sg * (tg1 - 1) + sh
                    if circle:
                        t2 %= m
                    t2 += 1
                img[q] = (x2 << SX) | (t2 << ST) | (((d1 - 1) * sg + 1) << SD) | mv
            _k_sort_row(img, n)
            for q in range(n):
                if img[q] != best[q]:
                    if img[q] < best[q]:
                        for r in range(n):
                            best[r] = img[r]
                    break
        for q in range(n):
            row[q] = best[q]

    @_njit
    def _k_need(need, ctr, cmask):
        c = ctr[_C_NEED]
        for q in range(c):
            if need[q] == cmask:
                return
        if c < need.shape[0]:
            need[c] = cmask
            ctr[_C_NEED] = c + 1

    @_njit
    def _k_lookups(codes, n, m, circle, F, ckeys, cvals, pos, gr, canon, ment, need, ctr):
        """Class entries a state needs: ``ment[n]`` its own, ``ment[q]`` after robot q's move (-1: none needed).

        Missing classes go to ``need``; returns False if any is missing.
        """
        SX, ST, SD, TM = F[0], F[1], F[2], F[3]
        mask = 0
        for q in range(n):
            mask |= 1 << (codes[q] >> SX)
        ok = True
        for q in range(n):
            ment[q] = -1
            c = codes[q]
            if (c >> ST) & TM == 0:
                continue
            x = c >> SX
            y = x + ((c >> SD) & 3) - 1
            if circle:
                if y == m:
                    y = 0
                elif y < 0:
                    y = m - 1
            if mask & (1 << y):
                continue  # a collision: no D* needed
            for r in range(n):
                pos[r] = codes[r] >> SX
            pos[q] = y
            _k_sort_row(pos, n)
            cm, sg, sh, an = _k_canon_pos(pos, n, m, circle, gr, canon)
            e = _k_class_lookup(ckeys, cvals, cm)
            ment[q] = e
            if e < 0:
                _k_need(need, ctr, cm)
                ok = False
        return ok

    @_njit
    def _k_mask_back(mask, sign, shift, m, circle):
        """A bit set of canonical positions mapped back as ``_k_world_options`` maps targets."""
        ish = (-sign * shift) % m if circle else shift
        out = 0
        for t in range(64):
            if (mask >> t) & 1:
                v = sign * t + ish
                out |= 1 << (v % m if circle else v)
        return out

    @_njit
    def _k_is_goal(codes, n, F, goals_mask):
        mask = 0
        for q in range(n):
            c = codes[q]
            if (c >> F[1]) & F[3] != 0:
                return False
            mask |= 1 << (c >> F[0])
        for g in range(goals_mask.shape[0]):
            if goals_mask[g] == mask:
                return True
        return False

    @_njit
    def _k_explore(n, m, circle, delta, rigid, F, garr, allowed, has_allowed, goals_mask, max_states,
                   ckeys, cvals, copt_cnt, copt_t, copt_d, cdstar, sT, sP, sF, dstart,
                   S, htab, parent, term, loops, E, goals, ctr, vcount, vfirst, need, acc):
        SX, ST, SD, TM, CB = F[0], F[1], F[2], F[3], F[4]
        pos = _np.empty(n, _np.int64)
        gr = _np.empty(4 * n, _np.int64)
        canon = _np.empty(n, _np.int64)
        codes = _np.empty(n, _np.int64)
        row = _np.empty(n, _np.int64)
        img = _np.empty(n, _np.int64)
        best = _np.empty(n, _np.int64)
        ment = _np.empty(n, _np.int64)
        wcnt = _np.zeros(n, _np.int64)
        wt = _np.empty((n, 2), _np.int64)
        wd = _np.empty((n, 2), _np.int64)
        cap = S.shape[0]
        ecap = E.shape[0]
        gcap = goals.shape[0]
        idx = ctr[_C_IDX]
        while idx < ctr[_C_NS]:
            if term[idx]:
                idx += 1
                continue
            mask = 0
            n_idle = 0
            for q in range(n):
                c = S[idx, q]
                codes[q] = c
                mask |= 1 << (c >> SX)
                if (c >> ST) & TM == 0:
                    n_idle += 1
            if n_idle == n and _k_is_goal(codes, n, F, goals_mask):
                if ctr[_C_NGOAL] + 1 > gcap:
                    ctr[_C_IDX] = idx
                    return _K_NEED_SPACE
                goals[ctr[_C_NGOAL]] = idx
                ctr[_C_NGOAL] += 1
                idx += 1
                continue
            # Everything this state needs, before it is touched.
            ctr[_C_NEED] = 0
            for q in range(n):
                pos[q] = codes[q] >> SX
            cm, sg, sh, an = _k_canon_pos(pos, n, m, circle, gr, canon)
            e = _k_class_lookup(ckeys, cvals, cm)
            if e < 0:
                _k_need(need, ctr, cm)
            ok = _k_lookups(codes, n, m, circle, F, ckeys, cvals, pos, gr, canon, ment, need, ctr)
            if e < 0 or not ok:
                look = idx + 1
                while look < ctr[_C_NS] and ctr[_C_NEED] < need.shape[0] // 2 and look < idx + 4096:
                    if not term[look]:
                        amask = 0
                        for q in range(n):
                            row[q] = S[look, q]
                            amask |= 1 << (row[q] >> SX)
                        if not _k_is_goal(row, n, F, goals_mask):
                            cm2, sg2, sh2, an2 = _k_canon(amask, n, m, circle, pos, gr, canon)
                            if _k_class_lookup(ckeys, cvals, cm2) < 0:
                                _k_need(need, ctr, cm2)
                            _k_lookups(row, n, m, circle, F, ckeys, cvals, pos, gr, canon, img, need, ctr)
                    look += 1
                ctr[_C_IDX] = idx
                return _K_NEED_CLASS
            if dstart >= 0 and n_idle == n and idx != 0 and sF[e] >= 0 and cdstar[e] < dstart:
                # the configuration of a start explored before, of smaller D*: take over its summary
                acc[_A_TLEAF] |= _k_mask_back(sT[e], sg, sh, m, circle)
                acc[_A_PLEAF] |= _k_mask_back(sP[e], sg, sh, m, circle)
                acc[_A_FLEAF] |= sF[e]
                acc[_A_LEAVES] += 1
                idx += 1
                continue
            if ctr[_C_NS] + 3 * n + 1 > cap or ctr[_C_NE] + 3 * n + 1 > ecap:
                ctr[_C_IDX] = idx
                return _K_NEED_SPACE
            dpos = 0
            if n_idle:
                _k_world_options(e, sg, sh, an, n, m, circle, copt_cnt, copt_t, copt_d, wcnt, wt, wd)
            if n_idle == n:
                moving = False
                for j in range(n):
                    for o in range(wcnt[j]):
                        if wt[j, o] >= 0:
                            moving = True
                if not moving:
                    ctr[_C_DEAD] += 1
                    vcount[_P_TERM] += 1
                    if vfirst[_P_TERM, 0] < 0:
                        vfirst[_P_TERM, 0] = idx
                    idx += 1
                    continue
            else:
                dpos = cdstar[e]
            for i in range(n):
                c = codes[i]
                tg1 = (c >> ST) & TM
                if tg1 == 0:  # idle: Look
                    for o in range(wcnt[i]):
                        t = wt[i, o]
                        if t < 0:
                            loops[idx] |= 1 << i
                            continue
                        d = wd[i, o]
                        for q in range(n):
                            row[q] = codes[q]
                        row[i] = c + ((t + 1) << ST) + (d << SD)
                        acc[_A_TLOCAL] |= 1 << t
                        _k_canon_state(row, n, m, circle, F, garr, img, best)
                        j, added = _k_find_or_add(S, htab, row, n, CB, ctr, parent, idx, max_states)
                        if j < 0:
                            ctr[_C_COMPLETE] = 0
                            ctr[_C_IDX] = idx
                            return _K_DONE
                        ne = ctr[_C_NE]
                        E[ne, 0] = idx
                        E[ne, 1] = j
                        E[ne, 2] = i
                        ctr[_C_NE] = ne + 1
                        if has_allowed and not (allowed >> t) & 1:
                            vcount[_P_TI] += 1
                            if vfirst[_P_TI, 0] < 0:
                                vfirst[_P_TI, 0] = idx
                                vfirst[_P_TI, 1] = j
                                vfirst[_P_TI, 2] = i
                                vfirst[_P_TI, 3] = t
                                vfirst[_P_TI, 4] = o
                    continue
                x = c >> SX
                tg = tg1 - 1
                d = ((c >> SD) & 3) - 1
                mv = c & ((1 << SD) - 1)
                y = x + d
                wrapped = False
                if circle:
                    if y == m:
                        y = 0
                        wrapped = True
                    elif y < 0:
                        y = m - 1
                        wrapped = True
                if y == tg:
                    nc = (y << SX) | (1 << SD)
                else:
                    nc = c + ((y - x) << SX) + (1 if mv < delta else 0)
                for q in range(n):
                    row[q] = codes[q]
                row[i] = nc
                hit = -1
                if mask & (1 << y):
                    for q in range(n):
                        if q != i and codes[q] >> SX == y:
                            hit = q
                            break
                    _k_sort_row(row, n)
                elif wrapped:
                    _k_sort_row(row, n)
                _k_canon_state(row, n, m, circle, F, garr, img, best)
                j, added = _k_find_or_add(S, htab, row, n, CB, ctr, parent, idx, max_states)
                if j < 0:
                    ctr[_C_COMPLETE] = 0
                    ctr[_C_IDX] = idx
                    return _K_DONE
                if added and hit >= 0:
                    term[j] = 1
                    ctr[_C_COLL] += 1
                ne = ctr[_C_NE]
                E[ne, 0] = idx
                E[ne, 1] = j
                E[ne, 2] = i
                ctr[_C_NE] = ne + 1
                if hit >= 0:
                    vcount[_P_COLL] += 1
                    if vfirst[_P_COLL, 0] < 0:
                        vfirst[_P_COLL, 0] = idx
                        vfirst[_P_COLL, 1] = j
                        vfirst[_P_COLL, 2] = i
                        vfirst[_P_COLL, 3] = hit
                        vfirst[_P_COLL, 4] = y
                else:
                    after = cdstar[ment[i]]
                    if dpos - after != 1:
                        vcount[_P_MIN] += 1
                        if vfirst[_P_MIN, 0] < 0:
                            vfirst[_P_MIN, 0] = idx
                            vfirst[_P_MIN, 1] = j
                            vfirst[_P_MIN, 2] = dpos
                            vfirst[_P_MIN, 3] = after
                if not rigid and mv >= delta:
                    for q in range(n):
                        row[q] = codes[q]
                    row[i] = (x << SX) | (1 << SD)
                    _k_canon_state(row, n, m, circle, F, garr, img, best)
                    j, added = _k_find_or_add(S, htab, row, n, CB, ctr, parent, idx, max_states)
                    if j < 0:
                        ctr[_C_COMPLETE] = 0
                        ctr[_C_IDX] = idx
                        return _K_DONE
                    ne = ctr[_C_NE]
                    E[ne, 0] = idx
                    E[ne, 1] = j
                    E[ne, 2] = i
                    ctr[_C_NE] = ne + 1
            idx += 1
        ctr[_C_IDX] = idx
        return _K_DONE

    @_njit
    def _k_scc(nn, E, ne):
        """Strongly connected component label of every node (edges src == dst ignored); iterative Tarjan."""
        deg = _np.zeros(nn + 1, _np.int64)
        for k in range(ne):
            if E[k, 0] != E[k, 1]:
                deg[E[k, 0] + 1] += 1
        for v in range(nn):
            deg[v + 1] += deg[v]
        adj = _np.empty(deg[nn], _np.int64)
        fill = deg[:nn].copy()
        for k in range(ne):
            a = E[k, 0]
            if a != E[k, 1]:
                adj[fill[a]] = E[k, 1]
                fill[a] += 1
        index = _np.full(nn, -1, _np.int64)
        low = _np.zeros(nn, _np.int64)
        onstack = _np.zeros(nn, _np.bool_)
        label = _np.full(nn, -1, _np.int64)
        stack = _np.empty(nn, _np.int64)
        sp = 0
        cs_node = _np.empty(nn, _np.int64)
        cs_edge = _np.empty(nn, _np.int64)
        counter = 0
        nlab = 0
        for root in range(nn):
            if index[root] >= 0:
                continue
            top = 0
            cs_node[0] = root
            cs_edge[0] = deg[root]
            index[root] = counter
            low[root] = counter
            counter += 1
            stack[sp] = root
            sp += 1
            onstack[root] = True
            while top >= 0:
                v = cs_node[top]
                k = cs_edge[top]
                if k < deg[v + 1]:
                    cs_edge[top] = k + 1
                    w = adj[k]
                    if index[w] < 0:
                        index[w] = counter
                        low[w] = counter
                        counter += 1
                        stack[sp] = w
                        sp += 1
                        onstack[w] = True
                        top += 1
                        cs_node[top] = w
                        cs_edge[top] = deg[w]
                    elif onstack[w]:
                        if index[w] < low[v]:
                            low[v] = index[w]
                else:
                    if low[v] == index[v]:
                        while True:
                            sp -= 1
                            w = stack[sp]
                            onstack[w] = False
                            label[w] = nlab
                            if w == v:
                                break
                        nlab += 1
                    top -= 1
                    if top >= 0:
                        u = cs_node[top]
                        if low[v] < low[u]:
                            low[u] = low[v]
        return label


class _BitCodes:
    """The compiled kernel's robot codes: bit fields x | target + 1 | direction + 1 | moved, most significant first.

    They order robots as the tuples (and ``AsyncCodec``'s codes) do, and decode with shifts.
    """

    _CACHE: dict = {}

    @classmethod
    def get(cls, m: int, circle: bool, delta: int) -> "_BitCodes":
        key = (m, circle, delta)
        got = cls._CACHE.get(key)
        if got is None:
            got = cls._CACHE[key] = cls(m, circle, delta)
        return got

    def __init__(self, m: int, circle: bool, delta: int):
        npos = m if circle else m + 1
        self.SD = max(1, int(delta).bit_length())
        self.ST = self.SD + 2
        tb = max(1, npos.bit_length())
        self.SX = self.ST + tb
        self.TM = (1 << tb) - 1
        self.CB = self.SX + max(1, (npos - 1).bit_length())  # bits of a code
        self.F = _np.array([self.SX, self.ST, self.SD, self.TM, self.CB], _np.int64)

    def code(self, r) -> int:
        x, tg, d, mv = r
        return (x << self.SX) | ((tg + 1) << self.ST) | ((d + 1) << self.SD) | mv

    def robot(self, c: int) -> tuple:
        return (c >> self.SX, ((c >> self.ST) & self.TM) - 1, ((c >> self.SD) & 3) - 1, c & ((1 << self.SD) - 1))


class RowStates(Sequence):
    """The reduced states of a compiled exploration: rows of robot codes, decoded on access."""

    def __init__(self, codes: "_BitCodes", rows):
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

    __eq__ = PackedStates.__eq__
    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"RowStates({len(self)} states)"


class ArrayActorSets(ActorSets):
    """``ActorSets`` over an array of bit masks indexed by state (zero: no null Look)."""

    def __init__(self, arr):
        self.arr = arr
        self._n = int(_np.count_nonzero(arr))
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
        return iter(_np.flatnonzero(self.arr).tolist())

    def __len__(self) -> int:
        return self._n


class _ClassArrays:
    """The oracle's class cache as arrays for the compiled kernel (canonical bit set -> decisions, D*)."""

    def __init__(self, n: int):
        self.n = n
        self.count = 0
        self.ckeys = _np.zeros(1 << 12, _np.int64)
        self.cvals = _np.full(1 << 12, -1, _np.int64)
        cap = 1 << 11
        self.copt_cnt = _np.zeros((cap, n), _np.int64)
        self.copt_t = _np.full((cap, n, 2), -1, _np.int64)
        self.copt_d = _np.zeros((cap, n, 2), _np.int64)
        self.cdstar = _np.zeros(cap, _np.int64)
        # a summarised start's targets, goal positions and flags ("summaries of explored starts"); sF = -1: none
        self.sT = _np.zeros(cap, _np.int64)
        self.sP = _np.zeros(cap, _np.int64)
        self.sF = _np.full(cap, -1, _np.int64)

    def _grow(self):
        cap = 2 * len(self.cdstar)
        for name in ("copt_cnt", "copt_t", "copt_d", "cdstar", "sT", "sP", "sF"):
            a = getattr(self, name)
            b = _np.zeros((cap,) + a.shape[1:], a.dtype)
            if name in ("copt_t", "sF"):
                b[:] = -1
            b[:len(a)] = a
            setattr(self, name, b)

    def add(self, cmask: int, choices, dstar: int):
        e = self.count
        if e >= len(self.cdstar):
            self._grow()
        for k, cs in enumerate(choices):
            self.copt_cnt[e, k] = len(cs)
            for o, c in enumerate(cs):
                if c is not None:
                    self.copt_t[e, k, o] = c[0]
                    self.copt_d[e, k, o] = c[1]
        self.cdstar[e] = dstar
        self.count = e + 1
        if 2 * self.count > len(self.ckeys):
            keys, vals = self.ckeys, self.cvals
            self.ckeys = _np.zeros(2 * len(keys), _np.int64)
            self.cvals = _np.full(2 * len(keys), -1, _np.int64)
            for h in _np.flatnonzero(keys).tolist():
                _k_class_insert(self.ckeys, self.cvals, keys[h], vals[h])
        _k_class_insert(self.ckeys, self.cvals, cmask, e)


def _class_arrays(oracle, n: int) -> "_ClassArrays":
    tbl = oracle.compiled.get(n)
    if tbl is None:
        tbl = oracle.compiled[n] = _ClassArrays(n)
    return tbl


def _fill_classes(oracle, tbl: "_ClassArrays", masks) -> None:
    """Class entries for canonical bit sets: from the oracle's class caches, computed there if new."""
    for cm in dict.fromkeys(int(x) for x in masks):
        canon = CachedOracle.positions_of_mask(cm)
        got, dv = oracle.class_facts(canon)
        tbl.add(cm, got, dv)


def _int_array(a) -> array:
    """An int32 numpy array as an ``array("i")``, copied once (``tobytes`` would copy it twice)."""
    out = array("i")
    if a.size:  # memoryview cannot cast an empty view
        out.frombytes(memoryview(_np.ascontiguousarray(a)).cast("B"))
    return out


def _grow_rows(a, cap, fill=0):
    b = _np.full((cap,) + a.shape[1:], fill, a.dtype)
    b[:len(a)] = a
    return b


def _explore_async_compiled(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                            summarise=False) -> Exploration:
    """``_explore_async_compact`` with the loop compiled (see the comment at the top of this section)."""
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    n = len(start)
    bits = _BitCodes.get(m, circle, sem.delta)
    tbl = _class_arrays(oracle, n)
    garr = _np.array([(g.sign, g.shift) for g in canon.group], _np.int64).reshape(-1, 2)
    goals_mask = _np.array(sorted(_goal_masks(spec, n)), _np.int64)
    allowed_bits = sum(1 << t for t in allowed) if allowed is not None else 0
    cap, ecap, gcap = 256, 1024, 16
    S = _np.zeros((cap, n), _np.int32)
    htab = _np.full((2 * cap, 3), -1, _np.int64)
    parent = _np.zeros(cap, _np.int32)
    term = _np.zeros(cap, _np.int8)
    loops = _np.zeros(cap, _np.int32)
    E = _np.zeros((ecap, 3), _np.int32)
    goals = _np.zeros(gcap, _np.int64)
    ctr = _np.zeros(8, _np.int64)
    vcount = _np.zeros(5, _np.int64)
    vfirst = _np.full((5, 6), -1, _np.int64)
    need = _np.zeros(_NEED_MAX, _np.int64)
    acc = _np.zeros(5, _np.int64)
    S[0] = sorted(bits.code(r) for r in canon.canon(initial_state(start)))
    parent[0] = -1
    _k_rehash(S, 1, n, bits.CB, htab)
    ctr[_C_NS] = 1
    ctr[_C_COMPLETE] = 1
    while True:
        status = _k_explore(n, m, circle, sem.delta, sem.rigid, bits.F, garr, allowed_bits,
                            allowed is not None, goals_mask, settings.max_states,
                            tbl.ckeys, tbl.cvals, tbl.copt_cnt, tbl.copt_t, tbl.copt_d, tbl.cdstar,
                            tbl.sT, tbl.sP, tbl.sF, d_start if summarise else -1,
                            S, htab, parent, term, loops, E, goals, ctr, vcount, vfirst, need, acc)
        if status == _K_DONE:
            break
        if status == _K_NEED_CLASS:
            _fill_classes(oracle, tbl, need[:ctr[_C_NEED]])
            continue
        if ctr[_C_NS] + 3 * n + 1 > len(S):
            cap = 2 * len(S)
            S, parent, term, loops = _grow_rows(S, cap), _grow_rows(parent, cap), _grow_rows(term, cap), _grow_rows(loops, cap)
            htab = _np.full((2 * cap, 3), -1, _np.int64)
            _k_rehash(S, int(ctr[_C_NS]), n, bits.CB, htab)
        if ctr[_C_NE] + 3 * n + 1 > len(E):
            E = _grow_rows(E, 2 * len(E))
        if ctr[_C_NGOAL] + 1 > len(goals):
            goals = _grow_rows(goals, 2 * len(goals))
    ns, ne = int(ctr[_C_NS]), int(ctr[_C_NE])
    complete = bool(ctr[_C_COMPLETE])
    states = RowStates(bits, S[:ns])
    parent_a, flat = _int_array(parent[:ns]), _int_array(E[:ne])
    self_loops = ArrayActorSets(loops[:ns])
    terminal = set(_np.flatnonzero(term[:ns]).tolist())
    violations: dict[str, Violation] = {}
    counts = {p: 0 for p in PROPERTY_NAMES}
    if len(polys) > 1:
        counts["target_invariance"] += 1
        violations["target_invariance"] = Violation("target_invariance", 0, None, {
            "text": f"at the start the robots' Looks name {len(polys)} different polygons, so the algorithm fixes no single one",
            "polygons": [list(p) for p in polys]})
    vc = vcount.tolist()
    vf = vfirst.tolist()
    counts["collision_free"] += vc[_P_COLL]
    if vc[_P_COLL]:
        src, dst, a, b, y = vf[_P_COLL][:5]
        violations["collision_free"] = Violation("collision_free", src, states[dst], {
            "text": f"robots {a} and {b} meet at tick {y}", "robots": [a, b]})
    counts["min_sum"] += vc[_P_MIN]
    if vc[_P_MIN]:
        src, dst, before, after = vf[_P_MIN][:4]
        violations["min_sum"] = Violation("min_sum", src, states[dst], {
            "text": f"a move of 1 tick(s) changes D* from {before} to {after}",
            "d_star_before": before, "d_star_after": after, "ticks_moved": 1})
    counts["target_invariance"] += vc[_P_TI]
    if vc[_P_TI] and "target_invariance" not in violations:
        src, dst, r, tg, o = vf[_P_TI][:5]
        pos = tuple(x[0] for x in states[src])
        poly = oracle.choices(pos)[r][o][2]
        violations["target_invariance"] = Violation("target_invariance", src, states[dst], {
            "text": f"robot {r} commits to {tg}, not a vertex of the polygon {sorted(allowed)} fixed at the start",
            "robot": r, "target": tg, "polygon": sorted(allowed), "its_polygon": list(poly)})
    counts["terminates"] += vc[_P_TERM]
    if vc[_P_TERM]:
        src = vf[_P_TERM][0]
        pos = tuple(x[0] for x in states[src])
        detail = {"text": f"deadlock: every robot is idle and none would move, but {sorted(pos)} is not a regular {len(pos)}-gon",
                  "positions": sorted(pos), "d_star": oracle.d_star(pos)}
        if circle:
            detail["class"] = class_of(spec.config(pos))
        violations["terminates"] = Violation("terminates", src, None, detail)
    n_goal = int(ctr[_C_NGOAL])
    if circle:
        for gi in goals[:n_goal].tolist():
            pos = tuple(x[0] for x in states[gi])
            cost = matching_cost(start, pos, m)
            if cost != d_start:
                counts["reaches_optimum"] += 1
                if "reaches_optimum" not in violations:
                    violations["reaches_optimum"] = Violation("reaches_optimum", gi, None, {
                        "text": f"the robots stop on the polygon {sorted(pos)}, which costs {cost} from the start, more than D* = {d_start}",
                        "polygon": sorted(pos), "cost": cost, "d_star": d_start})
    leaves = int(acc[_A_LEAVES])
    if leaves:
        complete = _apply_leaves(acc, start, m, d_start, allowed, counts, violations, complete)
    if complete and "terminates" not in violations and (vc[_P_MIN] or sem.delta < 1):  # as in the compact loop
        label = _k_scc(ns, E, ne)
        cyc = _fair_cycle_in_components(label, flat, states, canon, sem, oracle, start)
        if cyc is not None:
            counts["terminates"] += 1
            violations["terminates"] = cyc
    summary = None
    if summarise:
        goal_bits = 0
        for gi in goals[:n_goal].tolist():
            for x in states[gi]:
                goal_bits |= 1 << x[0]
        summary = _summary(start, m, canon.group, int(acc[_A_TLOCAL]) | int(acc[_A_TLEAF]),
                           goal_bits | int(acc[_A_PLEAF]), violations, complete)
    return Exploration(settings, sem, start, polys, group, states, parent_a, FlatEdges(flat), self_loops, violations,
                       counts, complete, n_goal, int(ctr[_C_DEAD]), int(ctr[_C_COLL]), oracle, canon, summary, leaves)


# --- summaries of explored starts -------------------------------------------
# A state in which every robot is idle is the start of its configuration: what
# can happen from it is what can happen from that start, up to an isometry.  So
# once a start B has been explored, a later exploration that reaches an all-idle
# state of B's configuration need not go on from it, if it learns what B's runs
# can do: reach a collision, a min_sum violation or a deadlock / fair cycle
# (start-independent), commit to which targets and stop on which polygons (in
# B's canonical coordinates; the later start checks them against its own fixed
# polygon and D*).  Starts are explored in increasing D*, and only a start of
# smaller D* than the current one is used, so every summary used is final; the
# verdicts are the same as without summaries whenever both explorations are
# complete (tests/test_summaries.py), but states, counts and first violations
# are not, so a sweep with summaries keeps no traces.
_F_COLL, _F_MIN, _F_TERM, _F_INCOMPLETE = 1, 2, 4, 8
_FLAG_PROPS = ((_F_COLL, "collision_free"), (_F_MIN, "min_sum"), (_F_TERM, "terminates"))


def register_summary(oracle, summary: tuple[int, int, int, int]) -> None:
    """Let explorations with ``oracle`` use an explored start's summary."""
    cm, targets, goals, flags = summary
    tbl = _class_arrays(oracle, cm.bit_count())
    e = _k_class_lookup(tbl.ckeys, tbl.cvals, cm)
    if e < 0:
        _fill_classes(oracle, tbl, [cm])
        e = _k_class_lookup(tbl.ckeys, tbl.cvals, cm)
    tbl.sT[e], tbl.sP[e], tbl.sF[e] = targets, goals, flags


def clear_summaries(oracle) -> None:
    """Forget every summary registered with ``oracle``."""
    for tbl in getattr(oracle, "compiled", {}).values():
        tbl.sF[:] = -1


def _bits(mask: int) -> list[int]:
    return [t for t in range(mask.bit_length()) if (mask >> t) & 1]


def _apply_leaves(acc, start, m, d_start, allowed, counts, violations, complete) -> bool:
    """The summarised starts' part of the verdicts; returns whether the exploration is still complete."""
    flags = int(acc[_A_FLEAF])
    via = "a run reaches an all-idle configuration of a start explored before (smaller D*) whose runs "
    for bit, prop in _FLAG_PROPS:
        if flags & bit:
            counts[prop] += 1
            violations.setdefault(prop, Violation(prop, 0, None, {"text": via + f"violate {prop}", "summary": True}))
    if allowed is not None:
        bad = [t for t in _bits(int(acc[_A_TLEAF])) if t not in allowed]
        if bad:
            counts["target_invariance"] += 1
            violations.setdefault("target_invariance", Violation("target_invariance", 0, None, {
                "text": via + f"commit to {bad}, not vertices of the polygon {sorted(allowed)} fixed at the start",
                "targets": bad, "polygon": sorted(allowed), "summary": True}))
    goal = _bits(int(acc[_A_PLEAF]))
    n = len(start)
    for o in range(m // n):
        pos = tuple(t for t in goal if t % (m // n) == o)
        if len(pos) < n:
            continue
        cost = matching_cost(start, pos, m)
        if cost != d_start:
            counts["reaches_optimum"] += 1
            violations.setdefault("reaches_optimum", Violation("reaches_optimum", 0, None, {
                "text": via + f"stop on the polygon {list(pos)}, which costs {cost} from the start, "
                        f"more than D* = {d_start}", "polygon": list(pos), "summary": True}))
    return complete and not flags & _F_INCOMPLETE


def _summary(start, m, group, targets: int, goals: int, violations, complete) -> tuple[int, int, int, int]:
    """(canonical bit set, targets, goal positions, flags) of an explored start, in canonical coordinates."""
    def image(mask, g: Transform):
        return sum(1 << x for x in {g.apply(t, m) for t in _bits(mask)})

    # the stored states are representatives under ``group``: the runs reach their images too
    for g in group:
        targets |= image(targets, g)
        goals |= image(goals, g)
    n = len(start)
    cm, sg, sh, _ = _k_canon_pos(_np.array(start, _np.int64), n, m, True, _np.empty(4 * n, _np.int64), _np.empty(n, _np.int64))
    to_canon = Transform(int(sg), int(sh))
    flags = sum(bit for bit, prop in _FLAG_PROPS if prop in violations) | (0 if complete else _F_INCOMPLETE)
    return int(cm), image(targets, to_canon), image(goals, to_canon), flags


def _find_fair_cycle(states, edges, self_loops, terminal, canon, sem, oracle, start, index):
    """A fair non-terminating cycle as a Violation, or None (see module docstring)."""
    n_nodes = len(states)
    indeg = [0] * n_nodes
    succ: list[list[int]] = [[] for _ in range(n_nodes)]
    for (a, b, _) in edges:
        if a != b:
            succ[a].append(b)
            indeg[b] += 1
    # Kahn: if every node drains, the graph (without self-loops) is acyclic.
    q = deque(i for i in range(n_nodes) if indeg[i] == 0)
    seen = 0
    while q:
        u = q.popleft()
        seen += 1
        for v in succ[u]:
            indeg[v] -= 1
            if indeg[v] == 0:
                q.append(v)
    if seen == n_nodes:
        return None
    import networkx as nx

    g = nx.DiGraph()
    g.add_nodes_from(range(n_nodes))
    g.add_edges_from((a, b) for (a, b, _) in edges if a != b)
    from scheduler_explorer.trace import lift_cycle

    for comp in sorted(nx.strongly_connected_components(g), key=min):
        if len(comp) < 2:
            continue
        walk = _covering_walk(g.subgraph(comp), min(comp))
        lifted = lift_cycle(states, walk, canon, sem, oracle, start, index)
        if lifted is not None and lifted["fair"]:
            return Violation("terminates", walk[0], None, {
                "text": f"a fair cycle of {lifted['cycle_steps']} steps through {len(comp)} states never reaches a regular n-gon",
                "cycle_states": len(comp)}, cycle=walk)
    return None


def _covering_walk(sub, entry) -> list[int]:
    """A closed walk from ``entry`` through every edge of a strongly connected graph.

    Greedy: take the smallest unused edge out of the current node; when none
    is left, go by a shortest path to the nearest node that has one.  The
    walk is lifted step by step (and possibly several times) to concrete
    states, so its length is what a fair-cycle check and its trace cost.
    """
    from collections import deque

    succ = {v: sorted(sub.successors(v)) for v in sub.nodes()}
    unused = {v: deque(ws) for v, ws in succ.items() if ws}
    left = sum(len(q) for q in unused.values())
    walk = [entry]
    cur = entry
    while left:
        q = unused.get(cur)
        if q:
            cur = q.popleft()
            left -= 1
            walk.append(cur)
            continue
        walk.extend(_bfs_path(succ, cur, lambda v: bool(unused.get(v)))[1:])
        cur = walk[-1]
    if cur != entry:
        walk.extend(_bfs_path(succ, cur, lambda v: v == entry)[1:])
    return walk


def _bfs_path(succ, src, goal) -> list[int]:
    """Shortest path (fewest edges, smallest nodes first) from ``src`` to the nearest node with ``goal``."""
    prev = {src: None}
    frontier = [src]
    while frontier:
        nxt = []
        for v in frontier:
            for w in succ[v]:
                if w in prev:
                    continue
                prev[w] = v
                if goal(w):
                    path = [w]
                    while prev[path[-1]] is not None:
                        path.append(prev[path[-1]])
                    return path[::-1]
                nxt.append(w)
        frontier = nxt
    raise AssertionError("graph is not strongly connected")
