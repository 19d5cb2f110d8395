"""Z3 queries of the static symmetry claims: lemmas 5, 6, 8, the observations on lines of symmetry and
rotations, and the premises of the main theorem per class (``thm-main:I*:premise``); ``proofs.query`` for
what a query is.

``symmetric_start`` hands Z3 a configuration's symmetry as a disjunction of cases that loses nothing;
``prime_rotation`` is the rotational part, which the one-move claims of I4 use too
(``proofs.claims_move``).
"""

from __future__ import annotations

from fractions import Fraction

import z3

import proofs.recheck as rc
from model.costs import anchored_cost
from model.symmetry import mirror_index, robots_on_line, rotation_classes
from proofs.encoding import HALF, optimal, start, value
from proofs.query import Query, encodes, positions, single


# --- static symmetry lemmas --------------------------------------------------------


def _static(S, test, extra=None):
    def extract(m):
        out = {"x": positions(S, m)}
        for k, e in (extra or {}).items():
            out[k] = value(m, e)
        return out
    return extract, (lambda n_, v: rc.check_class(n_, v, test))


def _primes(n):
    return [p for p in range(2, n + 1) if n % p == 0 and all(p % q for q in range(2, p))]


def symmetric_start(n, kind):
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
    """The reflection types some line of symmetry can be given by relabelling (``symmetric_start``)."""
    return (0, 1) if n % 2 == 0 else (0,)


def prime_rotation(S):
    return z3.Or([S.rot(S.n // p) for p in _primes(S.n)])


@encodes("l-5")
def l5(n):
    S, cons, wlog = symmetric_start(n, "line")
    bad = z3.Or([z3.And(S.refl(k), z3.Or([S.D[i] != S.D[(k - i) % n] for i in range(n)])) for k in range(n)])

    def test(ring, c):
        if c.lines_of_symmetry != 1:
            return None
        bad_i = [i for i in range(n) if anchored_cost(ring, i) != anchored_cost(ring, mirror_index(ring, c.reflections[0], i))]
        return f"robots {bad_i} and their mirror images have different anchored costs" if bad_i else None

    return single(cons + [S.lines == 1, bad], *_static(S, test), cons + [S.lines == 1], split=wlog)


@encodes("l-6")
def l6(n):
    S, cons, wlog = symmetric_start(n, "line")
    bad = z3.Or([z3.And(S.refl(k), S.unique_ext(f)) for k in range(n) for f in range(n) if not S.on_line(f, k)])
    premise = cons + [S.lines == 1, z3.Or([S.unique_ext(f) for f in range(n)])]

    def test(ring, c):
        if c.lines_of_symmetry == 1 and len(c.extremal) == 1 and c.extremal[0] not in robots_on_line(ring, c.reflections[0]):
            return "the unique extremal robot is off the line"
        return None

    return single(cons + [S.lines == 1, bad], *_static(S, test), premise, split=wlog)


def _two_on_los(n, strong):
    S, cons, wlog = symmetric_start(n, "line")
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
    S, cons, wlog = symmetric_start(n, "line")

    def test(ring, c):
        return "an I5 start that is not uniform" if c.cls == "I5" and not c.uniform else None

    return single(cons + [S.classes["I5"], z3.Not(S.uniform)], *_static(S, test), cons + [S.classes["I5"]],
                  split=wlog)


@encodes("lemma-extremal-rot")
def lemma_extremal_rot(n):
    S, cons, wlog = symmetric_start(n, "rotation")
    bad = z3.Or([z3.And(S.ext(a), S.ext(b), z3.Not(S.rot(b - a))) for a in range(n) for b in range(a + 1, n)])

    def test(ring, c):
        if c.cls != "I4":
            return None
        classes = [cl for cl in rotation_classes(ring) if set(cl) & set(c.extremal)]
        return f"extremal robots in {len(classes)} rotational classes" if len(classes) > 1 else None

    return single(cons + [S.classes["I4"], bad], *_static(S, test), cons + [S.classes["I4"]], split=wlog)


@encodes("obs-rot-no-unique")
def obs_rot_no_unique(n):
    S, cons, wlog = symmetric_start(n, "rotation")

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

    The hypothesis has a line of symmetry, so (``symmetric_start``) WLOG one of type k in ``_line_types(n)``.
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
        return {"x": positions(S, m), "theta": value(m, vertex[case]) % Fraction(1, n)}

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
        S, cons, wlog = symmetric_start(n, kind) if kind else (*start(n), ())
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
