"""The compact ASYNC loop, in pure Python on packed states.

Same states in the same order, same edges, same verdicts and first violations
as the generic loop (``loop_generic``): successors come from
``AsyncCodec.expand`` (the step rule's order and outcomes, ``async_rule``),
decisions and D* from the oracle's exact-position caches.  States are stored as
ints (see ``semantics``), edges in a flat int array, null Looks as bit masks.
It needs no numba, so small sweeps never load the compiled kernel.
"""

from __future__ import annotations

from array import array

from model.classes import class_of
from model.costs import matching_cost
from scheduler_explorer.domain import violations as V
from scheduler_explorer.analysis.fairness import find_fair_cycle
from scheduler_explorer.domain.goals import goal_masks
from scheduler_explorer.analysis.graphs import acyclic
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops.results import ActorSets, Exploration, FlatEdges, PackedStates
from scheduler_explorer.domain.semantics import LOOK, MOVE, SELF, AsyncCodec, initial_state


def explore_compact(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                    limit=None) -> Exploration:
    """ASYNC with the fast reduction, on packed states (see the module docstring).

    ``limit`` stops it after that many states, as an incomplete run.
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
    goals = goal_masks(spec, n)
    max_states = settings.max_states if limit is None else min(limit, settings.max_states)
    unpack = codec.unpack

    s0 = codec.pack(canon.canon(initial_state(start)))
    index = {s0: 0}
    states = [s0]
    parent = array("i", [-1])
    edges = array("i")
    push_edge = edges.extend
    loops: dict[int, int] = {}
    rec = V.Recorder(PROPERTY_NAMES)
    violations, counts = rec.first, rec.counts  # the hot loop below updates them in place
    goal = dead = coll = 0
    terminal: set[int] = set()

    if len(polys) > 1:
        rec.flag(V.start_polygons(polys))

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
            if mask in goals:
                goal += 1
                if circle:
                    pos = tuple(r[0] for r in unpack(s))
                    cost = matching_cost(start, pos, m)
                    if cost != d_start:
                        rec.add("reaches_optimum", 1, lambda: V.off_optimum(idx, pos, cost, d_start))
                idx += 1
                continue
            ch = exact_choices.get(mask)
            if ch is None:
                ch = choices_mask(mask)
            if all(c is None for cs in ch for c in cs):
                dead += 1
                pos = tuple(r[0] for r in unpack(s))
                rec.add("terminates", 1, lambda: V.deadlock(idx, pos, oracle.d_star(pos),
                                                            class_of(spec.config(pos)) if circle else None))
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
                        violations["collision_free"] = V.collision(idx, unpack(nxt), tr[1], tr[4], tr[3])
                    continue
                after = exact_dstar.get(tr[5])
                if after is None:
                    after = dstar_mask(tr[5])
                if dpos - after != 1:
                    counts["min_sum"] += 1
                    if "min_sum" not in violations:
                        violations["min_sum"] = V.min_sum(idx, unpack(nxt), dpos, after, 1)
            elif kind == LOOK and allowed is not None and tr[3] not in allowed:
                counts["target_invariance"] += 1
                if "target_invariance" not in violations:
                    violations["target_invariance"] = V.off_polygon(idx, unpack(nxt), tr[1], tr[3], allowed, tr[4])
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
            and not acyclic(len(states), edges, compiled=False)):
        cyc = find_fair_cycle(state_seq, edges, canon, sem, oracle, compiled=False)
        if cyc is not None:
            rec.flag(cyc)
    return Exploration(settings, sem, start, polys, group, state_seq, parent, edge_seq, self_loops, violations,
                       counts, complete, goal, dead, coll, oracle, canon)

