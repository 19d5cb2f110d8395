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

from scheduler_explorer.domain import judge as J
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
    X, TG, DR, SH, FIELD = codec.X, codec.TG, codec.DR, codec.SH, codec.FIELD
    pack_codes, codes_of = codec.pack_codes, codec.codes
    tables = [codec.transform_table(g.sign, g.shift) for g in canon.group]
    expand = codec.expand
    choices_mask, dstar_mask = oracle.choices_mask, oracle.d_star_mask
    exact_choices, exact_dstar = oracle.exact_choices, oracle.exact_dstar
    goals = goal_masks(spec, n)
    max_states = settings.max_states if limit is None else min(limit, settings.max_states)
    unpack = codec.unpack
    judge_edge, NO_D = J.judge_edge, J.NO_D

    s0 = codec.pack(canon.canon(initial_state(start)))
    index = {s0: 0}
    states = [s0]
    parent = array("i", [-1])
    edges = array("i")
    push_edge = edges.extend
    loops: dict[int, int] = {}
    rec = V.Recorder(PROPERTY_NAMES)
    ctx = J.Context(spec, oracle, start, d_start, allowed, lambda k: unpack(states[k]))
    chk = J.checks(allowed, m, circle)
    silent = J.silent_kinds(chk)
    goal = dead = coll = 0
    terminal: set[int] = set()
    J.record_start(rec, polys)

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
                pos = tuple(X[c] for c in codes)
                J.record_state(rec, J.judge_goal(start, pos, m, circle, d_start), idx,
                               lambda p: J.goal_violation(idx, ctx))
                idx += 1
                continue
            ch = exact_choices.get(mask)
            if ch is None:
                ch = choices_mask(mask)
            if all(c is None for cs in ch for c in cs):
                dead += 1
                J.record_state(rec, J.judge_deadlock(), idx, lambda p: J.deadlock_violation(idx, ctx))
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
            i = tr[1]
            if kind == SELF:
                loops[idx] = loops.get(idx, 0) | (1 << i)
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
            push_edge((idx, j, i))
            if kind in silent:
                continue
            c = codes[i]
            if kind == MOVE:
                if tr[4] >= 0:
                    ev = (MOVE, i, X[c], tr[3], TG[c], DR[c], tr[4], 1, NO_D, NO_D)
                else:
                    after = exact_dstar.get(tr[5])
                    if after is None:
                        after = dstar_mask(tr[5])
                    ev = (MOVE, i, X[c], tr[3], TG[c], DR[c], -1, 1, dpos, after)
            elif kind == LOOK:
                ev = (LOOK, i, X[c], X[c], tr[3], DR[(tr[2] >> SH[i]) & FIELD], -1, 0, NO_D, NO_D)
            else:
                ev = (kind, i, X[c], X[c], TG[c], DR[c], -1, 0, NO_D, NO_D)  # a Stop
            bits = judge_edge(ev, chk)
            if bits:
                J.record_edge(rec, bits, idx, j, ev, ctx)
        else:
            idx += 1
            continue
        break  # the state bound was hit
    state_seq = PackedStates(codec, states)
    edge_seq = FlatEdges(edges)
    self_loops = ActorSets(loops)
    # Without a min_sum violation the graph is acyclic (``judge.may_cycle``), so the cycle search runs only
    # where it can find something.  A deadlock already decides terminates, and a cycle would come after it
    # in the order violations are reported, so it is not searched for.
    if (complete and not rec.seen("terminates") and J.may_cycle(J.bits_of(rec.first), sem.delta)
            and not acyclic(len(states), edges, compiled=False)):
        cyc = find_fair_cycle(state_seq, edges, canon, sem, oracle, compiled=False)
        if cyc is not None:
            rec.flag(cyc)
    return Exploration(settings, sem, start, polys, group, state_seq, parent, edge_seq, self_loops, rec.first,
                       rec.counts, complete, goal, dead, coll, oracle, canon)
