"""The compiled ASYNC loop: the Python side of ``kernel``.

It builds the kernel's arguments (``kernel_structs``: the decision table of
configuration classes, the step rule's tables in ``kernel_codes``' encoding, the
state store), runs the kernel (``drive``, for the joint graphs' store too), fills
in the classes it asks for from the oracle and grows the arrays it outgrows, and
turns the result into the same ``Exploration`` as the other loops, the kernel's
first violations made into records by the judge (tests/test_loops.py holds them
equal).
"""

from __future__ import annotations

from array import array

import numpy as _np

from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain import violations as V
from scheduler_explorer.analysis.fairness import fair_cycle_in_components
from scheduler_explorer.domain.goals import goal_masks
from scheduler_explorer.analysis.graphs import scc_labels
from scheduler_explorer.codecs.kernel_codes import BitCodes
from scheduler_explorer.domain.oracle import CachedOracle
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops import kernel_structs as KS
from scheduler_explorer.loops.kernel import k_explore
from scheduler_explorer.loops.kernel_hash import grown, k_class_insert
from scheduler_explorer.loops.kernel_stores import k_rehash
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
            self.ckeys, self.cvals = grown(self.ckeys, self.cvals)
        k_class_insert(self.ckeys, self.cvals, cmask, e)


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


def drive(store, grid: KS.Grid, rules: KS.Rules, tbl: ClassArrays, sums: KS.Summaries, start: KS.Start, oracle) -> None:
    """Run the kernel on ``store`` (a ``KernelRun`` or a joint graph's store: ``arrays()`` its named tuple,
    ``need`` and ``ctr``, ``make_room(n)``) until it is done: filling in the classes it asks for, growing what
    it outgrows, and going on from where it stopped."""
    while True:
        status = k_explore(store.arrays(), grid, rules, KS.classes_of(tbl), sums, start)
        if status == KS.K_DONE:
            return
        if status == KS.K_NEED_CLASS:
            fill_classes(oracle, tbl, store.need[:store.ctr[KS.C_NEED]])
            continue
        store.make_room(grid.n)  # K_NEED_SPACE, or K_PAUSE (a KeyboardInterrupt can be raised here)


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
    """The kernel's store of one start's graph (``kernel_structs.RunStore``), from ``first`` (rows of sorted
    codes, distinct, each a start) until it is done; ``drive`` runs the kernel on it."""

    def __init__(self, n, first, bits):
        cap = 256
        while cap < 2 * len(first):
            cap *= 2
        self.n, self.CB = n, bits.CB
        self.S = _np.zeros((cap, n), _np.int32)
        self.htab = _np.full((2 * cap, 3), -1, _np.int64)
        self.parent = _np.zeros(cap, _np.int32)
        self.term = _np.zeros(cap, _np.int8)
        self.loops = _np.zeros(cap, _np.int32)
        self.E = _np.zeros((1024, 3), _np.int32)
        self.goals = _np.zeros(16, _np.int64)
        self.ctr = KS.counters()
        self.vcount = KS.violation_counts()
        self.vfirst = KS.first_violations()
        self.need = KS.needs()
        self.acc = KS.accumulators()
        self.S[:len(first)] = first
        self.parent[:len(first)] = -1
        self.ctr[KS.C_NS] = len(first)
        k_rehash(self.S, len(first), n, bits.CB, self.htab)

    def arrays(self) -> KS.RunStore:
        return KS.RunStore(self.S, self.htab, self.parent, self.term, self.loops, self.E, self.goals, self.ctr,
                           self.vcount, self.vfirst, self.need, self.acc)

    def make_room(self, n):
        room = KS.successor_room(n)
        if self.ctr[KS.C_NS] + room > len(self.S):
            self._grow()
        if self.ctr[KS.C_NE] + room > len(self.E):
            self.E = _grow_rows(self.E, 2 * len(self.E))
        if self.ctr[KS.C_NGOAL] + 1 > len(self.goals):
            self.goals = _grow_rows(self.goals, 2 * len(self.goals))

    def _grow(self):
        """Twice the room for states."""
        cap = 2 * len(self.S)
        for name in ("S", "parent", "term", "loops"):
            setattr(self, name, _grow_rows(getattr(self, name), cap))
        self.htab = None  # freed before its successor is made: it is the largest array
        self.htab = _np.full((2 * cap, 3), -1, _np.int64)
        k_rehash(self.S, int(self.ctr[KS.C_NS]), self.n, self.CB, self.htab)


def explore_compiled(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                     summaries: SummaryTable | None = None) -> Exploration:
    """The compiled loop (see the module docstring).  With ``summaries`` (the circle only) it stops at
    the all-idle states of the starts summarised there and makes this start's summary."""
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    n = len(start)
    bits = BitCodes.get(m, circle, sem.delta)
    tbl = class_arrays(oracle, n)
    garr = [(g.sign, g.shift) for g in canon.group]
    kstart = KS.start_of(garr, J.checks(allowed, m, circle), sorted(goal_masks(spec, n)), settings.max_states)
    sums = KS.summaries_of(*(empty_arrays() if summaries is None else summaries.arrays()),
                           d_start if summaries is not None else -1)
    run = KernelRun(n, [sorted(bits.code(r) for r in canon.canon(initial_state(start)))], bits)
    drive(run, KS.grid_of(bits, n), KS.rules_of(bits, sem.rigid), tbl, sums, kstart, oracle)
    S, parent, loops, E, goals = run.S, run.parent, run.loops, run.E, run.goals
    ctr, acc = run.ctr, run.acc
    ns, ne = int(ctr[KS.C_NS]), int(ctr[KS.C_NE])
    complete = bool(ctr[KS.C_COMPLETE])
    states = RowStates(bits, S[:ns])
    parent_a, flat = _int_array(parent[:ns]), _int_array(E[:ne])
    self_loops = ArrayActorSets(loops[:ns])
    rec = V.Recorder(PROPERTY_NAMES)
    J.record_start(rec, polys)
    ctx = J.Context(spec, oracle, start, d_start, allowed, states.__getitem__)
    vc, vf = run.vcount.tolist(), run.vfirst.tolist()
    for k, p in enumerate(PROPERTY_NAMES):
        rec.add(p, vc[k], lambda k=k, p=p: J.from_row(p, vf[k], ctx))
    n_goal = int(ctr[KS.C_NGOAL])
    for gi in goals[:n_goal].tolist():
        pos = tuple(x[0] for x in states[gi])
        J.record_state(rec, J.judge_goal(start, pos, m, circle, d_start), gi, lambda p, gi=gi: J.goal_violation(gi, ctx))
    leaves = int(acc[KS.A_LEAVES])
    if leaves:
        complete = apply_leaves(acc, start, m, d_start, allowed, rec, complete)
    here = J.bits_of(p for k, p in enumerate(PROPERTY_NAMES) if vc[k])  # this graph's own, not the leaves'
    if complete and not rec.seen("terminates") and J.may_cycle(here, sem.delta):  # as in the compact loop
        cyc = fair_cycle_in_components(scc_labels(ns, E, ne), flat, states, canon, sem, oracle)
        if cyc is not None:
            rec.flag(cyc)
    summary = None
    if summaries is not None:
        goal_bits = 0
        for gi in goals[:n_goal].tolist():
            for x in states[gi]:
                goal_bits |= 1 << x[0]
        summary = make_summary(start, m, canon.group, int(acc[KS.A_TLOCAL]) | int(acc[KS.A_TLEAF]),
                               goal_bits | int(acc[KS.A_PLEAF]), rec.first, complete)
    return Exploration(settings, sem, start, polys, group, states, parent_a, FlatEdges(flat), self_loops, rec.first,
                       rec.counts, complete, n_goal, int(ctr[KS.C_DEAD]), int(ctr[KS.C_COLL]), oracle, canon, summary, leaves)
