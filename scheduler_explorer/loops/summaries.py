"""Summaries of explored starts.

A state in which every robot is idle is the start of its configuration: what
can happen from it is what can happen from that start, up to an isometry.  So
once a start B has been explored, a later exploration that reaches an all-idle
state of B's configuration need not go on from it, if it learns what B's runs
can do: reach a collision, a min_sum violation or a deadlock / fair cycle
(start-independent), commit to which targets and stop on which polygons (in
B's canonical coordinates; the later start checks them against its own fixed
polygon and D*).  Starts are explored in increasing D*, and only a start of
smaller D* than the current one is used, so every summary used is final; the
verdicts are the same as without summaries whenever both explorations are
complete (tests/test_summaries.py), but states, counts and first violations
are not, so a sweep with summaries keeps no traces.
"""

from __future__ import annotations

import functools

import numpy as np

from model.costs import matching_cost
from model.geometry import Transform
from scheduler_explorer.loops import kernel as K
from scheduler_explorer.domain import violations as V
_F_COLL, _F_MIN, _F_TERM, _F_INCOMPLETE = 1, 2, 4, 8
_FLAG_PROPS = ((_F_COLL, "collision_free"), (_F_MIN, "min_sum"), (_F_TERM, "terminates"))


class SummaryTable:
    """Summaries of explored starts by canonical bit set, as the compiled kernel reads them.

    A sweep owns one and passes it to each exploration (``explore_with(summaries=...)``);
    the decision cache knows nothing of it.
    """

    def __init__(self):
        self.keys = np.zeros(1 << 10, np.int64)
        self.vals = np.full(1 << 10, -1, np.int64)
        self.T = np.zeros(1 << 9, np.int64)  # targets committed, canonical coordinates
        self.P = np.zeros(1 << 9, np.int64)  # goal positions reached
        self.F = np.zeros(1 << 9, np.int64)  # _F_* flags
        self.count = 0

    def __len__(self) -> int:
        return self.count

    def add(self, summary: tuple[int, int, int, int]) -> None:
        cm, targets, goals, flags = summary
        e = K.k_class_lookup(self.keys, self.vals, cm)
        if e < 0:
            e = self.count
            if e >= len(self.T):
                self.T, self.P, self.F = (np.concatenate([a, np.zeros_like(a)]) for a in (self.T, self.P, self.F))
            self.count += 1
            if 2 * self.count > len(self.keys):
                self.keys, self.vals = K.grown(self.keys, self.vals)
            K.k_class_insert(self.keys, self.vals, cm, e)
        self.T[e], self.P[e], self.F[e] = targets, goals, flags

    def clear(self) -> None:
        self.keys[:] = 0
        self.vals[:] = -1
        self.count = 0


@functools.cache
def empty_arrays():
    """The kernel's summary arguments when no summaries are used (it never reads them then, so one
    set serves every exploration)."""
    t = SummaryTable()
    return t.keys, t.vals, t.T, t.P, t.F


def _bits(mask: int) -> list[int]:
    return [t for t in range(mask.bit_length()) if (mask >> t) & 1]


def apply_leaves(acc, start, m, d_start, allowed, rec, complete) -> bool:
    """The summarised starts' part of the verdicts; returns whether the exploration is still complete."""
    flags = int(acc[K.A_FLEAF])
    for bit, prop in _FLAG_PROPS:
        if flags & bit:
            rec.add(prop, 1, lambda: V.summarised(prop))
    if allowed is not None:
        bad = [t for t in _bits(int(acc[K.A_TLEAF])) if t not in allowed]
        if bad:
            rec.add("target_invariance", 1, lambda: V.summarised_targets(bad, allowed))
    goal = _bits(int(acc[K.A_PLEAF]))
    n = len(start)
    for o in range(m // n):
        pos = tuple(t for t in goal if t % (m // n) == o)
        if len(pos) < n:
            continue
        cost = matching_cost(start, pos, m)
        if cost != d_start:
            rec.add("reaches_optimum", 1, lambda: V.summarised_optimum(pos, cost, d_start))
    return complete and not flags & _F_INCOMPLETE


def make_summary(start, m, group, targets: int, goals: int, violations, complete) -> tuple[int, int, int, int]:
    """(canonical bit set, targets, goal positions, flags) of an explored start, in canonical coordinates."""
    def image(mask, g: Transform):
        return sum(1 << x for x in {g.apply(t, m) for t in _bits(mask)})

    # the stored states are representatives under ``group``: the runs reach their images too
    for g in group:
        targets |= image(targets, g)
        goals |= image(goals, g)
    n = len(start)
    cm, sg, sh, _ = K.k_canon_pos(np.array(start, np.int64), n, m, True, np.empty(4 * n, np.int64), np.empty(n, np.int64))
    to_canon = Transform(int(sg), int(sh))
    flags = sum(bit for bit, prop in _FLAG_PROPS if prop in violations) | (0 if complete else _F_INCOMPLETE)
    return int(cm), image(targets, to_canon), image(goals, to_canon), flags

