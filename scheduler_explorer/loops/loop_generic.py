"""The generic loop: breadth-first over ``semantics.successors``, for every scheduler and reduction.

It is the reference the compact loops are tested against (tests/test_loops.py):
plain tuples, no packed codes, and the fair-cycle search runs whenever
``terminates`` is still open, without the compact loops' shortcut.
"""

from __future__ import annotations

from array import array
from collections import deque

from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain import violations as V
from scheduler_explorer.analysis.fairness import find_fair_cycle
from scheduler_explorer.domain.goals import is_goal
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops.results import Exploration
from scheduler_explorer.domain.semantics import all_idle, initial_state, positions_of, successors


def explore_generic(start, settings, sem, oracle, polys, group, canon, d_start, allowed) -> Exploration:
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    sync = sem.scheduler != "async"
    c0 = canon.canon(initial_state(start))
    index = {c0: 0}
    states = [c0]
    parent = [-1]
    edges: list[tuple[int, int, int]] = []
    self_loops: dict[int, set] = {}
    rec = V.Recorder(PROPERTY_NAMES)
    ctx = J.Context(spec, oracle, start, d_start, allowed, states.__getitem__)
    chk = J.checks(allowed, m, circle)
    goal = dead = coll = 0
    terminal = set()
    J.record_start(rec, polys)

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
                J.record_state(rec, J.judge_goal(start, pos, m, circle, d_start), idx, lambda p: J.goal_violation(idx, ctx))
                continue
            if not real:
                dead += 1
                J.record_state(rec, J.judge_deadlock(), idx, lambda p: J.deadlock_violation(idx, ctx))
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
            moved = t.moved_ticks and t.collision is None
            after = oracle.d_star(positions_of(t.next)) if moved else J.NO_D
            for bits, ev in J.judge_events(J.transition_events(s, t, dpos if moved else J.NO_D, after, sync), chk):
                J.record_edge(rec, bits, idx, j, ev, ctx)
    if complete and not rec.seen("terminates"):  # a deadlock decided it already
        flat = array("i", [x for e in edges for x in e])
        cyc = find_fair_cycle(states, flat, canon, sem, oracle)
        if cyc is not None:
            rec.flag(cyc)
    return Exploration(settings, sem, start, polys, group, states, parent, edges, self_loops, rec.first,
                       rec.counts, complete, goal, dead, coll, oracle, canon)
