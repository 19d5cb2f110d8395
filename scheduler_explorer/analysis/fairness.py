"""Fairness for ``terminates``: the search for a fair cycle that never reaches the goal.

Every robot is activated infinitely often and every phase is finite (the
paper's model), so a cycle is a counterexample only if every robot acts in it;
a null Look counts, since it can be inserted wherever that robot is idle with
nothing to do.  A strongly connected component of the reduced graph holds such
a cycle when the closed walk through all its edges, lifted to concrete robot
identities (``lifting.lift_cycle``), is fair: that walk contains every action
any cycle of the component can take.
"""

from __future__ import annotations

from scheduler_explorer.domain import violations as V
from scheduler_explorer.analysis.graphs import components_with_cycles, covering_walk, edge_rows, scc_labels
from scheduler_explorer.analysis.lifting import lift_cycle, null_lookers, successor_classes


def fair_cycle_in_components(label, flat, states, canon, sem, oracle, compiled: bool = True):
    """The first component (by smallest state) with a fair cycle, as a Violation; None if there is none.

    A short walk that lets every robot act is tried first (``_short_fair_walk``): what it finds is a
    fair cycle, checked by lifting like any other, and it makes a readable trace.  Where it finds none,
    the walk through every edge decides.
    """
    for comp, edges in components_with_cycles(label, flat):
        for walk in (_short_fair_walk(comp, edges, states, canon, sem, oracle), None):
            if walk is None:
                walk = covering_walk(comp, edges, compiled)
            lifted = lift_cycle(states, walk, canon, sem, oracle)
            if lifted["fair"]:
                return V.fair_cycle(walk, lifted["cycle_steps"], len(comp))
    return None


def _short_fair_walk(comp, edges, states, canon, sem, oracle) -> list[int] | None:
    """A closed walk from ``comp[0]`` along which every robot acts, built greedily, or None.

    From the current state, breadth first (successors ascending) to the nearest step that lets a robot
    act that has not acted yet, lifting each step to concrete robots as it goes; once every robot has
    acted, breadth first back to the entry.
    """
    succ: dict[int, list[int]] = {}
    for a, b in sorted(set(edges)):
        succ.setdefault(a, []).append(b)
    decoded: dict[int, tuple] = {}

    def state(v):  # the stored states decode on access: once each here
        got = decoded.get(v)
        if got is None:
            got = decoded[v] = states[v]
        return got

    entry = comp[0]
    n = len(states[entry])
    cur, c = entry, state(entry)
    acted = null_lookers(oracle, c)
    walk = [entry]
    while True:
        done = len(acted) == n
        if done and cur == entry and len(walk) > 1:
            return walk
        prev = {cur: None}  # breadth-first tree: node -> (parent, robot that acts on the edge)
        conc = {cur: c}  # the tree's concrete state at each node
        frontier, found = [cur], None
        while frontier and found is None:
            nxt = []
            for u in frontier:
                classes = successor_classes(sem, oracle, canon, conc[u])
                for v in succ.get(u, ()):
                    if done and v in prev and v != entry:
                        continue
                    tr = classes[state(v)]
                    robot = tr.steps[0].robot
                    if (v == entry) if done else (robot not in acted or null_lookers(oracle, tr.next) - acted):
                        found = (u, v, robot, tr.next)
                        break
                    if v not in prev:
                        prev[v], conc[v] = (u, robot), tr.next
                        nxt.append(v)
                if found is not None:
                    break
            frontier = nxt
        if found is None:
            return None
        u, v, robot, cv = found
        path = [v]
        acted.add(robot)
        acted |= null_lookers(oracle, cv)
        while prev[u] is not None:
            w, r = prev[u]
            path.append(u)
            acted.add(r)
            acted |= null_lookers(oracle, conc[u])
            u = w
        walk.extend(reversed(path))
        cur, c = v, cv
        if done:
            return walk


def find_fair_cycle(states, flat, canon, sem, oracle, compiled: bool = False):
    """``fair_cycle_in_components`` over the whole graph of ``flat`` edges."""
    E = edge_rows(flat)
    return fair_cycle_in_components(scc_labels(len(states), E, compiled=compiled), E, states, canon, sem, oracle, compiled)
