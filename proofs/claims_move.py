"""Z3 queries of the one-move claims: one step of the reference algorithm from a start of a class (l-3, l-4,
l-8, lem:n-robots, lem:rot-invariance and their pending variants) keeps the plan, or the anchored costs
(l-4); ``proofs.query`` for what a query is.
"""

from __future__ import annotations

from fractions import Fraction

import z3

import proofs.recheck as rc
from proofs.claims_symmetry import prime_rotation
from proofs.encoding import AnchoredRoutes, Move, in_grid, num, plan_misses, start
from proofs.query import encodes, positions, single

# Z3's older arithmetic solver decides the one-move claims about as fast as the default one at n = 8
# (l-8 in 35 s instead of 55 s) and was a quarter faster on every configuration claim at n = 5, 6;
# on the static symmetry claims at n = 8 it was up to 50 times slower (lemma-8, thm-main:I3:premise: 42 s
# instead of under 3 s), so those use the default.
MOVE_PARAMS = {"arith.solver": 2}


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
        return {"x": positions(S, m), "movers": M.extract(m)}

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
_I4 = lambda S: [S.classes["I4"], prime_rotation(S), S.min_view_ext(0)]  # see symmetric_start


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
