"""The compiled ASYNC loop: the Python side of ``kernel``.

It builds the kernel's arrays (the decision table of configuration classes, the
step rule's tables in ``kernel_codes``' encoding, the state store), runs the
kernel, fills in the classes it asks for from the oracle and grows the arrays it
outgrows, and turns the result into the same ``Exploration`` as the other loops
(tests/test_loops.py holds them equal).
"""

from __future__ import annotations

from array import array

import numpy as _np

from model.classes import class_of
from model.costs import matching_cost
from scheduler_explorer.loops import kernel as K
from scheduler_explorer.domain import violations as V
from scheduler_explorer.analysis.fairness import fair_cycle_in_components
from scheduler_explorer.domain.goals import goal_masks
from scheduler_explorer.analysis.graphs import scc_labels
from scheduler_explorer.codecs.kernel_codes import BitCodes
from scheduler_explorer.domain.oracle import CachedOracle
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops.results import ArrayActorSets, Exploration, FlatEdges, RowStates
from scheduler_explorer.domain.semantics import initial_state
from scheduler_explorer.loops.summaries import SummaryTable, apply_leaves, empty_arrays, make_summary


class ClassArrays:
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

    def _grow(self):
        cap = 2 * len(self.cdstar)
        for name in ("copt_cnt", "copt_t", "copt_d", "cdstar"):
            a = getattr(self, name)
            b = _np.zeros((cap,) + a.shape[1:], a.dtype)
            if name == "copt_t":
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
            self.ckeys, self.cvals = K.grown(self.ckeys, self.cvals)
        K.k_class_insert(self.ckeys, self.cvals, cmask, e)


def class_arrays(oracle, n: int) -> "ClassArrays":
    tbl = oracle.compiled.get(n)
    if tbl is None:
        tbl = oracle.compiled[n] = ClassArrays(n)
    return tbl


def fill_classes(oracle, tbl: "ClassArrays", masks) -> None:
    """Class entries for canonical bit sets: from the oracle's class caches, computed there if new."""
    for cm in dict.fromkeys(int(x) for x in masks):
        canon = CachedOracle.positions_of_mask(cm)
        got, dv, _ = oracle.class_facts(canon)  # off-grid Looks: the explorer finds them after the loop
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


class KernelRun:
    """The kernel's state store and counters for one exploration, from ``first`` (rows of sorted codes,
    distinct, each a start) until it is done; ``run`` fills in classes and grows the arrays as the
    kernel asks, and goes on from where it stopped (a joint graph adds its next root in between).
    ``run(full=True)``: states up to every isometry of the ring, each edge's actor field then also
    holding the isometry (``kernel.k_canon_full``) in its bits 8 and up (``joint``)."""

    def __init__(self, n, first, bits):
        cap = 256
        while cap < 2 * len(first):
            cap *= 2
        self.S = _np.zeros((cap, n), _np.int32)
        self.htab = _np.full((2 * cap, 3), -1, _np.int64)
        self.parent = _np.zeros(cap, _np.int32)
        self.term = _np.zeros(cap, _np.int8)
        self.loops = _np.zeros(cap, _np.int32)
        self.E = _np.zeros((1024, 3), _np.int32)
        self.goals = _np.zeros(16, _np.int64)
        self.ctr = _np.zeros(8, _np.int64)
        self.vcount = _np.zeros(5, _np.int64)
        self.vfirst = _np.full((5, 6), -1, _np.int64)
        self.need = _np.zeros(K.NEED_MAX, _np.int64)
        self.acc = _np.zeros(5, _np.int64)
        self.S[:len(first)] = first
        self.parent[:len(first)] = -1
        self.ctr[K.C_NS] = len(first)
        self.ctr[K.C_COMPLETE] = 1
        K.k_rehash(self.S, len(first), n, bits.CB, self.htab)

    def grow(self, n, bits):
        """Twice the room for states."""
        cap = 2 * len(self.S)
        for name in ("S", "parent", "term", "loops"):
            setattr(self, name, _grow_rows(getattr(self, name), cap))
        self.htab = None  # freed before its successor is made: it is the largest array
        self.htab = _np.full((2 * cap, 3), -1, _np.int64)
        K.k_rehash(self.S, int(self.ctr[K.C_NS]), n, bits.CB, self.htab)

    def truncate(self, ns, ne, n_goal, n, bits):
        """Back to its first ``ns`` states, ``ne`` edges and ``n_goal`` goals, all expanded (a joint graph
        drops a root that outgrew its budget; the states before it reach only each other)."""
        self.ctr[K.C_NS], self.ctr[K.C_NE], self.ctr[K.C_NGOAL], self.ctr[K.C_IDX] = ns, ne, n_goal, ns
        self.ctr[K.C_COMPLETE] = 1
        self.term[ns:] = 0
        self.loops[ns:] = 0
        self.htab[:] = -1
        K.k_rehash(self.S, ns, n, bits.CB, self.htab)

    def run(self, n, m, circle, bits, rules, garr, full, allowed_bits, has_allowed, goals_mask, max_states,
            oracle, tbl, sums, dstart):
        while True:
            status = K.k_explore(n, m, circle, bits.F, *rules, garr, full, allowed_bits, has_allowed, goals_mask,
                                 max_states, tbl.ckeys, tbl.cvals, tbl.copt_cnt, tbl.copt_t, tbl.copt_d, tbl.cdstar,
                                 *sums, dstart, self.S, self.htab, self.parent, self.term, self.loops, self.E,
                                 self.goals, self.ctr, self.vcount, self.vfirst, self.need, self.acc)
            if status == K.K_DONE:
                return
            if status == K.K_NEED_CLASS:
                fill_classes(oracle, tbl, self.need[:self.ctr[K.C_NEED]])
                continue
            # K_NEED_SPACE, or K_PAUSE (a KeyboardInterrupt can be raised here): grow what is short, go on
            if self.ctr[K.C_NS] + 3 * n + 1 > len(self.S):
                self.grow(n, bits)
            if self.ctr[K.C_NE] + 3 * n + 1 > len(self.E):
                self.E = _grow_rows(self.E, 2 * len(self.E))
            if self.ctr[K.C_NGOAL] + 1 > len(self.goals):
                self.goals = _grow_rows(self.goals, 2 * len(self.goals))


def explore_compiled(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                     summaries: SummaryTable | None = None) -> Exploration:
    """The compiled loop (see the module docstring).  With ``summaries`` (the circle only) it stops at
    the all-idle states of the starts summarised there and makes this start's summary."""
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    n = len(start)
    bits = BitCodes.get(m, circle, sem.delta)
    tbl = class_arrays(oracle, n)
    garr = _np.array([(g.sign, g.shift) for g in canon.group], _np.int64).reshape(-1, 2)
    goals_mask = _np.array(sorted(goal_masks(spec, n)), _np.int64)
    allowed_bits = sum(1 << t for t in allowed) if allowed is not None else 0
    sums = empty_arrays() if summaries is None else (summaries.keys, summaries.vals, summaries.T, summaries.P, summaries.F)
    run = KernelRun(n, [sorted(bits.code(r) for r in canon.canon(initial_state(start)))], bits)
    run.run(n, m, circle, bits, bits.rule_tables(sem.rigid), garr, False, allowed_bits, allowed is not None,
            goals_mask, settings.max_states, oracle, tbl, sums, d_start if summaries is not None else -1)
    S, parent, loops, E, goals = run.S, run.parent, run.loops, run.E, run.goals
    ctr, vcount, vfirst, acc = run.ctr, run.vcount, run.vfirst, run.acc
    ns, ne = int(ctr[K.C_NS]), int(ctr[K.C_NE])
    complete = bool(ctr[K.C_COMPLETE])
    states = RowStates(bits, S[:ns])
    parent_a, flat = _int_array(parent[:ns]), _int_array(E[:ne])
    self_loops = ArrayActorSets(loops[:ns])
    rec = V.Recorder(PROPERTY_NAMES)
    if len(polys) > 1:
        rec.flag(V.start_polygons(polys))
    vc = vcount.tolist()
    vf = vfirst.tolist()

    def _collision():
        src, dst, a, b, y = vf[K.P_COLL][:5]
        return V.collision(src, states[dst], a, b, y)

    def _min_sum():
        src, dst, before, after = vf[K.P_MIN][:4]
        return V.min_sum(src, states[dst], before, after, 1)

    def _off_polygon():
        src, dst, r, tg, o = vf[K.P_TI][:5]
        pos = tuple(x[0] for x in states[src])
        return V.off_polygon(src, states[dst], r, tg, allowed, oracle.choices(pos)[r][o][2])

    def _deadlock():
        src = vf[K.P_TERM][0]
        pos = tuple(x[0] for x in states[src])
        return V.deadlock(src, pos, oracle.d_star(pos), class_of(spec.config(pos)) if circle else None)

    rec.add("collision_free", vc[K.P_COLL], _collision)
    rec.add("min_sum", vc[K.P_MIN], _min_sum)
    rec.add("target_invariance", vc[K.P_TI], _off_polygon)
    rec.add("terminates", vc[K.P_TERM], _deadlock)
    n_goal = int(ctr[K.C_NGOAL])
    if circle:
        for gi in goals[:n_goal].tolist():
            pos = tuple(x[0] for x in states[gi])
            cost = matching_cost(start, pos, m)
            if cost != d_start:
                rec.add("reaches_optimum", 1, lambda: V.off_optimum(gi, pos, cost, d_start))
    leaves = int(acc[K.A_LEAVES])
    if leaves:
        complete = apply_leaves(acc, start, m, d_start, allowed, rec, complete)
    if complete and not rec.seen("terminates") and (vc[K.P_MIN] or sem.delta < 1):  # as in the compact loop
        cyc = fair_cycle_in_components(scc_labels(ns, E, ne), flat, states, canon, sem, oracle)
        if cyc is not None:
            rec.flag(cyc)
    summary = None
    if summaries is not None:
        goal_bits = 0
        for gi in goals[:n_goal].tolist():
            for x in states[gi]:
                goal_bits |= 1 << x[0]
        summary = make_summary(start, m, canon.group, int(acc[K.A_TLOCAL]) | int(acc[K.A_TLEAF]),
                               goal_bits | int(acc[K.A_PLEAF]), rec.first, complete)
    return Exploration(settings, sem, start, polys, group, states, parent_a, FlatEdges(flat), self_loops, rec.first,
                       rec.counts, complete, n_goal, int(ctr[K.C_DEAD]), int(ctr[K.C_COLL]), oracle, canon, summary, leaves)
