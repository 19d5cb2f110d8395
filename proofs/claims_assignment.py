"""Z3 queries of Results r-02 and r-2: assignments of the robots to the vertices of an n-gon, over every
rotation of the n-gon and every bijection, against D* (``proofs.query`` for what a query is).

The comment below argues why r-2:value's cases (the ``_line_cases``) are its whole negation, and why r-02's
query may be followed by them; ``proofs.registry``'s scopes of r-02 and r-2:value point here.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations, permutations

import z3

import proofs.recheck as rc
from proofs.encoding import AssignmentStart, num, start, value
from proofs.query import Query, absolute, encodes, joint, positions


# --- Results r-02, r-2: assignments over all rotations and all bijections ----------
#
# Normalisation (encoding.AssignmentStart): the polygon is {s/n} and robot 0
# goes to vertex 0; the robots' positions are free.  The other n-1 targets
# are a Python permutation, one query per permutation ((n-1)! cases); the
# negation is their disjunction (mirror images identified, see _perms).
#
# r-2:value (and r-02:exists, the same query) needs none of these cases.  Its
# negation "some rotation and bijection cost < D*" is equivalent to the
# disjunction of the _line_cases below, by three elementary steps:
#
# 1. Rotation.  For a fixed bijection the cost f(theta) = sum_j d_arc(theta +
#    s_j/n - x_j) is continuous, 1-periodic and piecewise linear; its slope
#    rises by 2 where a robot sits on its vertex and falls by 2 where one is
#    antipodal to it, and changes nowhere else.  At a minimum the slope cannot
#    fall, so following the minimal level to where the slope first changes
#    (anywhere, if f is constant) reaches a minimum with some robot on its
#    vertex.  Relabelled and rotated (D* is invariant): robot 0 at 0, the
#    polygon {s/n}, and some bijection (not necessarily fixing robot 0) costs
#    < D*.
# 2. The line.  Take an optimal bijection for these positions and give each
#    robot its target unwrapped to within 1/2 of it (x_j in [0, 1), so the
#    target is s/n + w, w in {-1, 0, 1}: w = -1 needs 2s >= n, w = 1 needs
#    2s < n).  On the line the order-keeping matching of the sorted robots to
#    the sorted unwrapped targets costs no more (the uncrossing argument of
#    Result r-1), and its circle cost is at most its line cost.
# 3. No robot is carried past 0 counter-clockwise while another is carried
#    past it clockwise: their paths would overlap near 0 in opposite
#    directions, and exchanging their vertices would make the optimum cheaper.
#
# So the negation holds iff for some set W of vertices carried once around
# (all with w = -1 or all with w = +1) the sorted line matching costs < D*;
# conversely such a matching is a bijection whose circle cost is below D*.
# That is 2^ceil(n/2) + 2^floor(n/2) - 1 cases instead of (n-1)!/2.
#
# r-02 reads "optimal" as cost <= D*, the optimum by r-2:value.  Given
# r-2:value, an optimal assignment that fixes no robot sits at a minimum of
# f where f has no kink, so f is stationary there (encoding.AssignmentStart's
# ``flat``): an even number of robots, half of them moving away as the
# polygon turns.  r-02's query is therefore the per-permutation cases with
# ``flat`` (none for odd n) followed by r-2:value's cases: unsat proves both
# (hence the old negation unsat), a model of a permutation case is a model of
# the old negation, and a model of an r-2:value case is no r-02 witness and
# fails the re-check (UNKNOWN: the reading "optimal = cost <= D*" itself fails).
# (The identity, the first permutation, is where Z3 found the witnesses at
# n = 4, 6 and 8, so r-02's own cases come first.)


def _perms(n):
    """Bijections with robot 0 -> vertex 0, one per mirror pair.

    The mirror x -> -x relabels robot j as -j and vertex s as -s; every notion
    these claims use (costs, D_i, fixed robots, anchored-ness) is mirror
    invariant, so a perm and its mirror are the same case.
    """
    out = []
    for p in permutations(range(1, n)):
        perm = (0,) + p
        mirror = tuple((-perm[(-j) % n]) % n for j in range(n))
        if perm <= mirror:
            out.append(perm)
    return out


def _assignment_cases(n, body):
    """One case per bijection; ``body(S, cost, fixed, perm, flat)`` -> extra assertions or None (case impossible)."""
    cases, meta = [], []
    A = AssignmentStart(n)
    S = A.config
    for perm in _perms(n):
        cons, cost, fixed, flat = A.case(perm)
        extra = body(S, cost, fixed, perm, flat)
        if extra is not None:
            cases.append(cons + extra)
            meta.append((S, perm))
    return cases, meta


def _assignment_values(meta):
    def extract(case, m):
        S, perm = meta[case]
        n = S.n
        x = [value(m, v) for v in S.p]
        x0 = x[0]
        theta = (-x0) % Fraction(1, n)
        xs = [q - x0 for q in x]
        # vertex s/n becomes s/n - x0 = theta + s'/n
        return {"x": xs, "theta": theta, "perm": [int(((Fraction(s, n) - x0 - theta) % 1) * n) for s in perm]}
    return extract


def _line_cases(n):
    """(targets, perm) per set of vertices carried once around (step 2 above): robot j -> targets[j] on the line,
    which is vertex perm[j]."""
    out = []
    for side, w in (([s for s in range(n) if 2 * s >= n], -1), ([s for s in range(n) if 2 * s < n], 1)):
        for k in range(0 if w < 0 else 1, len(side) + 1):
            for carried in combinations(side, k):
                pts = sorted((Fraction(s, n) + (w if s in carried else 0), s) for s in range(n))
                out.append(([t for t, _ in pts], [s for _, s in pts]))
    return out


def _value_query(n, first=None):
    """r-2:value's cases; ``first`` = (cases, extract) put before them (r-02)."""
    S, cons = start(n)
    line = _line_cases(n)
    cases = [cons + [z3.Sum([absolute(x - num(t)) for x, t in zip(S.p, targets)]) < d for d in S.D]
             for targets, _ in line]
    before, before_extract = first or ([], None)

    def extract(case, m):
        if case < len(before):
            return before_extract(case, m)
        return {"x": positions(S, m), "theta": Fraction(0), "perm": line[case - len(before)][1]}
    return before + cases, extract


def _r02_cases(n):
    cases, meta = ([], []) if n % 2 else _assignment_cases(n, lambda S, cost, fixed, perm, flat: (
        [cost <= d for d in S.D] + [z3.Not(f) for f in fixed] + [flat]))
    return _value_query(n, (cases, _assignment_values(meta)))


@encodes("r-02")
def r02(n):
    cases, extract = _r02_cases(n)
    return Query(cases, extract, lambda n_, v: rc.check_optimal_assignment(n_, v, "fixes"))


def _r02_and_value(n):
    """r-02 or r-2:value fails: r-02's own query, which contains r-2:value's cases (after r-02's own)."""
    cases, extract = _r02_cases(n)
    return Query(cases, extract, lambda n_, v: (None, "a joint query has no witness", ""))


# r-02's query contains r-2:value's: one joint query costs as much as r-02 alone.
joint("r-02+r-2:value", ("r-02", "r-2:value"), _r02_and_value)


@encodes("r-2")
def r2(n):
    def body(S, cost, fixed, perm, flat):
        extra = [cost <= d for d in S.D]
        if perm == tuple(range(n)):
            extra += [z3.Not(f) for f in fixed]
        return extra
    cases, meta = _assignment_cases(n, body)
    return Query(cases, _assignment_values(meta), lambda n_, v: rc.check_optimal_assignment(n_, v, "anchored"))


@encodes("r-2:value")
def r2_value(n):
    cases, extract = _value_query(n)
    return Query(cases, extract, lambda n_, v: rc.check_cheaper(n_, v, "anchored"))
