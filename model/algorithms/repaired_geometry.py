"""The geometry ``repaired_real`` needs, on real positions: exact fractions of a turn, no ticks.

A configuration is a sorted tuple of n distinct ``Fraction``s in [0, 1); a regular n-gon is its offset
theta in [0, 1/n) (vertices theta + k/n).  Every function here is O(n^2) or O(n^3) arithmetic on the n
positions, whatever their denominators.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction

ONE = Fraction(1)
HALF = Fraction(1, 2)


@dataclass(frozen=True)
class Sym:
    """The isometry x -> sign * x + shift (mod 1): a rotation (sign 1) or a reflection (sign -1)."""

    sign: int
    shift: Fraction

    def apply(self, x: Fraction) -> Fraction:
        return (self.sign * x + self.shift) % ONE


def dist(a: Fraction, b: Fraction) -> Fraction:
    x = (a - b) % ONE
    return min(x, ONE - x)


def moved(pos, j: int, y: Fraction) -> tuple[Fraction, ...]:
    """``pos`` with robot j at y (not re-sorted: indices keep naming the same robots)."""
    return tuple(pos[:j]) + (y,) + tuple(pos[j + 1:])


def vertices(theta: Fraction, n: int) -> tuple[Fraction, ...]:
    return tuple(sorted((theta + Fraction(k, n)) % ONE for k in range(n)))


def _shift_costs(pos, theta: Fraction) -> tuple[Fraction, ...]:
    """The cost of each order-keeping assignment (robot i -> vertex i + s): the optimal assignment is
    one of them (``proofs.encoding`` argues it)."""
    return _shift_costs_sorted(tuple(sorted(pos)), theta)


@functools.lru_cache(maxsize=1 << 16)
def _shift_costs_sorted(ps, theta: Fraction) -> tuple[Fraction, ...]:
    # the rule asks for the same costs over and over (every robot, direction and lookahead)
    n = len(ps)
    vs = vertices(theta, n)
    return tuple(sum(dist(ps[j], vs[(j + s) % n]) for j in range(n)) for s in range(n))


def cost(pos, theta: Fraction) -> Fraction:
    """The least total arc distance from the robots to the polygon ``theta``."""
    return min(_shift_costs(pos, theta))


def anchored_offsets(pos) -> tuple[Fraction, ...]:
    """The offsets of the polygons through a robot or through a robot's antipode: the breakpoints of
    every assignment's cost as a function of theta (each term is a tent with its kinks there), so the
    cost is concave between two consecutive ones and D* is attained at one of them."""
    n = len(pos)
    side = Fraction(1, n)
    return tuple(sorted({x % side for x in pos} | {(x + HALF) % side for x in pos}))


def d_star(pos) -> Fraction:
    return min(cost(pos, a) for a in anchored_offsets(pos))


def optimal_set(pos, best: Fraction):
    """The exact set of optimal offsets: (points, flat intervals (lo, hi), hi possibly beyond 1/n).

    Between two consecutive anchored offsets the cost is concave, so it attains its minimum D* inside
    only if it is constant there, which its midpoint tells."""
    n = len(pos)
    side = Fraction(1, n)
    a = list(anchored_offsets(pos))
    pts = tuple(q for q in a if cost(pos, q) == best)
    ivs = []
    for i, lo in enumerate(a):
        hi = a[i + 1] if i + 1 < len(a) else a[0] + side
        if hi > lo and cost(pos, ((lo + hi) / 2) % side) == best:
            ivs.append((lo, hi))
    return pts, tuple(ivs)


def rate(pos, j: int, d: int, theta: Fraction) -> int:
    """The one-sided derivative of the cost of ``theta`` as robot j (of sorted ``pos``) starts moving in
    direction d: -1 when some optimal assignment sends it along the shorter arc that way towards its
    vertex (the derivative of a minimum is the least derivative among the terms that attain it)."""
    ps = list(pos)
    n = len(ps)
    vs = vertices(theta, n)
    cs = _shift_costs(ps, theta)
    best = min(cs)
    for s, c in enumerate(cs):
        if c == best:
            f = (d * (vs[(j + s) % n] - ps[j])) % ONE
            if 0 < f <= HALF:
                return -1
    return 1


def symmetries(pos) -> tuple[Sym, ...]:
    """Every isometry mapping the configuration onto itself, the identity first."""
    return _symmetries_sorted(tuple(sorted(pos)))


@functools.lru_cache(maxsize=1 << 16)
def _symmetries_sorted(ps) -> tuple[Sym, ...]:
    s0 = set(ps)
    out = [Sym(1, Fraction(0))]
    for q in ps[1:]:
        r = (q - ps[0]) % ONE
        if {(x + r) % ONE for x in ps} == s0:
            out.append(Sym(1, r))
    for q in ps:
        s = (ps[0] + q) % ONE
        if {(s - x) % ONE for x in ps} == s0:
            out.append(Sym(-1, s))
    return tuple(out)


def is_invariant(theta: Fraction, group, n: int) -> bool:
    """Whether every symmetry of ``group`` maps the polygon ``theta`` onto itself (a rotation of the
    configuration is a multiple of 1/n, its rotation order dividing n)."""
    for g in group:
        x = g.shift if g.sign == 1 else g.shift - 2 * theta
        if (x * n).denominator != 1:
            return False
    return True


def invariant_offsets(g: Sym, n: int) -> tuple[Fraction, ...]:
    """The polygons a reflection x -> s - x maps onto themselves: 2 theta = s (mod 1/n)."""
    if g.sign == 1:
        return ()
    side = Fraction(1, n)
    h = g.shift / 2
    return tuple(sorted({h % side, (h + side / 2) % side}))


def view_plus(pos, i: int, o: int) -> tuple[Fraction, ...]:
    """The angles from robot i to the robots met turning in direction o (the paper's V+ / V-)."""
    n = len(pos)
    return tuple((o * (pos[(i + o * k) % n] - pos[i])) % ONE for k in range(n))


def view(pos, i: int) -> tuple[Fraction, ...]:
    return min(view_plus(pos, i, 1), view_plus(pos, i, -1))


def canonical_rotation(pos):
    """(the configuration rotated to put the robot of least clockwise view at 0, that robot's position,
    its index): plans are rotation-equivariant, so rotations share one."""
    n = len(pos)
    i0 = min(range(n), key=lambda i: view_plus(pos, i, 1))
    return view_plus(pos, i0, 1), pos[i0], i0


def cost_end_of_full_rate(pos, movers: dict[int, int], theta: Fraction, c: Fraction) -> Fraction:
    """The sup of t such that moving every robot r of ``movers`` by t in direction movers[r] keeps the
    robots apart and raises the cost of ``theta`` from ``c`` at the full rate, one per mover.

    The cost is len(movers)-Lipschitz along the move, so the full rate holds on [0, T] for the T where
    some assignment first drops below c + k t; each assignment is linear between the points where a
    mover meets a vertex or its antipode, so T is found piece by piece, exactly."""
    n = len(pos)
    k = len(movers)
    limit = ONE
    for r, e in movers.items():
        gap, q = min(((e * (pos[q] - pos[r])) % ONE, q) for q in range(n) if q != r)
        if q not in movers:
            limit = min(limit, gap)
        elif movers[q] == -e:
            limit = min(limit, gap / 2)
    vs = vertices(theta, n)
    breaks = {Fraction(0), limit}
    for r, e in movers.items():
        for v in vs:
            for h in (0, HALF):
                t = (e * (v + h - pos[r])) % ONE
                if 0 < t < limit:
                    breaks.add(t)
    bs = sorted(breaks)

    def excess(s: int, t: Fraction) -> Fraction:
        return sum(dist(pos[j] + movers.get(j, 0) * t, vs[(j + s) % n]) for j in range(n)) - c - k * t

    for b0, b1 in zip(bs, bs[1:]):
        first = None
        for s in range(n):
            g0, g1 = excess(s, b0), excess(s, b1)
            if g0 < 0:
                t = b0
            elif g1 < 0:
                t = b0 + (b1 - b0) * g0 / (g0 - g1)
            else:
                continue
            first = t if first is None else min(first, t)
        if first is not None:
            return first
    return limit
