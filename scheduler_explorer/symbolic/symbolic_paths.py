"""Symbolic execution by a path oracle: every feasible outcome of every comparison a function asks.

A function written against a comparison object ``K`` (``K.cmp(a, b)`` in {-1, 0, 1}, ``K.lt`` ...)
runs on exact numbers with ``Concrete`` and on affine terms (``Lin``) with the oracle here.  The
oracle re-runs the function with a growing prefix of outcomes (CrossHair-style): a comparison
beyond the prefix asks Z3 which of ``<``, ``=``, ``>`` are feasible under the context and the
constraints of the path so far; it takes the first and leaves the others for later runs.  Three-way
outcomes keep every path condition a conjunction (``a != b`` is not convex; ``a < b`` or ``a > b`` is
two paths).  The paths of one function partition the context: their conditions are disjoint and
cover it, and on each the function's result is one affine expression (its *piece*).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import z3

from scheduler_explorer.symbolic.symbolic_linear import EQ, GT, Con, Lin, Poly, frac, zcon, zvar


class Concrete:
    """Comparisons of exact numbers: the same function on a concrete configuration."""

    @staticmethod
    def cmp(a, b) -> int:
        return (a > b) - (a < b)

    def lt(self, a, b) -> bool:
        return self.cmp(a, b) < 0

    def le(self, a, b) -> bool:
        return self.cmp(a, b) <= 0

    def eq(self, a, b) -> bool:
        return self.cmp(a, b) == 0


CONCRETE = Concrete()


def sign_con(e: Lin, s: int) -> Con:
    return Con(e, EQ) if s == 0 else Con(e * s, GT)


class _Run(Concrete):
    """One run under a prefix of outcomes; ``point`` satisfies the context and the path so far."""

    def __init__(self, solver: z3.Solver, prefix: list, point: dict, pending: list, path: list, stats):
        self.solver, self.prefix, self.point = solver, prefix, point
        self.pending, self.path, self.stats = pending, path, stats
        self.k = 0  # comparisons asked so far that were not constant
        self.ctx_signs = None  # normal_key -> signs feasible on the context alone (shared by the runs)
        self.ctx_solver = None

    def cmp(self, a, b) -> int:
        e = Lin.of(a) - b
        if e.is_const():
            return (e.const > 0) - (e.const < 0)
        k = self.k
        self.k += 1
        if k < len(self.prefix):
            s, forced = self.prefix[k]
            if not forced:
                self._take(e, s)
            return s
        for j, _ in e.terms:
            self.point.setdefault(j, Fraction(0))  # a variable no constraint has met yet
        v = e.value(self.point)
        if self.ctx_signs is not None:
            key = e.normal_key()
            signs = self.ctx_signs.get(key)
            if signs is None:
                signs = self.ctx_signs[key] = self._context_signs(e)
            if len(signs) == 1:
                s = next(iter(signs)) * key[0]
                self.prefix.append((s, True))
                return s
        s0 = (v > 0) - (v < 0)
        others = {}
        if s0:
            pt = self._feasible(sign_con(e, -s0))
            if pt is not None:
                # The context is convex: on the segment between the two points e vanishes somewhere.
                w = e.value(pt)
                t = v / (v - w)
                others[-s0] = pt
                others[0] = {j: x + t * (pt[j] - x) for j, x in self.point.items()}
            else:
                pt = self._feasible(sign_con(e, 0))
                if pt is not None:
                    others[0] = pt
        else:
            for s in (1, -1):
                pt = self._feasible(sign_con(e, s))
                if pt is not None:
                    others[s] = pt
        forced = not others
        for s, pt in others.items():
            self.pending.append((self.prefix[:k] + [(s, False)], pt))
        self.prefix.append((s0, forced))
        if not forced:
            self._take(e, s0)
        return s0

    def _context_signs(self, e: Lin) -> frozenset:
        """The signs e takes on the context alone (the path's constraints popped), as of ``normal_key``."""
        out = set()
        for s in (1, 0, -1):
            self.ctx_solver.push()
            self.ctx_solver.add(zcon(sign_con(e, s)))
            self.stats["checks"] += 1
            if self.ctx_solver.check() == z3.sat:
                out.add(s)
            self.ctx_solver.pop()
        sign = e.normal_key()[0]
        return frozenset(s * sign for s in out)

    def _feasible(self, c: Con):
        self.solver.push()
        self.solver.add(zcon(c))
        self.stats["checks"] += 1
        pt = None
        if self.solver.check() == z3.sat:
            m = self.solver.model()
            pt = {k: frac(m.eval(zvar(k), model_completion=True)) for k in self.point}
        self.solver.pop()
        return pt

    def _take(self, e: Lin, s: int) -> None:
        c = sign_con(e, s)
        self.path.append(c)
        self.solver.add(zcon(c))


@dataclass(frozen=True)
class Piece:
    """One path: its condition (context excluded) and the function's result on it."""

    cond: Poly
    result: object
    point: dict  # a point of the context and the condition (a witness of the piece)


def pieces(fn, context: Poly, stats: dict | None = None, limit: int = 1_000_000, variables=None) -> list[Piece]:
    """Every feasible path of ``fn(K)`` under ``context`` (empty if the context is infeasible)."""
    stats = {"checks": 0, "runs": 0} if stats is None else stats
    stats.setdefault("checks", 0)
    stats.setdefault("runs", 0)
    solver = z3.Solver()
    solver.add(*context.z3())
    if solver.check() != z3.sat:
        return []
    m = solver.model()
    variables = set(variables or ()) | {k for c in context.cons for k in c.lin.variables()}
    point0 = {k: frac(m.eval(zvar(k), model_completion=True)) for k in variables}
    ctx_solver = z3.Solver()
    ctx_solver.add(*context.z3())
    ctx_signs: dict = {}
    out = []
    todo = [([], point0)]
    while todo:
        prefix, point = todo.pop()
        path: list = []
        solver.push()
        run = _Run(solver, list(prefix), dict(point), todo, path, stats)
        run.ctx_signs, run.ctx_solver = ctx_signs, ctx_solver
        result = fn(run)
        solver.pop()
        stats["runs"] += 1
        out.append(Piece(Poly(tuple(path)), result, run.point))
        if len(out) > limit:
            raise RuntimeError(f"more than {limit} paths")
    return out
