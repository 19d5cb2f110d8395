"""The compiled ASYNC kernel: the compact loop in machine code (numba), for one start and for joint graphs.

States are rows of robot codes (``kernel_codes.BitCodes``) in a store, and decisions come from the
decision table of configuration classes (canonical bit set -> every robot's decisions and D*,
``loop_compiled.ClassArrays``), mapped back to the configuration by the same canonical form and
transform as ``CachedOracle`` (``kernel_canon``).  A robot's Move and Stop are read from the tables that
``async_rule.robot_tables`` derives from the step rule.  Neither the algorithm nor D* is computed here:
whatever filled the decision table, the kernel runs it.

``k_explore`` is the one expansion of both stores (``kernel_stores``: one start's graph, a joint graph;
numba compiles it once for each): it makes a state's successors in ``async_rule``'s order, says what
happened on each edge as an event, which ``judge.judge_edge`` (compiled from the same source as the
Python loops run) turns into the properties it violates, and hands the lot to the store (``st_put``),
which keeps states, edges and violations its own way.  When the kernel needs a class it has not got, it
stops before touching the state, lists the missing classes (scanning ahead through the queue), and
Python fills them in and resumes (``loop_compiled.drive``).  The same happens when the arrays are full.
Its arguments are the named tuples of ``kernel_structs``.  Without numba the same functions run as plain
Python (slowly), and ``settings.choose_loop`` picks the compact Python loop instead.

What a call costs here is the reference counts of the arrays it is given (numba increments and
decrements each, atomically, unless LLVM inlines the callee): they took 35% of the old kernel's time
(perf, 6 @ 24), and a first version of this one, whose per-state ``k_expand`` and per-edge store
operations took named tuples of arrays, spent 44% in them and ran 2.5 to 3 times slower.  Hence the
expansion is the body of the loop, a state's successors go to the store in one call, and the stores
write their hash probes out.  numba's ``inline='always'`` (its own inlining) did not help (21.1 s
against 20.2 s on a start of 1,210,162 states, both versions slow) and gave wrong graphs twice (see
``jit.njit``), so nothing is inlined by numba.
"""

from __future__ import annotations

import numpy as _np

from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain.async_rule import LOOK, MOVE, SELF, STOP
from scheduler_explorer.domain.judge import EV_ACTOR, EV_KIND, EV_SIZE
from scheduler_explorer.loops.jit import njit
from scheduler_explorer.loops.kernel_canon import (  # noqa: F401  (k_canon and k_canon_full: the kernel's API)
    k_canon, k_canon_full, k_canon_pos, k_is_goal, k_mask_back, k_sort_row, k_world_options,
)
from scheduler_explorer.loops.kernel_hash import k_class_lookup, k_mix  # noqa: F401  (k_mix: see test_compile_notice)
from scheduler_explorer.loops.kernel_stores import st_goal, st_put, st_read, st_state
from scheduler_explorer.loops.kernel_structs import (
    A_FLEAF, A_LEAVES, A_PLEAF, A_TLEAF, A_TLOCAL, C_DEAD, C_IDX, C_NEED, C_NS, K_DONE, K_GO, K_NEED_CLASS,
    K_PAUSE, PAUSE_STATES,
)

NO_D = J.NO_D
judge_edge = njit(J.judge_edge)  # the judge, compiled: the same function the Python loops call
judge_deadlock = njit(J.judge_deadlock)


@njit
def k_need(need, ctr, cmask):
    c = ctr[C_NEED]
    for q in range(c):
        if need[q] == cmask:
            return
    if c < need.shape[0]:
        need[c] = cmask
        ctr[C_NEED] = c + 1


@njit
def k_lookups(codes, g, move_to, ckeys, cvals, pos, gr, canon, ment, need, ctr):
    """Class entries a state needs: ``ment[q]`` after robot q's move (-1: none needed).

    Missing classes go to ``need``; returns False if any is missing.
    """
    n, SX, ST, TM = g.n, g.SX, g.ST, g.TM
    mask = 0
    for q in range(n):
        mask |= 1 << (codes[q] >> SX)
    ok = True
    for q in range(n):
        ment[q] = -1
        c = codes[q]
        if (c >> ST) & TM == 0:
            continue
        y = move_to[c]
        if mask & (1 << y):
            continue  # a collision: no D* needed
        for r in range(n):
            pos[r] = codes[r] >> SX
        pos[q] = y
        k_sort_row(pos, n)
        cm, sg, sh, an = k_canon_pos(pos, n, g.m, g.circle, gr, canon)
        e = k_class_lookup(ckeys, cvals, cm)
        ment[q] = e
        if e < 0:
            k_need(need, ctr, cm)
            ok = False
    return ok


@njit
def k_look_ahead(store, g, move_to, ckeys, cvals, goals, idx, row, pos, gr, canon, ment):
    """The classes the states queued after ``idx`` need too, asked for in one go."""
    ctr, need = store.ctr, store.need
    look = idx + 1
    while look < ctr[C_NS] and ctr[C_NEED] < need.shape[0] // 2 and look < idx + 4096:
        if not st_read(store, g, look, row):
            amask = 0
            for q in range(g.n):
                amask |= 1 << (row[q] >> g.SX)
            if not k_is_goal(row, g, goals):
                cm2 = k_canon(amask, g.n, g.m, g.circle, pos, gr, canon)[0]
                if k_class_lookup(ckeys, cvals, cm2) < 0:
                    k_need(need, ctr, cm2)
                k_lookups(row, g, move_to, ckeys, cvals, pos, gr, canon, ment, need, ctr)
        look += 1


@njit
def k_event(kind, actor, x, y, target, direction, hit, ticks, before, after):
    """An event (``judge.EV_*``) of int64s: every event of the kernel has one type."""
    return (kind, actor, x, y, target, direction, hit, ticks, before, after)


@njit
def k_explore(store, g, rules, classes, sums, start):
    """Expand the states of ``store`` from ``ctr[C_IDX]`` on, until every state is expanded (``K_DONE``),
    the state bound is hit (``K_DONE``, ``C_COMPLETE`` cleared), or Python is needed (``K_NEED_CLASS``,
    ``K_NEED_SPACE``, ``K_PAUSE``); ``ctr[C_IDX]`` is then where to resume.

    The one expansion of both stores: a state's successors are made here, in ``async_rule``'s order,
    each with its event and the bits the judge gives it, and then stored by the store (``st_put``).
    Nothing of a state is touched before it can be expanded to the end, so a state handed back to
    Python is expanded again from its beginning.
    """
    n, m, circle, SX, ST, SD, TM = g.n, g.m, g.circle, g.SX, g.ST, g.SD, g.TM
    look, after_move, move_to, wraps, after_stop = rules.look, rules.after_move, rules.move_to, rules.wraps, rules.after_stop
    ckeys, cvals, cdstar = classes.keys, classes.vals, classes.dstar
    ccount, ctargets, cdirections = classes.count, classes.targets, classes.directions
    goals, chk, group, max_states, dstart = start.goals, start.checks, start.group, start.max_states, sums.dstart
    ctr, need, acc = store.ctr, store.need, store.acc
    # scratch: the state's positions and canonical form (kept while it is expanded), the same for a
    # configuration after a move (``l``), its codes, a successor, images, the class entries after each
    # move, the robots' decisions; the successors made (rows of codes), their events, the judge's bits
    pos, gr, canon = _np.empty(n, _np.int64), _np.empty(4 * n, _np.int64), _np.empty(n, _np.int64)
    posl, grl, canonl = _np.empty(n, _np.int64), _np.empty(4 * n, _np.int64), _np.empty(n, _np.int64)
    codes, row, img, best, ment = (_np.empty(n, _np.int64), _np.empty(n, _np.int64), _np.empty(n, _np.int64),
                                   _np.empty(n, _np.int64), _np.empty(n, _np.int64))
    wcnt, wt, wd = _np.zeros(n, _np.int64), _np.empty((n, 2), _np.int64), _np.empty((n, 2), _np.int64)
    most = 2 * n  # successors of a state: two a robot (two Looks, or a Move and a Stop)
    succ, evs, bits = _np.empty((most, n), _np.int64), _np.empty((most, EV_SIZE), _np.int64), _np.zeros(most, _np.int64)
    idx = ctr[C_IDX]
    resume = idx
    while idx < ctr[C_NS]:
        if idx - resume >= PAUSE_STATES:
            ctr[C_IDX] = idx
            return K_PAUSE
        if st_read(store, g, idx, codes):  # a collision state: not expanded
            idx += 1
            continue
        mask = 0
        n_idle = 0
        for q in range(n):
            c = codes[q]
            mask |= 1 << (c >> SX)
            if (c >> ST) & TM == 0:
                n_idle += 1
        if n_idle == n and k_is_goal(codes, g, goals):
            status = st_goal(store, g, idx, codes)
            if status != K_GO:
                ctr[C_IDX] = idx
                return status
            idx += 1
            continue
        # Everything this state needs, before it is touched.
        ctr[C_NEED] = 0
        for q in range(n):
            pos[q] = codes[q] >> SX
        cm, sg, sh, an = k_canon_pos(pos, n, m, circle, gr, canon)
        e = k_class_lookup(ckeys, cvals, cm)
        if e < 0:
            k_need(need, ctr, cm)
        ok = k_lookups(codes, g, move_to, ckeys, cvals, posl, grl, canonl, ment, need, ctr)
        if e < 0 or not ok:
            k_look_ahead(store, g, move_to, ckeys, cvals, goals, idx, row, pos, gr, canon, img)
            ctr[C_IDX] = idx
            return K_NEED_CLASS
        if dstart >= 0 and n_idle == n and idx != 0:
            se = k_class_lookup(sums.keys, sums.vals, cm)
            if se >= 0 and cdstar[e] < dstart:
                # the configuration of a start explored before, of smaller D*: take over its summary
                acc[A_TLEAF] |= k_mask_back(sums.targets[se], sg, sh, m, circle)
                acc[A_PLEAF] |= k_mask_back(sums.polygons[se], sg, sh, m, circle)
                acc[A_FLEAF] |= sums.flags[se]
                acc[A_LEAVES] += 1
                idx += 1
                continue
        dpos = NO_D
        if n_idle:
            k_world_options(e, sg, sh, an, g, ccount, ctargets, cdirections, wcnt, wt, wd)
        if n_idle == n:
            moving = False
            for j in range(n):
                for o in range(wcnt[j]):
                    if wt[j, o] >= 0:
                        moving = True
            if not moving:
                ctr[C_DEAD] += 1
                st_state(store, idx, judge_deadlock())
                idx += 1
                continue
        else:
            dpos = cdstar[e]
        k = 0  # the successors, in ``async_rule``'s order
        for i in range(n):
            c = codes[i]
            x = c >> SX
            if (c >> ST) & TM == 0:  # idle: Look
                for o in range(wcnt[i]):
                    t = wt[i, o]
                    if t < 0:  # a null Look: a self-loop, no successor
                        evs[k, EV_KIND] = SELF
                        evs[k, EV_ACTOR] = i
                        k += 1
                        continue
                    d = wd[i, o]
                    for q in range(n):
                        succ[k, q] = codes[q]
                    succ[k, i] = c + look[t, (d + 1) >> 1]
                    acc[A_TLOCAL] |= 1 << t
                    ev = k_event(LOOK, i, x, x, t, d, -1, 0, NO_D, NO_D)
                    for f in range(EV_SIZE):
                        evs[k, f] = ev[f]
                    bits[k] = judge_edge(ev, chk)
                    k += 1
                continue
            tg = ((c >> ST) & TM) - 1
            dr = ((c >> SD) & 3) - 1
            y = move_to[c]
            for q in range(n):
                succ[k, q] = codes[q]
            succ[k, i] = after_move[c]
            hit = -1
            if mask & (1 << y):
                for q in range(n):
                    if q != i and codes[q] >> SX == y:
                        hit = q
                        break
                k_sort_row(succ[k], n)
                ev = k_event(MOVE, i, x, y, tg, dr, hit, 1, NO_D, NO_D)
            else:
                if wraps[c]:
                    k_sort_row(succ[k], n)
                ev = k_event(MOVE, i, x, y, tg, dr, -1, 1, dpos, cdstar[ment[i]])
            for f in range(EV_SIZE):
                evs[k, f] = ev[f]
            bits[k] = judge_edge(ev, chk)
            k += 1
            sc = after_stop[c]
            if sc >= 0:
                for q in range(n):
                    succ[k, q] = codes[q]
                succ[k, i] = sc
                ev = k_event(STOP, i, x, x, tg, dr, -1, 0, NO_D, NO_D)
                for f in range(EV_SIZE):
                    evs[k, f] = ev[f]
                bits[k] = judge_edge(ev, chk)
                k += 1
        status = st_put(store, g, group, max_states, idx, k, succ, evs, bits, row, img, best, pos, gr, posl, grl,
                        canonl, sg, sh, an)
        if status != K_GO:
            ctr[C_IDX] = idx
            return status
        idx += 1
    ctr[C_IDX] = idx
    return K_DONE
