"""The generic loop: breadth-first over ``semantics.successors``, for every scheduler and reduction.

It is the reference the compact loops are tested against (tests/test_loops.py):
plain tuples, no packed codes, and the fair-cycle search runs whenever
``terminates`` is still open, without the compact loops' shortcut.
"""

from __future__ import annotations

from array import array
from collections import deque

from model.classes import class_of
from model.costs import matching_cost
from scheduler_explorer.domain import violations as V
from scheduler_explorer.analysis.fairness import find_fair_cycle
from scheduler_explorer.domain.goals import is_goal
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops.results import Exploration
from scheduler_explorer.domain.semantics import all_idle, initial_state, positions_of, successors


def explore_generic(start, settings, sem, oracle, polys, group, canon, d_start, allowed) -> Exploration:
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    c0 = canon.canon(initial_state(start))
    index = {c0: 0}
    states = [c0]
    parent = [-1]
    edges: list[tuple[int, int, int]] = []
    self_loops: dict[int, set] = {}
    rec = V.Recorder(PROPERTY_NAMES)
    goal = dead = coll = 0
    terminal = set()
    if len(polys) > 1:
        rec.flag(V.start_polygons(polys))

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
            if is_goal(spec, pos):
                goal += 1
                if circle and matching_cost(start, pos, m) != d_start:
                    rec.flag(V.off_optimum(idx, pos, matching_cost(start, pos, m), d_start))
                continue
            if not real:
                dead += 1
                rec.flag(V.deadlock(idx, pos, oracle.d_star(pos), class_of(spec.config(pos)) if circle else None))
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
                rec.flag(V.collision(idx, nxt, a, b, t.next[a][0] if sem.scheduler == "async" else None))
                continue
            if allowed is not None:
                for (r, tg, poly) in t.commits:
                    if tg not in allowed:
                        rec.flag(V.off_polygon(idx, nxt, r, tg, allowed, poly))
            if t.moved_ticks:
                after = oracle.d_star(positions_of(t.next))
                if dpos - after != t.moved_ticks:
                    rec.flag(V.min_sum(idx, nxt, dpos, after, t.moved_ticks))
    if complete and not rec.seen("terminates"):  # a deadlock decided it already
        flat = array("i", [x for e in edges for x in e])
        cyc = find_fair_cycle(states, flat, canon, sem, oracle)
        if cyc is not None:
            rec.flag(cyc)
    return Exploration(settings, sem, start, polys, group, states, parent, edges, self_loops, rec.first,
                       rec.counts, complete, goal, dead, coll, oracle, canon)
