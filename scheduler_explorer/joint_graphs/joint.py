"""One state graph for many starts of a circle sweep, up to every isometry of the ring (a "joint graph").

A start explored alone may identify two states only by an isometry that fixes the start and its
fixed polygon (``reduction``), because target_invariance and reaches_optimum refer to them.  Four
of the properties need much less.  The step rule and the algorithm commute with every isometry g
of the ring (the decisions are one class entry mapped back by the configuration's own transform,
``kernel.k_world_options``; D* is a class fact), so the runs of a state g.u are the runs of u
moved by g, step for step, and:

* collision_free: a collision is reachable from u iff from g.u (two robots on one tick stay so);
* min_sum: a move of u lowers D* by other than one iff its image from g.u does (D* is invariant);
* terminates: a deadlock (all idle, nobody would move, not a regular n-gon) likewise;
* reaches_optimum: which regular n-gons the runs stop on.  An n-gon is its offset o = x mod m/n;
  if u's runs stop on offset o, g.u's stop on the offset of g(o).

So one graph whose states are classes under all 2m isometries serves every start: the kernel's
``full`` mode stores the representative of each successor (``kernel.k_canon_full``) and, on each
edge, the isometry g that mapped the successor onto it; it marks deadlocks and the moves that
break min_sum.  ``kernel.k_reach_back`` then computes, for every state, what its runs reach: the
bits collision / min_sum break / deadlock / a state left unexpanded, and the goal offsets in the
coordinates of its representative (the least fixpoint of reach(u) = own | g^-1 reach(g.u) over the
edges).  A start's representative is its canonical image h.s; mapped back by h^-1 the offsets are
the polygons the start's own runs stop on, and it breaks reaches_optimum iff one of them has a
matching cost against it other than its D*.

terminates also fails by a fair cycle that avoids the goal.  Without a min_sum break (and δ >= 1)
every move lowers D* by one, so no run has infinitely many moves, and the explorers search for a
fair cycle only otherwise (``loop_compact``, ``loop_compiled``); the joint graph does not search,
so terminates is decided here only by a deadlock (violated) or by neither a deadlock nor a min_sum
break (holds), and left unknown otherwise.  target_invariance refers to the start's own fixed
polygon and stays with the per-start explorations.

The graph has every state reachable from the starts, expanded by the same rule as ``k_explore``
alone (goals, collisions and deadlocks not expanded).  The starts go in one at a time, each
explored to the end before the next; a violation reached is real even where the bound cut the
graph, and a verdict holds only for a start none of whose reachable states was left unexpanded.
The starts share the states of their common runs, which makes the graph much smaller than their
graphs one by one (6 @ 24: 1,116,297 states for all 2,920 starts, against 26,212,123).
``tests/test_joint.py`` checks the verdicts against the plain explorer on every start of n <= 5
at the default ticks (and more), and against SPIN on a few small starts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as _np

from model.costs import matching_cost
from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.loops import kernel as K
from scheduler_explorer.domain.goals import goal_masks
from scheduler_explorer.codecs.kernel_codes import BitCodes
from scheduler_explorer.loops.loop_compiled import KernelRun, class_arrays
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.domain.semantics import initial_state
from scheduler_explorer.loops.settings import ExploreSettings, kernel_fits
from scheduler_explorer.loops.summaries import empty_arrays

JOINT_PROPERTIES = ("collision_free", "min_sum", "terminates", "reaches_optimum")


@dataclass(frozen=True)
class JointResult:
    """The joint graph of some starts: its size, and per start the verdicts of ``JOINT_PROPERTIES``."""

    states: int
    transitions: int
    complete: bool
    verdicts: dict  # start -> ((property, Verdict), ...) for JOINT_PROPERTIES
    polygons: dict  # start -> the goal polygons its runs stop on, in its own coordinates


def stops_anytime(settings: ExploreSettings) -> ExploreSettings:
    """The settings of a joint graph in which the adversary may also stop a robot that has Looked but
    not moved yet (δ = 0), for settings with δ = 1; other settings unchanged.

    Runs of the two have the same sequences of positions and idle robots, so collision_free, min_sum,
    reaches_optimum (the goal states reached, from which runs) and the deadlocks are the same, in
    fewer states (the ticks moved since the Look, 0 or 1 at δ = 1, are no longer told apart):

    * every run at δ = 1 is one at δ = 0 (the moved count, capped at δ, only restrains Stop);
    * a run at δ = 0 that stops a robot i before it moved becomes one at δ = 1 if i's Look is left
      out: i stays idle where it is from that Look to that Stop.  No other robot sees the
      difference (a Look sees positions, and i's is the same), i's own decisions after the Stop are
      the same, and so is every later state; in between, the states differ only in i being idle
      instead of committed and unmoved.  So both have the same positions at every step, the same
      moves (collisions, the D* before and after each), and the same states in which every robot is
      idle (goals and deadlocks: i is idle in both there).

    terminates is not the same (at δ = 0 a robot may Look and stop for ever), and ``_verdicts``
    leaves it unknown at δ = 0 unless a deadlock refutes it; target_invariance is not a joint
    property.  At δ >= 2 a robot stopped after 1 tick would stand where no run at δ puts it: unchanged.
    """
    return replace(settings, delta=0) if settings.delta == 1 else settings


def _canon_row(bits: BitCodes, start, n: int, m: int) -> tuple[tuple[int, ...], int]:
    """The start's state as stored in a joint graph, and the isometry onto it (``k_canon_full``'s)."""
    row = _np.array(sorted(bits.code(r) for r in initial_state(start)), _np.int64)
    tr = K.k_canon_full(row, n, m, bits.F, _np.empty(n, _np.int64), _np.empty(4 * n, _np.int64),
                        _np.empty(n, _np.int64), _np.empty(n, _np.int64), _np.empty(n, _np.int64))
    return tuple(int(c) for c in row), int(tr)


def reached_polygons(reach: int, tr: int, n: int, m: int) -> tuple[tuple[int, ...], ...]:
    """The goal polygons of a state's reach bits, mapped back by the isometry ``tr`` onto its stored form."""
    side = m // n
    sg, sh = (-1, tr - m) if tr >= m else (1, tr)
    offs = sorted({(sg * (o - sh)) % side for o in range(side) if (reach >> o) & 1})
    return tuple(tuple(o + k * side for k in range(n)) for o in offs)


def joint_inputs(ticks: int, starts, settings: ExploreSettings, oracle=None):
    """What a joint graph of the (sorted, non-empty) ``starts`` needs, for either store: (n, m, spec, oracle,
    bit codes, each start's stored row and isometry, the class arrays, the goal masks, the rule tables)."""
    n, m = len(starts[0]), ticks
    if (settings.domain != "circle" or settings.scheduler != "async" or not settings.cache
            or any(len(p) != n for p in starts) or not kernel_fits(n, m, True, settings.delta)):
        raise InputError("a joint graph needs circle starts of one n, the ASYNC scheduler, the class cache "
                         "and the compiled kernel's grid")
    spec = DomainSpec("circle", m)
    if oracle is None:
        oracle = CachedOracle(settings.algorithm, spec)
    for p in starts:
        spec.config(p)  # validates
    bits = BitCodes.get(m, True, settings.delta)
    rows = {p: _canon_row(bits, p, n, m) for p in starts}
    goals_mask = _np.array(sorted(goal_masks(spec, n)), _np.int64)
    return (n, m, spec, oracle, bits, rows, class_arrays(oracle, n), goals_mask, bits.rule_tables(settings.rigid))


def explore_joint(ticks: int, starts, settings: ExploreSettings, oracle=None, root_budget: int | None = None) -> JointResult:
    """The joint graph of ``starts`` (circle, ASYNC, the class cache; ``settings.max_states`` bounds the
    whole graph) and the verdicts of ``JOINT_PROPERTIES`` for each start.

    The roots are explored one after the other, in the order given.  ``root_budget``: a root whose
    new states outgrow it is dropped again, its states and edges removed, and left
    unknown, so that one huge root does not use up the bound of the ones after it; the states it
    had made count against ``settings.max_states`` all the same, which so bounds the work."""
    starts = [tuple(sorted(p)) for p in starts]
    if not starts:
        return JointResult(0, 0, True, {}, {})
    n, m, spec, oracle, bits, rows, tbl, goals_mask, rules = joint_inputs(ticks, starts, settings, oracle)
    run = None
    index: dict[tuple[int, ...], int] = {}  # root row -> its state
    dropped = n_dropped = 0  # states of the roots dropped again, and how many roots
    for p in starts:  # one root at a time, in the given order: so the bound cuts the last ones only
        row = rows[p][0]
        if run is None:
            run = KernelRun(n, [row], bits)
            index[row] = 0
            before = (0, 0, 0)
        elif row not in index:
            before = (int(run.ctr[K.C_NS]), int(run.ctr[K.C_NE]), int(run.ctr[K.C_NGOAL]))
            if before[0] + dropped >= settings.max_states:
                run.ctr[K.C_COMPLETE] = 0
                break
            if run.ctr[K.C_NS] + 1 > len(run.S):
                run.grow(n, bits)
            j, _ = K.k_find_or_add(run.S, run.htab, _np.array(row, _np.int64), n, bits.CB, run.ctr, run.parent, -1,
                                   settings.max_states)
            index[row] = int(j)
        else:
            continue
        left = settings.max_states - dropped  # states stored and states dropped again count alike
        bound = left if root_budget is None else min(left, before[0] + root_budget)
        run.run(n, m, True, bits, rules, _np.zeros((0, 2), _np.int64), True, 0, False,
                goals_mask, bound, oracle, tbl, empty_arrays(), -1)
        if not run.ctr[K.C_COMPLETE]:
            if root_budget is None:
                break
            dropped += int(run.ctr[K.C_NS]) - before[0]
            run.truncate(*before, n, bits)  # this root stays unknown; the next ones may fit
            del index[row]
            n_dropped += 1
    complete = bool(run.ctr[K.C_COMPLETE]) and not n_dropped
    ns, ne, n_goal = int(run.ctr[K.C_NS]), int(run.ctr[K.C_NE]), int(run.ctr[K.C_NGOAL])
    expanded = ns if run.ctr[K.C_COMPLETE] else int(run.ctr[K.C_IDX])
    run.htab = run.parent = None  # not needed any more: room for the reversed edges
    side = m // n if m % n == 0 else 1  # no regular n-gon on the grid: then there are no goal states
    reach = K.k_reach_back(ns, run.E, ne, run.term, run.goals, n_goal, run.S, int(bits.F[0]), side, m, expanded)
    transitions = ne + int(_np.count_nonzero(run.loops[:ns]))
    verdicts, polygons = {}, {}
    for p in starts:
        row, tr = rows[p]
        k = index.get(row)
        r = int(reach[k]) if k is not None else 1 << K.B_OPEN  # a root the bound left out
        polys = reached_polygons(r, tr, n, m) if m % n == 0 else ()
        d = oracle.d_star(p)
        verdicts[p] = _verdicts(r, any(matching_cost(p, q, m) != d for q in polys), settings.delta)
        polygons[p] = polys
    return JointResult(ns, transitions, complete, verdicts, polygons)


def _verdicts(r: int, off_optimum: bool, delta: int) -> tuple:
    """The verdicts of ``JOINT_PROPERTIES`` from a root's reach bits: a violation reached is one; a
    property holds if none is reached and nothing reachable was left unexpanded."""
    def bit(b):
        return bool((r >> b) & 1)

    open_ = Verdict.UNKNOWN if bit(K.B_OPEN) else Verdict.HOLDS
    # terminates: a deadlock breaks it; without a min_sum break (and δ >= 1) every move lowers D* by
    # one, so no run has infinitely many moves and no fair cycle needs to be searched for (the
    # explorers search for one only otherwise); with a min_sum break it needs that search: unknown here
    term = Verdict.REFUTED if bit(K.B_DEAD) else (open_ if not bit(K.B_MIN) and delta >= 1 else Verdict.UNKNOWN)
    return (("collision_free", Verdict.REFUTED if bit(K.B_COLL) else open_),
            ("min_sum", Verdict.REFUTED if bit(K.B_MIN) else open_),
            ("terminates", term),
            ("reaches_optimum", Verdict.REFUTED if off_optimum else open_))
