"""Every start of n robots decided region by region: the simplex of gaps cut by symmetry and by the first decisions.

Why one search over the whole simplex does not end (measured, docs/continuous.md): the start gaps a_k are
kept in every state, so the all-idle mode alone collects one polyhedron per (start piece, history), and each
new state is tested for inclusion in the union of all of them.  Two cuts make each search small:

1. Symmetry.  The robots are anonymous, share no chirality (both frame orientations are explored) and the
   properties are invariant under rotation and reflection of the circle, so the executions from a rotated
   or reflected start are the rotated or reflected executions.  Every gap vector is, up to rotation and
   reversal, in ``fundamental(n)``: a_0 is a largest gap and a_1 >= a_{n-1} (a reversal keeps a_0 first
   and swaps a_1 with a_{n-1}).  Its boundaries are kept (closed), so the starts with a tie are covered.
2. The first decisions.  The path oracle cuts the fundamental region into the pieces on which every
   robot's decision in both frames at the start is one affine move (or none).  Each piece is a convex
   polyhedron over the gaps and is searched on its own; the pieces partition the region, so the union of
   the searches is the search from the region.

A region's verdicts are those of its own search (``symbolic_verdicts.decide``), its Look-cycle check
included; the verdict of every start is that of the region its canonical gaps lie in.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from fractions import Fraction
from math import gcd, lcm

from model.verdicts import Verdict
from scheduler_explorer.symbolic import symbolic_decision as sd
from scheduler_explorer.symbolic.symbolic_linear import EQ, GE, GT, Con, Lin, Poly, ge
from scheduler_explorer.symbolic.symbolic_paths import pieces
from scheduler_explorer.symbolic.symbolic_search import Vars, simplex


def fundamental(n: int) -> Poly:
    """The starts up to rotation and reflection: a_0 >= every a_k, a_1 >= a_{n-1}, on the simplex of gaps."""
    v = Vars(n)
    a = [Lin.var(v.a(k)) for k in range(n)]
    return Poly(()) & simplex(v, v.a) + [ge(a[0], a[k]) for k in range(1, n)] + [ge(a[1], a[n - 1])]


def canonical_gaps(gaps) -> tuple:
    """A rotation or reversal of ``gaps`` that lies in ``fundamental`` (the first such, in a fixed order)."""
    g = tuple(Fraction(x) for x in gaps)
    n = len(g)
    for seq in (g, tuple(reversed(g))):
        for k in range(n):
            r = seq[k:] + seq[:k]
            if r[0] == max(r) and r[1] >= r[n - 1]:
                return r
    raise AssertionError("no rotation or reversal is canonical")  # a largest gap always starts one


def start_view(v: Vars, i: int, o: int) -> list:
    """Robot i's view at the start (current gaps = start gaps), as terms in the start gaps."""
    p, acc = [Lin()], Lin()
    for k in range(v.n - 1):
        acc = acc + Lin.var(v.a(i + k) if o == 1 else v.a(i - 1 - k))
        p.append(acc)
    return p


def first_decisions(v: Vars):
    """K -> per (robot, frame orientation) the start decision's (direction, routine), or None."""
    def f(K):
        out = []
        for i in range(v.n):
            for o in (1, -1):
                mv = sd.decide(K, start_view(v, i, o))
                out.append(None if mv is None else (mv.direction, mv.routine))
        return tuple(out)
    return f


@dataclass(frozen=True)
class Region:
    poly: Poly  # over the start gaps a_k
    first: tuple  # the start decisions on it (``first_decisions``)
    dimension: int  # of the region (n - 1 less its equalities)


def split(n: int, region: Poly | None = None, stats: dict | None = None) -> list[Region]:
    """The pieces of ``region`` (default: ``fundamental(n)``) on which the start decisions are one affine move each."""
    v = Vars(n)
    region = fundamental(n) if region is None else region
    out = []
    for pc in pieces(first_decisions(v), region, stats):
        cond = (region & pc.cond).simplified()
        out.append(Region(cond, pc.result, dimension(cond, [v.a(k) for k in range(n)])))
    # the lower-dimensional pieces (ties) first: they are small searches and often the delicate ones
    return sorted(out, key=lambda r: r.dimension)


def dimension(poly: Poly, variables) -> int:
    """The dimension of a non-empty polyhedron: the variables less the rank of its equalities, the implicit
    ones included (an inequality that cannot hold strictly is an equality)."""
    rows = []
    for c in poly.cons:
        if c.op == EQ or not (poly & [Con(c.lin, GT)]).feasible():
            rows.append([c.lin.coef(k) for k in variables])
    return len(variables) - _rank(rows)


def _rank(rows) -> int:
    rows = [list(r) for r in rows]
    rank, col = 0, 0
    while rank < len(rows) and col < len(rows[0]):
        piv = next((i for i in range(rank, len(rows)) if rows[i][col] != 0), None)
        if piv is None:
            col += 1
            continue
        rows[rank], rows[piv] = rows[piv], rows[rank]
        for i in range(len(rows)):
            if i != rank and rows[i][col] != 0:
                f = rows[i][col] / rows[rank][col]
                rows[i] = [x - f * y for x, y in zip(rows[i], rows[rank])]
        rank, col = rank + 1, col + 1
    return rank


@dataclass(frozen=True)
class RegionVerdict:
    region: Region
    result: object  # ``symbolic_verdicts.ContinuousResult``
    seconds: float

    @property
    def verdicts(self) -> dict:
        return self.result.verdicts


def combine(verdicts) -> Verdict:
    """The verdict of a union of regions: REFUTED if one is, HOLDS if every one does, else UNKNOWN."""
    vs = list(verdicts)
    if Verdict.REFUTED in vs:
        return Verdict.REFUTED
    return Verdict.HOLDS if vs and all(x is Verdict.HOLDS for x in vs) else Verdict.UNKNOWN


def decide_regions(alg, n: int, seconds_per_region: float | None = None, max_states: int = 5_000,
                   table=None, regions: list[Region] | None = None, progress=None) -> list[RegionVerdict]:
    """Each region decided by its own search; ``table``: shared decision pieces (``GlobalPieces``) or None."""
    from scheduler_explorer.symbolic.symbolic_verdicts import decide

    out = []
    for k, reg in enumerate(split(n) if regions is None else regions):
        t = time.perf_counter()
        res = decide(alg, n, reg.poly, f"region {k + 1}", max_states=max_states, seconds=seconds_per_region,
                     table=table)
        out.append(RegionVerdict(reg, res, time.perf_counter() - t))
        if progress is not None:
            progress(out[-1])
    return out


def region_of(regions, gaps) -> int:
    """The index of the region holding the canonical form of ``gaps`` (the regions partition the domain)."""
    v = Vars(len(gaps))
    point = {v.a(k): x for k, x in enumerate(canonical_gaps(gaps))}
    hits = [k for k, r in enumerate(regions) if r.poly.holds(point)]
    if len(hits) != 1:
        raise AssertionError(f"the canonical gaps {point} lie in {len(hits)} regions, not one")
    return hits[0]


def _side(terms) -> str:
    return " + ".join(f"a{k}" if a == 1 else f"{a}*a{k}" for k, a in terms) or "0"


def con_text(c, n: int) -> str:
    """One constraint over the start gaps, homogeneous (a constant c is c times the sum of the gaps, one turn, so
    the text is the same in ticks as in turns), integer coefficients, positive on both sides: "a0 > a1 + a2"."""
    v = Vars(n)
    coef = {k: c.lin.coef(v.a(k)) + c.lin.const for k in range(n)}
    scale = lcm(*(x.denominator for x in coef.values()))
    ints = {k: int(x * scale) for k, x in coef.items()}
    g = gcd(*ints.values()) or 1
    ints = {k: x // g for k, x in ints.items()}
    pos = [(k, x) for k, x in ints.items() if x > 0]
    neg = [(k, -x) for k, x in ints.items() if x < 0]
    if not pos:
        return f"0 {'<' if c.op == GT else '<=' if c.op == GE else '='} {_side(neg)}"
    return f"{_side(pos)} {'>' if c.op == GT else '>=' if c.op == GE else '='} {_side(neg)}"


def region_text(poly: Poly, n: int) -> str:
    """A region as its constraints over the start gaps a0..a(n-1); the simplex's sum (one turn) is left implicit."""
    v = Vars(n)
    whole = Con(sum((Lin.var(v.a(k)) for k in range(n)), Lin()) - 1, EQ).normal()
    return ", ".join(con_text(c, n) for c in poly.cons if c.normal() != whole) or "every start"
