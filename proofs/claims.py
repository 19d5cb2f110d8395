"""The paper's claims as Z3 queries: each builds the NEGATION of the claim for one n.

unsat -> PROVED; sat -> a counterexample, re-checked in model/ (recheck.py).
IDs are the paper's labels; ``:suffix`` IDs are other readings of the same text.
The encoding is ``proofs.encoding`` (see its docstring for the conventions).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from itertools import permutations
from typing import Callable

import z3

from model.costs import anchored_cost
from model.symmetry import mirror_index, robots_on_line, rotation_classes
from proofs import recheck as rc
from proofs.encoding import (HALF, AnchoredRoutes, Bijection, Move, assignment_start, exists_optimal, in_grid, not_optimal,
                             num, plan_misses, start, value)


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
    # A weaker negation may be tried first: its unsat proves the claim, but its model may not be a
    # counterexample; then the exact query ``fallback()`` decides.
    fallback: Callable[[], "Query"] | None = None
    params: dict = field(default_factory=dict)  # solver parameters (z3.Solver.set)


# Z3's older arithmetic solver decides the configuration claims (views, classes, one move) about a
# quarter faster than the default one at n = 5, 6; the assignment claims are faster with the default.
CONFIG_PARAMS = {"arith.solver": 2}


def single(assertions, extract, recheck, premise=None) -> "Query":
    return Query([assertions], lambda case, m: extract(m), recheck, premise, params=dict(CONFIG_PARAMS))


@dataclass(frozen=True)
class Claim:
    id: str
    statement: str
    scope: str
    build: Callable[[int], Query]


CLAIMS: dict[str, Claim] = {}


def claim(id_, statement, scope):
    def deco(fn):
        CLAIMS[id_] = Claim(id_, statement, scope, fn)
        return fn
    return deco


def _xs(S, m):
    return [value(m, x) for x in S.p]


# --- Results r-02, r-2: assignments over all rotations and all bijections ----------
#
# Normalisation (encoding.assignment_start): the polygon is {s/n} and robot 0
# goes to vertex 0; the robots' positions are free.  The other n-1 targets
# are a Python permutation, one query per permutation ((n-1)! cases); the
# negation is their disjunction (mirror images identified, see _perms).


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
    """One case per bijection; ``body(S, cost, fixed, perm)`` -> extra assertions or None (case impossible)."""
    cases, meta = [], []
    for perm in _perms(n):
        S, cons, cost, fixed = assignment_start(n, perm)
        extra = body(S, cost, fixed, perm)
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


@claim("r-02", "Every assignment of cost D* (the global optimum) fixes at least one robot.",
       "Literal reading. Rotation and bijection free (one case per bijection). 'Optimal' is encoded as cost <= "
       "min_i D_i, the global optimum by r-2:value (proved separately for the same n); witnesses are re-checked "
       "against D* and a tick-grid brute force in model/.")
def r02(n):
    def body(S, cost, fixed, perm):
        return [cost <= d for d in S.D] + [z3.Not(f) for f in fixed]
    cases, meta = _assignment_cases(n, body)
    return Query(cases, _assignment_values(meta), lambda n_, v: rc.check_optimal_assignment(n_, v, "fixes"))


@claim("r-02:exists", "Some optimal assignment fixes a robot, read (as the brief does) as: the optimum over all "
       "rotations and all bijections equals min_i D_i.",
       "Exact for that reading: rotation and bijection free. It implies the weaker 'optimum = best assignment onto "
       "an n-gon through a robot'. Same query as r-2:value.")
def r02_exists(n):
    cases, meta = _assignment_cases(n, lambda S, cost, fixed, perm: [cost < d for d in S.D])
    return Query(cases, _assignment_values(meta), lambda n_, v: rc.check_cheaper(n_, v, "through"))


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
    """r-02 or r-2:value fails: cost <= every D_i, and no robot fixed or cost < every D_i."""
    def body(S, cost, fixed, perm):
        return [cost <= d for d in S.D] + [z3.Or(z3.And([z3.Not(f) for f in fixed]), z3.And([cost < d for d in S.D]))]
    cases, meta = _assignment_cases(n, body)
    return Query(cases, _assignment_values(meta), lambda n_, v: (None, "a joint query has no witness", ""))


# r-02 and r-2:value share their cases and most of their search: one query costs about as much as either.
JOINTS: dict[str, Joint] = {"r-02+r-2:value": Joint("r-02+r-2:value", ("r-02", "r-2:value"), _r02_and_value)}


@claim("r-2", "Every minimal-cost assignment is one of the n anchored assignments of Result r-2.",
       "Literal reading. Rotation and bijection free; 'minimal' is cost <= min_i D_i, the global optimum by "
       "r-2:value (proved separately for the same n). With robot 0 sent to vertex 0 the only anchored candidate "
       "bijection is the identity (anchored assignments are cyclic shifts), and it is anchored at i iff robot i sits "
       "on its vertex.")
def r2(n):
    def body(S, cost, fixed, perm):
        extra = [cost <= d for d in S.D]
        if perm == tuple(range(n)):
            extra += [z3.Not(f) for f in fixed]
        return extra
    cases, meta = _assignment_cases(n, body)
    return Query(cases, _assignment_values(meta), lambda n_, v: rc.check_optimal_assignment(n_, v, "anchored"))


@claim("r-2:value", "The global optimum (all rotations, all bijections) equals D* = min_i D_i.",
       "Exact: rotation and bijection free.")
def r2_value(n):
    cases, meta = _assignment_cases(n, lambda S, cost, fixed, perm: [cost < d for d in S.D])
    return Query(cases, _assignment_values(meta), lambda n_, v: rc.check_cheaper(n_, v, "anchored"))


# --- static symmetry lemmas --------------------------------------------------------


def _static(S, test, extra=None):
    def extract(m):
        out = {"x": _xs(S, m)}
        for k, e in (extra or {}).items():
            out[k] = value(m, e)
        return out
    return extract, (lambda n_, v: rc.check_class(n_, v, test))


@claim("l-5", "With a single line of symmetry, D_{r_i} = D_{mu_L(r_i)} for every robot.", "Exact.")
def l5(n):
    S, cons = start(n)
    bad = z3.Or([z3.And(S.refl(k), z3.Or([S.D[i] != S.D[(k - i) % n] for i in range(n)])) for k in range(n)])

    def test(ring, c):
        if c.lines_of_symmetry != 1:
            return None
        bad_i = [i for i in range(n) if anchored_cost(ring, i) != anchored_cost(ring, mirror_index(ring, c.reflections[0], i))]
        return f"robots {bad_i} and their mirror images have different anchored costs" if bad_i else None

    return single(cons + [S.lines == 1, bad], *_static(S, test), cons + [S.lines == 1])


@claim("l-6", "With a single line of symmetry and a unique extremal robot, that robot is on the line.",
       "'Unique optimal assignment' read as |E'| = 1.")
def l6(n):
    S, cons = start(n)
    bad = z3.Or([z3.And(S.refl(k), S.unique_ext(f)) for k in range(n) for f in range(n) if not S.on_line(f, k)])
    premise = cons + [S.lines == 1, z3.Or([S.unique_ext(f) for f in range(n)])]

    def test(ring, c):
        if c.lines_of_symmetry == 1 and len(c.extremal) == 1 and c.extremal[0] not in robots_on_line(ring, c.reflections[0]):
            return "the unique extremal robot is off the line"
        return None

    return single(cons + [S.lines == 1, bad], *_static(S, test), premise)


def _two_on_los(n, strong):
    S, cons = start(n)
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

    return single(cons + [S.classes["I2"], z3.Or(parts)], *_static(S, test), cons + [S.classes["I2"], z3.Or(two)])


@claim("obs-two-on-los", "In I2, if the single line meets two robots, both are extremal and lie on the same, unique, "
       "optimal n-gon.", "'Unique' read as: every extremal robot lies on that n-gon (the optimal polygon is unique).")
def obs_two_on_los(n):
    return _two_on_los(n, True)


@claim("obs-two-on-los:weak", "In I2, if the single line meets two robots, both are extremal and on one n-gon.",
       "Without the uniqueness of the optimal polygon.")
def obs_two_on_los_weak(n):
    return _two_on_los(n, False)


@claim("obs-multi-los", "Every configuration of I5 is already uniform.", "Exact.")
def obs_multi_los(n):
    S, cons = start(n)

    def test(ring, c):
        return "an I5 start that is not uniform" if c.cls == "I5" and not c.uniform else None

    return single(cons + [S.classes["I5"], z3.Not(S.uniform)], *_static(S, test), cons + [S.classes["I5"]])


@claim("lemma-extremal-rot", "In I4 all extremal robots lie in one rotational equivalence class.", "Exact.")
def lemma_extremal_rot(n):
    S, cons = start(n)
    bad = z3.Or([z3.And(S.ext(a), S.ext(b), z3.Not(S.rot(b - a))) for a in range(n) for b in range(a + 1, n)])

    def test(ring, c):
        if c.cls != "I4":
            return None
        classes = [cl for cl in rotation_classes(ring) if set(cl) & set(c.extremal)]
        return f"extremal robots in {len(classes)} rotational classes" if len(classes) > 1 else None

    return single(cons + [S.classes["I4"], bad], *_static(S, test), cons + [S.classes["I4"]])


@claim("obs-rot-no-unique", "In I4 the optimal assignment is not unique.",
       "The paper's own definition (Section 4.2): 'multiple optimal assignments' means |E'| > 1. (Extremal robots "
       "of one rotational class give the same polygon and the same bijection.)")
def obs_rot_no_unique(n):
    S, cons = start(n)

    def test(ring, c):
        return "an I4 start with a single extremal robot" if c.cls == "I4" and len(c.extremal) == 1 else None

    return single(cons + [S.classes["I4"], z3.Or([S.unique_ext(e) for e in range(n)])], *_static(S, test),
                  cons + [S.classes["I4"]])


def _invariant_optimal(S):
    """Some n-gon (rotation theta free in [0, 1/n)) is invariant under the whole symmetry group and optimal."""
    n = S.n
    theta, B = z3.Real("theta"), Bijection(n, "pi")
    return theta, z3.And(theta >= 0, theta < Fraction(1, n), S.invariant(theta, 0, Fraction(1, n)),
                         exists_optimal(S, theta, 0, Fraction(1, n), B))


@claim("lemma-8", "Exactly one line of symmetry, through no robot: no optimal n-gon is invariant under the symmetry "
       "group (so the symmetric execution of the proof leaves no way out).",
       "Optimal = some bijection costs <= D* = min_i D_i; theta free real.")
def lemma8(n):
    S, cons = start(n)
    theta, inv = _invariant_optimal(S)
    empty = z3.Or([S.refl(k) for k in range(n) if not any(S.on_line(i, k) for i in range(n))])

    def test(ring, c):
        if c.lines_of_symmetry == 1 and not robots_on_line(ring, c.reflections[0]) and c.invariant_optimal_polygons:
            return f"single line through no robot, yet optimal invariant polygon(s) {c.invariant_optimal_polygons}"
        return None

    return single(cons + [S.lines == 1, empty, inv], *_static(S, test, {"theta": theta}),
                  cons + [S.lines == 1, empty])


def _unsolvable(cls):
    def build(n):
        S, cons = start(n)
        theta, inv = _invariant_optimal(S)

        def test(ring, c):
            if c.cls == cls and c.invariant_optimal_polygons:
                return (f"an {cls} start with optimal polygon(s) {c.invariant_optimal_polygons} invariant under its "
                        f"symmetry group: the symmetric-execution argument does not apply")
            return None

        return single(cons + [S.classes[cls], inv], *_static(S, test, {"theta": theta}), cons + [S.classes[cls]])
    return build


def _solvable(cls):
    def build(n, order_only=True):
        S, cons = start(n)
        if cls in ("I1", "I4"):  # no reflection: instantiate at the n-gons through robots
            cands = [(z3.BoolVal(True), S.p[i], 0, 1) for i in range(n)]
        else:  # the reflection of type k present leaves exactly these two n-gons invariant
            cands = [(S.refl(k), S.p[k] / 2 + Fraction(t, 2 * n), Fraction(t, 2 * n), HALF + Fraction(t, 2 * n))
                     for k in range(n) for t in (0, 1)]
        none = [z3.Implies(g, z3.Not(z3.And(S.invariant(v, lo, hi), z3.Not(not_optimal(S, v, lo, hi, order_only)))))
                for g, v, lo, hi in cands]

        def test(ring, c):
            return f"an {cls} start with no optimal polygon invariant under its symmetry group" if (
                c.cls == cls and not c.invariant_optimal_polygons) else None

        q = single(cons + [S.classes[cls]] + none, *_static(S, test), cons + [S.classes[cls]])
        if order_only:
            q.fallback = lambda: build(n, False)
        return q
    return build


_SOLV_SCOPE = ("The negation 'no n-gon is both invariant and optimal' is instantiated at finitely many n-gons: for "
               "I2/I5, for every reflection type k present, the two n-gons with a vertex at (p_0+p_k)/2 + t/(2n), "
               "t = 0, 1 -- the only ones invariant under it, so this is exact; for I1/I4 (no reflection) the n-gons "
               "through robots -- a relaxation, sound for PROVED. Not optimal = the 2n bijections that keep or reverse "
               "the cyclic order all cost > D* (weaker than all n! bijections, so sound for PROVED); a model of "
               "that query is re-checked in model/ and, if it is no counterexample, all n! bijections decide.")
for _c in ("I3", "I6"):
    claim(f"thm-main:{_c}", f"Every {_c} start has no optimal n-gon invariant under its symmetry group (so Lemma "
          f"lemma-8's argument makes it unsolvable).", "theta free real; optimal = some bijection costs <= D*.")(
        _unsolvable(_c))
for _c in ("I1", "I2", "I4", "I5"):
    claim(f"thm-main:{_c}", f"Every {_c} start has an optimal n-gon invariant under its symmetry group.",
          _SOLV_SCOPE)(_solvable(_c))


# --- the segment (Section 3) -------------------------------------------------------


def _segment_vars(n, sorted_=True):
    y = [z3.Real(f"y{j}") for j in range(n)]
    cons = [y[0] >= 0, y[n - 1] <= 1] if sorted_ else [z3.And(v >= 0, v <= 1) for v in y]
    if sorted_:
        cons += [y[j] < y[j + 1] for j in range(n - 1)]
    else:
        cons.append(z3.Distinct(y))
    return y, cons


def _absv(e):
    return z3.If(e >= 0, e, -e)


@claim("r-1", "On [0, 1] the order-preserving assignment to (2i-1)/(2n) is optimal among all bijections.",
       "Distinct positions; one case per non-identity bijection (a bijection and its mirror image under "
       "y -> 1 - y are one case).")
def r1(n):
    y, cons = _segment_vars(n)
    t = [Fraction(2 * s + 1, 2 * n) for s in range(n)]
    dist = [[_absv(y[j] - t[s]) for s in range(n)] for j in range(n)]
    ident = z3.Sum([dist[j][j] for j in range(n)])
    cases = []
    for perm in permutations(range(n)):
        mirror = tuple(n - 1 - perm[n - 1 - j] for j in range(n))
        if perm != tuple(range(n)) and perm <= mirror:
            cases.append(cons + [z3.Sum([dist[j][perm[j]] for j in range(n)]) < ident])
    return Query(cases, lambda case, m: {"y": [value(m, v) for v in y]}, lambda n_, v: rc.check_segment(n_, v, "r-1"))


@claim("obs-endpoint-invariant", "Ordering the robots from endpoint a or from endpoint b gives the same assignment.",
       "Positions are distinct, unsorted reals; ranks are counted from each end.")
def obs_endpoint(n):
    y, cons = _segment_vars(n, sorted_=False)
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

_MOVE_SCOPE = (
    "Anchor normalised to robot 0 at position 0 (rotation). One move of model.algorithms.circle.plan with default "
    "options, encoded exactly: targets anchored at the anchor, shortest arc, antipodal targets along the deciding "
    "robot's frame (free per robot), closed free path, selection by (d_arc, view) lexicographically. Each mover is "
    "selected in its own frame and moves 0 < a <= its d_arc{zero}. Violation: the movers collide/pass each other, or "
    "plan() of the new configuration fixes no polygon (I3/I5/I6 stop) or a polygon other than the start's. In the "
    "new configuration the polygon choice is frame independent (I1: views distinct; I4: equal views only within a "
    "rotational class; I2: the on-line extremal robots are antipodal). Simplifications: a single move from the "
    "start, with no stale snapshots other than the pending variants; only the named movers move (not, say, two "
    "different robots that are each selected in a different frame).")


def _dynamic(n, start_cond, movers_of, routine, exclude_ext=False, arrive=False, kind="polygon"):
    S, cons = start(n)
    routes = AnchoredRoutes(S, 0, exclude_ext)
    mv, extra = movers_of(S)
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

    return single(premise + [violation], extract, lambda n_, v: rc.check_move(n_, v, routine, kind), premise)


def _one_mover(S):
    mv = [z3.Bool(f"m{r}") for r in range(S.n)]
    return mv, [z3.PbEq([(b, 1) for b in mv], 1)]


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
        return mv, cons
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
        return mv, cons
    return movers


_I1U = lambda S: [S.classes["I1"], S.unique_ext(0)]
_I1M = lambda S: [S.classes["I1"], S.several_ext(), S.min_view_ext(0)]
_I2 = lambda S: [S.lines == 1, S.refl(0), S.ext(0)]
_I4 = lambda S: [S.classes["I4"], S.min_view_ext(0)]


@claim("l-3", "I1 with |E'| = 1 (AsymU1dMinSumC): after the selected candidate moves any 0 < a <= d toward its "
       "target, the algorithm applied to the new configuration still fixes the start polygon P (so P stays optimal).",
       _MOVE_SCOPE.format(zero=""))
def l3(n):
    return _dynamic(n, _I1U, _one_mover, "AsymU1dMinSumC")


@claim("l-4", "I1 with |E'| = 1: when the candidate arrives, the assignment anchored at it equals the one anchored "
       "at r_e (mod 1, robot by robot), with the same cost.", _MOVE_SCOPE.format(zero="; here a = d (arrival)"))
def l4(n):
    return _dynamic(n, _I1U, _one_mover, "AsymU1dMinSumC", arrive=True, kind="l-4")


@claim("l-8", "I1 with |E'| > 1 (AsymM1dMinSumC, min-view extremal): after the selected candidate moves any "
       "0 < a <= d, the algorithm still fixes the start polygon.", _MOVE_SCOPE.format(zero=""))
def l8(n):
    return _dynamic(n, _I1M, _one_mover, "AsymM1dMinSumC")


@claim("lem:n-robots", "I2 (SymU1dMinSumC): after the selected mirror pair moves by independent amounts, the "
       "algorithm still fixes the start polygon.", _MOVE_SCOPE.format(zero="; both robots of the pair move"))
def lem_n_robots(n):
    return _dynamic(n, _I2, _pair(False), "SymU1dMinSumC")


@claim("lem:n-robots:pending", "As lem:n-robots, but only one robot of the pair may have moved (a pending move).",
       _MOVE_SCOPE.format(zero="; a non-empty subset of the pair moves"))
def lem_n_robots_pending(n):
    return _dynamic(n, _I2, _pair(True), "SymU1dMinSumC")


@claim("lem:rot-invariance", "I4 (RotSymM1dMinSumC): after the selected rotational class moves by independent "
       "amounts, the algorithm still fixes the start polygon.", _MOVE_SCOPE.format(zero="; the whole class moves"))
def lem_rot_invariance(n):
    return _dynamic(n, _I4, _rot_class(False), "RotSymM1dMinSumC", exclude_ext=True)


@claim("lem:rot-invariance:pending", "As lem:rot-invariance, but only part of the class may have moved.",
       _MOVE_SCOPE.format(zero="; a non-empty subset of the class moves"))
def lem_rot_invariance_pending(n):
    return _dynamic(n, _I4, _rot_class(True), "RotSymM1dMinSumC", exclude_ext=True)


CLAIM_IDS = tuple(CLAIMS)
