"""Exact affine terms and convex polyhedra (strict and non-strict) over the reals, for the symbolic explorer.

A ``Lin`` is c + sum a_k x_k with ``Fraction`` coefficients over numbered variables; a ``Poly`` is a
conjunction of constraints ``lin > 0``, ``lin >= 0`` or ``lin == 0``.  Feasibility, models and
entailment are Z3's (linear real arithmetic is exact in Z3: rationals, strict inequalities); the one
projection the explorer needs (one variable, the stop distance of a move) is Fourier-Motzkin, exact
and with strictness tracked, so every ``Poly`` stays a conjunction (no disjunction from ``qe``).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import z3

GT, GE, EQ = ">", ">=", "=="


@dataclass(frozen=True)
class Lin:
    """const + sum(coef * x_var); ``terms`` sorted by variable, no zero coefficient."""

    const: Fraction = Fraction(0)
    terms: tuple[tuple[int, Fraction], ...] = ()

    @staticmethod
    def var(k: int) -> "Lin":
        return Lin(Fraction(0), ((k, Fraction(1)),))

    @staticmethod
    def of(x) -> "Lin":
        return x if isinstance(x, Lin) else Lin(Fraction(x))

    def is_const(self) -> bool:
        return not self.terms

    def __add__(self, other) -> "Lin":
        o = Lin.of(other)
        d = dict(self.terms)
        for k, a in o.terms:
            d[k] = d.get(k, 0) + a
        return Lin(self.const + o.const, tuple(sorted((k, a) for k, a in d.items() if a != 0)))

    __radd__ = __add__

    def __neg__(self) -> "Lin":
        return Lin(-self.const, tuple((k, -a) for k, a in self.terms))

    def __sub__(self, other) -> "Lin":
        return self + (-Lin.of(other))

    def __rsub__(self, other) -> "Lin":
        return Lin.of(other) - self

    def __mul__(self, c) -> "Lin":
        c = Fraction(c)
        if c == 0:
            return Lin()
        return Lin(self.const * c, tuple((k, a * c) for k, a in self.terms))

    __rmul__ = __mul__

    def coef(self, k: int) -> Fraction:
        for j, a in self.terms:
            if j == k:
                return a
        return Fraction(0)

    def subst(self, k: int, e: "Lin") -> "Lin":
        """This term with x_k replaced by ``e``."""
        a = self.coef(k)
        if a == 0:
            return self
        rest = Lin(self.const, tuple(t for t in self.terms if t[0] != k))
        return rest + e * a

    def value(self, point: dict) -> Fraction:
        return self.const + sum((a * point[k] for k, a in self.terms), Fraction(0))

    def normal_key(self) -> tuple:
        """(s, the term scaled by s so its first coefficient is 1): equal for positive multiples."""
        a = self.terms[0][1]
        s = 1 if a > 0 else -1
        e = self * (1 / a)
        return (s, e.const, e.terms)

    def variables(self) -> frozenset:
        return frozenset(k for k, _ in self.terms)


@dataclass(frozen=True)
class Con:
    """``lin op 0`` with op one of GT, GE, EQ."""

    lin: Lin
    op: str

    def holds(self, point: dict) -> bool:
        v = self.lin.value(point)
        return v > 0 if self.op == GT else v >= 0 if self.op == GE else v == 0

    def normal(self) -> "Con":
        """Scaled so the first coefficient is +-1 (an equality: +1), for deduplication."""
        if not self.lin.terms:
            return self
        a = self.lin.terms[0][1]
        s = abs(a) if self.op != EQ else a
        return Con(self.lin * (1 / s), self.op)


def gt(a, b) -> Con:
    return Con(Lin.of(a) - b, GT)


def ge(a, b) -> Con:
    return Con(Lin.of(a) - b, GE)


def eq(a, b) -> Con:
    return Con(Lin.of(a) - b, EQ)


_VARS: dict[int, z3.ArithRef] = {}


def zvar(k: int) -> z3.ArithRef:
    v = _VARS.get(k)
    if v is None:
        v = _VARS[k] = z3.Real(f"x{k}")
    return v


_LINS: dict = {}
_CONS: dict = {}


def _q(x: Fraction):
    return z3.RealVal(x.numerator) if x.denominator == 1 else z3.Q(x.numerator, x.denominator)


def zlin(e: Lin):
    got = _LINS.get(e)
    if got is None:
        parts = [_q(a) * zvar(k) if a != 1 else zvar(k) for k, a in e.terms]
        if e.const != 0 or not parts:
            parts.append(_q(e.const))
        got = parts[0] if len(parts) == 1 else z3.Sum(parts)
        if len(_LINS) > 200_000:
            _LINS.clear()
        _LINS[e] = got
    return got


def zcon(c: Con):
    got = _CONS.get(c)
    if got is None:
        e = zlin(c.lin)
        got = e > 0 if c.op == GT else e >= 0 if c.op == GE else e == 0
        if len(_CONS) > 200_000:
            _CONS.clear()
        _CONS[c] = got
    return got


_NOTS: dict = {}


def znot(c: Con):
    got = _NOTS.get(c)
    if got is None:
        e = zlin(c.lin)
        got = e <= 0 if c.op == GT else e < 0 if c.op == GE else e != 0
        if len(_NOTS) > 200_000:
            _NOTS.clear()
        _NOTS[c] = got
    return got


_POLY_NOTS: dict = {}


def zoutside(b: "Poly"):
    """The complement of ``b`` as one Z3 term (cached: a stored state is tested against every new one)."""
    got = _POLY_NOTS.get(b)
    if got is None:
        got = z3.Or(*[znot(c) for c in b.cons]) if b.cons else z3.BoolVal(False)
        if len(_POLY_NOTS) > 50_000:
            _POLY_NOTS.clear()
        _POLY_NOTS[b] = got
    return got


def frac(v) -> Fraction:
    """A Z3 rational value as a Fraction."""
    return Fraction(v.numerator_as_long(), v.denominator_as_long())


@dataclass(frozen=True)
class Poly:
    """A convex NNC polyhedron: the conjunction of ``cons``."""

    cons: tuple[Con, ...]

    def __and__(self, more) -> "Poly":
        extra = more.cons if isinstance(more, Poly) else tuple(more)
        seen = set(self.cons)
        out = list(self.cons)
        for c in extra:
            c = c.normal()
            if c.lin.is_const():
                if not c.holds({}):
                    return Poly((Con(Lin(Fraction(-1)), GE),))
                continue
            if c not in seen:
                seen.add(c)
                out.append(c)
        return Poly(tuple(out))

    def z3(self):
        return [zcon(c) for c in self.cons]

    def feasible(self) -> bool:
        s = z3.Solver()
        s.add(*self.z3())
        return s.check() == z3.sat

    def model(self, variables) -> dict | None:
        s = z3.Solver()
        s.add(*self.z3())
        if s.check() != z3.sat:
            return None
        m = s.model()
        return {k: frac(m.eval(zvar(k), model_completion=True)) for k in variables}

    def subst(self, k: int, e: Lin) -> "Poly":
        return Poly(()) & [Con(c.lin.subst(k, e), c.op) for c in self.cons]

    def eliminate(self, k: int) -> "Poly":
        """Exact projection that forgets x_k (Fourier-Motzkin; strict when either side is strict)."""
        for c in self.cons:
            if c.op == EQ and c.lin.coef(k) != 0:
                a = c.lin.coef(k)
                e = (c.lin - Lin.var(k) * a) * (-1 / a)  # x_k = e
                return Poly(()) & [Con(d.lin.subst(k, e), d.op) for d in self.cons if d is not c]
        lower, upper, rest = [], [], []
        for c in self.cons:
            a = c.lin.coef(k)
            (rest if a == 0 else lower if a > 0 else upper).append(c)
        out = list(rest)
        for lo in lower:
            for up in upper:
                # a x + p (op) 0 with a > 0 and -b x + q (op) 0 with b > 0  =>  b p + a q (op) 0
                a, b = lo.lin.coef(k), -up.lin.coef(k)
                comb = lo.lin * b + up.lin * a
                op = GT if GT in (lo.op, up.op) else GE
                out.append(Con(comb, op))
        return Poly(()) & out

    def simplified(self) -> "Poly":
        """The same set without the constraints the others entail (one Z3 call per constraint)."""
        keep = list(self.cons)
        s = z3.Solver()
        i = 0
        while i < len(keep):
            c = keep[i]
            others = keep[:i] + keep[i + 1:]
            s.push()
            s.add(*[zcon(d) for d in others])
            s.add(znot(c))
            redundant = s.check() == z3.unsat
            s.pop()
            if redundant:
                keep = others
            else:
                i += 1
        return Poly(tuple(keep))

    def holds(self, point: dict) -> bool:
        return all(c.holds(point) for c in self.cons)


TRUE = Poly(())


def included(a: Poly, bs) -> bool:
    """Whether ``a`` lies in the union of the polyhedra ``bs`` (unsat of a and not any b)."""
    s = z3.Solver()
    s.add(*a.z3())
    s.add(*[zoutside(b) for b in bs])
    return s.check() == z3.unsat
