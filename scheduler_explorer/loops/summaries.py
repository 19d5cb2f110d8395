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
from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain import violations as V
from scheduler_explorer.loops import kernel_structs as KS
from scheduler_explorer.loops.kernel_canon import k_canon_pos
from scheduler_explorer.loops.kernel_hash import grown, k_class_insert, k_class_lookup

# a summary's flags: the bits of the properties the run alone decides (``judge.RUN_BITS``) that some run
# of the start violates, and whether its exploration stopped at the state bound
F_INCOMPLETE = 1 << 40
assert not J.RUN_BITS & F_INCOMPLETE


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
        self.F = np.zeros(1 << 9, np.int64)  # flags: judge.BIT of the properties violated, F_INCOMPLETE
        self.count = 0

    def __len__(self) -> int:
        return self.count

    def add(self, summary: tuple[int, int, int, int]) -> None:
        cm, targets, goals, flags = summary
        e = k_class_lookup(self.keys, self.vals, cm)
        if e < 0:
            e = self.count
            if e >= len(self.T):
                self.T, self.P, self.F = (np.concatenate([a, np.zeros_like(a)]) for a in (self.T, self.P, self.F))
            self.count += 1
            if 2 * self.count > len(self.keys):
                self.keys, self.vals = grown(self.keys, self.vals)
            k_class_insert(self.keys, self.vals, cm, e)
        self.T[e], self.P[e], self.F[e] = targets, goals, flags

    def arrays(self) -> tuple:
        """The arrays the kernel reads (``kernel_structs.Summaries`` but for the start's D*)."""
        return self.keys, self.vals, self.T, self.P, self.F

    def clear(self) -> None:
        self.keys[:] = 0
        self.vals[:] = -1
        self.count = 0


@functools.cache
def empty_arrays():
    """The kernel's summary arguments when no summaries are used (it never reads them then, so one
    set serves every exploration)."""
    return SummaryTable().arrays()


def _bits(mask: int) -> list[int]:
    return [t for t in range(mask.bit_length()) if (mask >> t) & 1]


def apply_leaves(acc, start, m, d_start, allowed, rec, complete) -> bool:
    """The summarised starts' part of the verdicts, each decided by the judge; returns whether the exploration
    is still complete."""
    flags = int(acc[KS.A_FLEAF])
    for prop in J.names(flags & J.RUN_BITS):
        rec.add(prop, 1, lambda prop=prop: V.summarised(prop))
    chk = J.checks(allowed, m, True)
    bad = [t for t in _bits(int(acc[KS.A_TLEAF])) if J.judge_edge(J.look_event(-1, J.NO_TICK, t, 0), chk)]
    if bad:
        rec.add("target_invariance", 1, lambda: V.summarised_targets(bad, allowed))
    goal = _bits(int(acc[KS.A_PLEAF]))
    n = len(start)
    for o in range(m // n):
        pos = tuple(t for t in goal if t % (m // n) == o)
        if len(pos) == n and J.judge_goal(start, pos, m, True, d_start):
            rec.add("reaches_optimum", 1, lambda pos=pos: V.summarised_optimum(pos, matching_cost(start, pos, m), d_start))
    return complete and not flags & F_INCOMPLETE


def make_summary(start, m, group, targets: int, goals: int, violations, complete) -> tuple[int, int, int, int]:
    """(canonical bit set, targets, goal positions, flags) of an explored start, in canonical coordinates."""
    def image(mask, g: Transform):
        return sum(1 << x for x in {g.apply(t, m) for t in _bits(mask)})

    # the stored states are representatives under ``group``: the runs reach their images too
    for g in group:
        targets |= image(targets, g)
        goals |= image(goals, g)
    n = len(start)
    cm, sg, sh, _ = k_canon_pos(np.array(start, np.int64), n, m, True, np.empty(4 * n, np.int64), np.empty(n, np.int64))
    to_canon = Transform(int(sg), int(sh))
    flags = (J.bits_of(violations) & J.RUN_BITS) | (0 if complete else F_INCOMPLETE)
    return int(cm), image(targets, to_canon), image(goals, to_canon), flags

