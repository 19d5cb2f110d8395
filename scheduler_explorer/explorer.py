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

from collections import deque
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
    Semantics, Step, all_idle, initial_state, positions_of, successors,
)

HOLDS, VIOLATED, UNKNOWN = "holds", "violated", "unknown"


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
    max_states: int = 2_000_000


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

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def n_transitions(self) -> int:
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


def explore_start(ticks: int, positions, settings: ExploreSettings, oracle=None) -> Exploration:
    spec = DomainSpec(settings.domain, ticks)
    sem = Semantics(spec, settings.scheduler, settings.rigid, settings.delta)
    if oracle is None:
        oracle = (CachedOracle if settings.cache else NaiveOracle)(settings.algorithm, spec)
    return explore_with(tuple(sorted(positions)), settings, sem, oracle)


def explore_with(start: tuple[int, ...], settings: ExploreSettings, sem: Semantics, oracle) -> Exploration:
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
    if complete:
        cyc = _find_fair_cycle(states, edges, self_loops, terminal, canon, sem, oracle, start, index)
        if cyc is not None:
            flag("terminates", cyc)
    return Exploration(settings, sem, start, polys, group, states, parent, edges, self_loops, violations,
                       counts, complete, goal, dead, coll, oracle, canon)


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
                "text": f"a fair cycle of {len(lifted['steps'])} steps through {len(comp)} states never reaches a regular n-gon",
                "cycle_states": len(comp)}, cycle=walk)
    return None


def _covering_walk(sub, entry) -> list[int]:
    """A closed walk from ``entry`` through every edge of a strongly connected graph."""
    import networkx as nx

    walk = [entry]
    cur = entry
    for (a, b) in sorted(sub.edges()):
        if cur != a:
            walk.extend(nx.shortest_path(sub, cur, a)[1:])
        walk.append(b)
        cur = b
    if cur != entry:
        walk.extend(nx.shortest_path(sub, cur, entry)[1:])
    return walk
