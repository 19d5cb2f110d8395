"""The paper's claims as Z3 queries: each builds the NEGATION of the claim for one n.

unsat -> PROVED; sat -> a counterexample, re-checked in model/ (recheck.py).
The claims themselves (ids, statements, the readings encoded here and their
scopes) are ``proofs.registry``'s; this module holds only their queries,
``QUERIES[id]``.  The encoding is ``proofs.encoding`` (see its docstring for
the conventions).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from itertools import combinations, permutations
from typing import Callable

import z3

from model.costs import anchored_cost
from model.symmetry import mirror_index, robots_on_line, rotation_classes
from proofs import recheck as rc
from proofs.registry import BY_ID, Z3_IDS
from proofs.encoding import (HALF, AnchoredRoutes, AssignmentStart, Bijection, Move, in_grid, num, optimal, plan_misses,
                             start, value)


@dataclass
class Query:
    """The negation of a claim as the disjunction of ``cases`` (each a list of assertions).

    ``extract(case, model)`` gives exact values; ``recheck(n, values)`` the
    model/ re-check (witness, failure or None, description).
    """

    cases: list
    extract: Callable[[int, z3.ModelRef], dict]
    recheck: Callable[[int, dict], tuple]
    premise: list | None = None  # the claim's hypothesis alone: unsat means the claim holds vacuously
    # The hypothesis split as the cases are (``single``): the premise holds iff premise + [w] does for some w.
    # Unsplit, deciding the premise of thm-main:I3:premise took most of its time at n = 7.
    premise_split: list = field(default_factory=list)
    # A weaker negation may be tried first: its unsat proves the claim, but its model may not be a
    # counterexample; then the exact query ``fallback()`` decides.
    fallback: Callable[[], "Query"] | None = None
    params: dict = field(default_factory=dict)  # solver parameters (z3.Solver.set)


# Z3's older arithmetic solver decides the one-move claims about as fast as the default one at n = 8
# (l-8 in 35 s instead of 55 s) and was a quarter faster on every configuration claim at n = 5, 6;
# on the static symmetry claims at n = 8 it was up to 50 times slower (lemma-8, thm-main:I3:premise: 42 s
# instead of under 3 s), so those use the default.
MOVE_PARAMS = {"arith.solver": 2}


def single(assertions, extract, recheck, premise=None, params=None, split=()) -> "Query":
    """One case, or one per assertion of ``split`` (a disjunction that loses nothing, see _symmetric_start)."""
    cases = [assertions + [w] for w in split] if split else [assertions]
    return Query(cases, lambda case, m: extract(m), recheck, premise, params=dict(params or {}), premise_split=list(split))


QUERIES: dict[str, Callable[[int], Query]] = {}


def encodes(claim_id: str):
    """Register the decorated function as the query builder of a claim of ``proofs.registry``."""
    def deco(fn):
        if BY_ID.get(claim_id) is None or BY_ID[claim_id].z3_query != claim_id:
            raise AssertionError(f"{claim_id} is not a claim the registry has Z3 decide by its own query")
        QUERIES[claim_id] = fn
        return fn
    return deco


def _xs(S, m):
    return [value(m, x) for x in S.p]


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
    cases = [cons + [z3.Sum([_absv(x - num(t)) for x, t in zip(S.p, targets)]) < d for d in S.D]
             for targets, _ in line]
    before, before_extract = first or ([], None)

    def extract(case, m):
        if case < len(before):
            return before_extract(case, m)
        return {"x": _xs(S, m), "theta": Fraction(0), "perm": line[case - len(before)][1]}
    return before + cases, extract


def _r02_cases(n):
    cases, meta = ([], []) if n % 2 else _assignment_cases(n, lambda S, cost, fixed, perm, flat: (
        [cost <= d for d in S.D] + [z3.Not(f) for f in fixed] + [flat]))
    return _value_query(n, (cases, _assignment_values(meta)))


@encodes("r-02")
def r02(n):
    cases, extract = _r02_cases(n)
    return Query(cases, extract, lambda n_, v: rc.check_optimal_assignment(n_, v, "fixes"))


@dataclass(frozen=True)
class Joint:
    """Several claims decided by one query: the disjunction of their negations.

    Unsat proves every member; any other answer says nothing about which
    member fails, so the members are then run one by one.
    """

    id: str
    members: tuple[str, ...]
    build: Callable[[int], Query]


def _r02_and_value(n):
    """r-02 or r-2:value fails: r-02's own query, which contains r-2:value's cases (after r-02's own)."""
    cases, extract = _r02_cases(n)
    return Query(cases, extract, lambda n_, v: (None, "a joint query has no witness", ""))


# r-02's query contains r-2:value's: one joint query costs as much as r-02 alone.
JOINTS: dict[str, Joint] = {"r-02+r-2:value": Joint("r-02+r-2:value", ("r-02", "r-2:value"), _r02_and_value)}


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


# --- static symmetry lemmas --------------------------------------------------------


def _static(S, test, extra=None):
    def extract(m):
        out = {"x": _xs(S, m)}
        for k, e in (extra or {}).items():
            out[k] = value(m, e)
        return out
    return extract, (lambda n_, v: rc.check_class(n_, v, test))


def _primes(n):
    return [p for p in range(2, n + 1) if n % p == 0 and all(p % q for q in range(2, p))]


def _symmetric_start(n, kind):
    """``start(n)`` and a disjunction, as a list of cases, that loses no configuration of the claims that use it.

    ``"line"`` (the configuration has a line of symmetry): relabelling the
    robots cyclically by r, and rotating the new robot 0 to 0, turns
    reflection type k into k - 2r and changes no notion these claims use
    (each claim is a property of the configuration, not of its labels), so
    some line has type 0, or type 1 when n is even and k odd.
    ``"rotation"`` (it has a rotational symmetry): the rotations form a
    subgroup of Z_n, which then has an element of some prime order p, the
    rotation by n/p positions -- a consequence, so nothing is lost even where
    robot 0 is already chosen.
    Either hands Z3 the symmetry as equalities of gaps: at n = 8, thm-main:I2:premise
    and lem:rot-invariance:pending timed out without them, and thm-main:I3:premise
    with the two line types as one disjunction.
    """
    S, cons = start(n)
    if kind == "line":
        return S, cons, [S.refl(k) for k in _line_types(n)]
    return S, cons, [S.rot(n // p) for p in _primes(n)]


def _line_types(n):
    """The reflection types some line of symmetry can be given by relabelling (``_symmetric_start``)."""
    return (0, 1) if n % 2 == 0 else (0,)


def _prime_rotation(S):
    return z3.Or([S.rot(S.n // p) for p in _primes(S.n)])


@encodes("l-5")
def l5(n):
    S, cons, wlog = _symmetric_start(n, "line")
    bad = z3.Or([z3.And(S.refl(k), z3.Or([S.D[i] != S.D[(k - i) % n] for i in range(n)])) for k in range(n)])

    def test(ring, c):
        if c.lines_of_symmetry != 1:
            return None
        bad_i = [i for i in range(n) if anchored_cost(ring, i) != anchored_cost(ring, mirror_index(ring, c.reflections[0], i))]
        return f"robots {bad_i} and their mirror images have different anchored costs" if bad_i else None

    return single(cons + [S.lines == 1, bad], *_static(S, test), cons + [S.lines == 1], split=wlog)


@encodes("l-6")
def l6(n):
    S, cons, wlog = _symmetric_start(n, "line")
    bad = z3.Or([z3.And(S.refl(k), S.unique_ext(f)) for k in range(n) for f in range(n) if not S.on_line(f, k)])
    premise = cons + [S.lines == 1, z3.Or([S.unique_ext(f) for f in range(n)])]

    def test(ring, c):
        if c.lines_of_symmetry == 1 and len(c.extremal) == 1 and c.extremal[0] not in robots_on_line(ring, c.reflections[0]):
            return "the unique extremal robot is off the line"
        return None

    return single(cons + [S.lines == 1, bad], *_static(S, test), premise, split=wlog)


def _two_on_los(n, strong):
    S, cons, wlog = _symmetric_start(n, "line")
    parts, two = [], []
    for k in range(n):
        on = [i for i in range(n) if S.on_line(i, k)]
        if len(on) != 2:
            continue
        a, b = on
        good = [S.ext(a), S.ext(b), S.on_poly(b, S.p[a], 0, 1)]
        if strong:
            good += [z3.Implies(S.ext(f), S.on_poly(f, S.p[a], 0, 1)) for f in range(n)]
        parts.append(z3.And(S.refl(k), z3.Not(z3.And(good))))
        two.append(S.refl(k))

    def test(ring, c):
        if c.cls != "I2":
            return None
        on = robots_on_line(ring, c.reflections[0])
        if len(on) != 2:
            return None
        both = set(on) <= set(c.extremal) and any(set(ring.positions[i] for i in on) <= set(p) for p in c.optimal_polygons)
        if not both:
            return f"robots {[ring.positions[i] for i in on]} on the line are not both extremal on one polygon"
        if strong and len(c.optimal_polygons) > 1:
            return f"both are extremal, but there are {len(c.optimal_polygons)} optimal polygons"
        return None

    return single(cons + [S.classes["I2"], z3.Or(parts)], *_static(S, test), cons + [S.classes["I2"], z3.Or(two)],
                  split=wlog)


@encodes("obs-two-on-los")
def obs_two_on_los(n):
    return _two_on_los(n, True)


@encodes("obs-two-on-los:weak")
def obs_two_on_los_weak(n):
    return _two_on_los(n, False)


@encodes("obs-multi-los")
def obs_multi_los(n):
    S, cons, wlog = _symmetric_start(n, "line")

    def test(ring, c):
        return "an I5 start that is not uniform" if c.cls == "I5" and not c.uniform else None

    return single(cons + [S.classes["I5"], z3.Not(S.uniform)], *_static(S, test), cons + [S.classes["I5"]],
                  split=wlog)


@encodes("lemma-extremal-rot")
def lemma_extremal_rot(n):
    S, cons, wlog = _symmetric_start(n, "rotation")
    bad = z3.Or([z3.And(S.ext(a), S.ext(b), z3.Not(S.rot(b - a))) for a in range(n) for b in range(a + 1, n)])

    def test(ring, c):
        if c.cls != "I4":
            return None
        classes = [cl for cl in rotation_classes(ring) if set(cl) & set(c.extremal)]
        return f"extremal robots in {len(classes)} rotational classes" if len(classes) > 1 else None

    return single(cons + [S.classes["I4"], bad], *_static(S, test), cons + [S.classes["I4"]], split=wlog)


@encodes("obs-rot-no-unique")
def obs_rot_no_unique(n):
    S, cons, wlog = _symmetric_start(n, "rotation")

    def test(ring, c):
        return "an I4 start with a single extremal robot" if c.cls == "I4" and len(c.extremal) == 1 else None

    return single(cons + [S.classes["I4"], z3.Or([S.unique_ext(e) for e in range(n)])], *_static(S, test),
                  cons + [S.classes["I4"]], split=wlog)


def _mirror_polygons(S, k):
    """The two n-gons that the reflection of type k maps onto itself, as (vertex, lo, hi); S from ``start`` (p_0 = 0).

    The reflection is x -> p_k - x; it maps {v + s/n} onto itself iff 2v - p_k is a multiple of 1/n, i.e. iff
    v = p_k/2 + t/(2n) (mod 1/n) for t = 0 or 1, and v, v + 1/n give the same n-gon.
    """
    return [(S.p[k] / 2 + Fraction(t, 2 * S.n), Fraction(t, 2 * S.n), HALF + Fraction(t, 2 * S.n)) for t in (0, 1)]


def _invariant_optimal_query(n, hypothesis, test):
    """Negation "the hypothesis holds and some n-gon invariant under the whole symmetry group is optimal".

    The hypothesis has a line of symmetry, so (``_symmetric_start``) WLOG one of type k in ``_line_types(n)``.
    Every n-gon invariant under the group is invariant under that reflection, hence one of its two
    ``_mirror_polygons``; and a free rotation theta in [0, 1/n) chooses nothing but the n-gon.  So the
    negation with theta free is the disjunction of these cases, one per (k, t), with invariance and
    optimality (``encoding.optimal``) at the vertex term.  (With theta free and a Boolean bijection matrix,
    lemma-8 and thm-main:I3:premise took 17 s and 49 s at n = 8; tests/test_proofs.py compares both forms.)
    """
    S, cons = start(n)
    cases, vertex = [], []
    for k in _line_types(n):
        for v, lo, hi in _mirror_polygons(S, k):
            cases.append(cons + hypothesis(S) + [S.refl(k), S.invariant(v, lo, hi), optimal(S, v, lo, hi)])
            vertex.append(v)

    def extract(case, m):
        return {"x": _xs(S, m), "theta": value(m, vertex[case]) % Fraction(1, n)}

    return Query(cases, extract, lambda n_, v: rc.check_class(n_, v, test), cons + hypothesis(S),
                 premise_split=[S.refl(k) for k in _line_types(n)])


@encodes("lemma-8")
def lemma8(n):
    def hypothesis(S):
        return [S.lines == 1, z3.Or([S.refl(k) for k in range(n) if not any(S.on_line(i, k) for i in range(n))])]

    def test(ring, c):
        if c.lines_of_symmetry == 1 and not robots_on_line(ring, c.reflections[0]) and c.invariant_optimal_polygons:
            return f"single line through no robot, yet optimal invariant polygon(s) {c.invariant_optimal_polygons}"
        return None

    return _invariant_optimal_query(n, hypothesis, test)


def _unsolvable(cls):
    def build(n):
        def test(ring, c):
            if c.cls == cls and c.invariant_optimal_polygons:
                return (f"an {cls} start with optimal polygon(s) {c.invariant_optimal_polygons} invariant under its "
                        f"symmetry group: the symmetric-execution argument does not apply")
            return None

        return _invariant_optimal_query(n, lambda S: [S.classes[cls]], test)  # I3 and I6 have a line of symmetry
    return build


def _solvable(cls):
    def build(n):
        kind = {"I1": None, "I4": "rotation"}.get(cls, "line")  # I2 and I5 have a line of symmetry
        S, cons, wlog = _symmetric_start(n, kind) if kind else (*start(n), ())
        if cls in ("I1", "I4"):  # no reflection: instantiate at the n-gons through robots
            cands = [(z3.BoolVal(True), S.p[i], 0, 1) for i in range(n)]
        else:  # the reflection of type k present leaves exactly these two n-gons invariant
            cands = [(S.refl(k), v, lo, hi) for k in range(n) for v, lo, hi in _mirror_polygons(S, k)]
        none = [z3.Implies(g, z3.Not(z3.And(S.invariant(v, lo, hi), optimal(S, v, lo, hi)))) for g, v, lo, hi in cands]

        def test(ring, c):
            return f"an {cls} start with no optimal polygon invariant under its symmetry group" if (
                c.cls == cls and not c.invariant_optimal_polygons) else None

        return single(cons + [S.classes[cls]] + none, *_static(S, test), cons + [S.classes[cls]], split=wlog)
    return build


for _c in ("I3", "I6"):
    encodes(f"thm-main:{_c}:premise")(_unsolvable(_c))
for _c in ("I1", "I2", "I4", "I5"):
    encodes(f"thm-main:{_c}:premise")(_solvable(_c))


# --- the segment (Section 3) -------------------------------------------------------


def _segment_vars(n):
    y = [z3.Real(f"y{j}") for j in range(n)]
    return y, [y[0] >= 0, y[n - 1] <= 1] + [y[j] < y[j + 1] for j in range(n - 1)]


def _absv(e):
    return z3.If(e >= 0, e, -e)


@encodes("r-1")
def r1(n):
    """A bijection (a Boolean matrix) cheaper than the order-keeping one, whose inverted pairs all cost less crossed.

    The last part adds nothing: if some bijection is cheaper than the identity,
    so is a cheapest one with the fewest inversions, and exchanging the
    vertices of an inverted pair of it removes an inversion, so the exchange
    costs strictly more.  It makes the query one search instead of n!/2
    (20,160 at n = 8): a crossed pair cheaper than uncrossed is impossible on
    a line, so every inverted pair is ruled out by itself.
    """
    y, cons = _segment_vars(n)
    t = [Fraction(2 * s + 1, 2 * n) for s in range(n)]
    dist = [[_absv(y[j] - t[s]) for s in range(n)] for j in range(n)]
    B = Bijection(n, "pi")
    crossed = [z3.Implies(z3.And(B.b[j][c], B.b[l][d]), dist[j][c] + dist[l][d] < dist[j][d] + dist[l][c])
               for j in range(n) for l in range(j + 1, n) for c in range(n) for d in range(c)]
    cheaper = B.cost(dist) < z3.Sum([dist[j][j] for j in range(n)])
    return Query([cons + B.constraints() + [cheaper] + crossed], lambda case, m: {"y": [value(m, v) for v in y]},
                 lambda n_, v: rc.check_segment(n_, v, "r-1"))


@encodes("obs-endpoint-invariant")
def obs_endpoint(n):
    # The ranks are counted from the positions, not the labels, so the negation is invariant under relabelling
    # the robots: sorted positions lose nothing, and let the order decide every comparison (unsorted, n = 8 timed out).
    y, cons = _segment_vars(n)
    bad = []
    for j in range(n):
        ra = 1 + z3.Sum([z3.If(y[l] < y[j], 1, 0) for l in range(n) if l != j])
        rb = 1 + z3.Sum([z3.If(y[l] > y[j], 1, 0) for l in range(n) if l != j])
        ta = (2 * z3.ToReal(ra) - 1) / (2 * n)
        tb = 1 - (2 * z3.ToReal(rb) - 1) / (2 * n)
        bad.append(ta != tb)
    extract = lambda m: {"y": [value(m, v) for v in y]}
    return single(cons + [z3.Or(bad)], extract, lambda n_, v: rc.check_segment(n_, v, "endpoint"))


# --- one move of the reference algorithm ---------------------------------------------

def _dynamic(n, start_cond, movers_of, routine, exclude_ext=False, arrive=False, kind="polygon"):
    S, cons = start(n)
    routes = AnchoredRoutes(S, 0, exclude_ext)
    mv, extra, split = movers_of(S)
    M = Move(routes, mv, arrive=arrive)
    A = M.after
    if kind == "l-4":
        bad = []
        for j in range(1, n):
            diff = [A.p[j] + Fraction((q - j) % n, n) - A.p[0] - Fraction(q, n) for q in range(n)]
            differ = z3.Or([A.D[j] != A.D[0]] + [z3.Not(in_grid(d, -2, 3, 1)) for d in diff])
            bad.append(z3.And(mv[j], differ))
        violation = z3.Or(bad)
    else:
        violation = z3.Or(z3.Not(A.ordered()), z3.And(A.ordered(), plan_misses(A, num(0), 0, 0)))
    premise = cons + start_cond(S) + extra + M.constraints

    def extract(m):
        return {"x": _xs(S, m), "movers": M.extract(m)}

    return single(premise + [violation], extract, lambda n_, v: rc.check_move(n_, v, routine, kind), premise,
                  MOVE_PARAMS, split=split)


# Each mover rule returns (movers, constraints, split).  ``_pair``'s split is one case per robot r in which only
# r and its mirror image -r may move; its constraints put the movers in one such set, so the cases lose
# nothing.  Whole, lem:n-robots at n = 8 took 2 s in a fresh process and over 60 s after l-3 and l-4 (Z3's
# search depends on what the process built and solved before); split, 3 s after them.


def _one_mover(S, mirror_free=True):
    """One robot moves; ``mirror_free``: WLOG robot 1 .. n/2.

    The mirror x -> -x with robot j relabelled -j mod n keeps p_0 = 0 and the cyclic order, and every notion
    of these queries (classes, D_i, views = the smaller of V+ and V-, the route and its tie rule in the mover's
    frame, the frame being the adversary's, plan_misses at the n-gon through 0) commutes with it; so a
    counterexample moving robot r mirrors to one moving -r, and robot 0 (at its own target) never moves.
    Measured side by side (load average 10): l-8 at n = 7 in 38 s instead of 57 s.  (Split into one case per
    mover instead, l-3, l-4 and l-8 took longer.)
    """
    n = S.n
    mv = [z3.Bool(f"m{r}") for r in range(n)]
    return mv, [z3.PbEq([(b, 1) for b in mv], 1)] + ([z3.Or(mv[1:n // 2 + 1])] if mirror_free else []), ()


def _pair(pending):
    """The start has robot 0 on the line (reflection type 0), so mirror images are r and -r mod n."""
    def movers(S):
        n = S.n
        mv = [z3.Bool(f"m{r}") for r in range(n)]
        cons = [z3.Or(mv)]
        for r in range(n):
            for q in range(r + 1, n):
                if q != (-r) % n:
                    cons.append(z3.Not(z3.And(mv[r], mv[q])))
            if not pending:
                cons.append(mv[r] == mv[(-r) % n])
        split = [z3.And([z3.Not(mv[q]) for q in range(n) if q not in (r, (-r) % n)]) for r in range(n // 2 + 1)]
        return mv, cons, split
    return movers


def _rot_class(pending):
    def movers(S):
        n = S.n
        mv = [z3.Bool(f"m{r}") for r in range(n)]
        pick = [z3.Bool(f"c{j}") for j in range(n)]
        cons = [z3.PbEq([(b, 1) for b in pick], 1), z3.Or(mv)]
        for r in range(n):
            member = z3.Or([z3.And(pick[j], S.rot(r - j)) for j in range(n)])
            cons.append(z3.Implies(mv[r], member) if pending else mv[r] == member)
        return mv, cons, ()  # fast whole (about 2 s at n = 8)
    return movers


_I1U = lambda S: [S.classes["I1"], S.unique_ext(0)]
_I1M = lambda S: [S.classes["I1"], S.several_ext(), S.min_view_ext(0)]
_I2 = lambda S: [S.lines == 1, S.refl(0), S.ext(0)]
_I4 = lambda S: [S.classes["I4"], _prime_rotation(S), S.min_view_ext(0)]  # see _symmetric_start


@encodes("l-3")
def l3(n):
    return _dynamic(n, _I1U, _one_mover, "AsymU1dMinSumC")


@encodes("l-4")
def l4(n):
    return _dynamic(n, _I1U, _one_mover, "AsymU1dMinSumC", arrive=True, kind="l-4")


@encodes("l-8")
def l8(n):
    return _dynamic(n, _I1M, _one_mover, "AsymM1dMinSumC")


@encodes("lem:n-robots")
def lem_n_robots(n):
    return _dynamic(n, _I2, _pair(False), "SymU1dMinSumC")


@encodes("lem:n-robots:pending")
def lem_n_robots_pending(n):
    return _dynamic(n, _I2, _pair(True), "SymU1dMinSumC")


@encodes("lem:rot-invariance")
def lem_rot_invariance(n):
    return _dynamic(n, _I4, _rot_class(False), "RotSymM1dMinSumC", exclude_ext=True)


@encodes("lem:rot-invariance:pending")
def lem_rot_invariance_pending(n):
    return _dynamic(n, _I4, _rot_class(True), "RotSymM1dMinSumC", exclude_ext=True)


missing = [cid for cid in Z3_IDS if BY_ID[cid].z3_query not in QUERIES]
assert not missing, f"registered for Z3 without a query: {missing}"
