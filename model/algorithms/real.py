"""An algorithm's decisions and the model's costs on real positions (exact fractions of a turn).

A configuration of the real circle is n distinct points of [0, 1) given as ``Fraction``s of a turn.
The model computes on tick grids, but none of the functions a decision calls (views, symmetry,
anchored costs and D*, classes, the paper's ``plan``, ``matching_cost``) walks the ticks: each is
O(n^2) integer arithmetic over the n positions and the side m/n (tests/test_simulate_real.py runs
them with ``range`` forbidden beyond n-sized loops).  So the decision on real positions is the
decision on the least integer grid that holds them, mapped back: scale by G = lcm(n, denominators),
decide on ``Ring(G, ...)``, divide by G.  That is exact for every grid-independent algorithm (its
decision on (k*C, k*m) is k times that on (C, m), ``Algorithm.grid_independent``), and only for
those: a grid-dependent one is refused.

Decisions are cached per configuration class (rotation and reflection), keyed by the canonical gap
sequence on the least grid the gaps need, and mapped onto the actual positions through the
isometry, as the explorer's ``CachedOracle`` does on ticks.
"""

from __future__ import annotations

from fractions import Fraction
from math import gcd, lcm

from model.algorithms.registry import ALGORITHMS, Algorithm
from model.costs import anchored_costs, d_star, matching_cost
from model.errors import InputError
from model.geometry import Ring
from model.symmetry import reflections, rotation_order

# (target, direction, polygon), all in fractions of a turn, in world coordinates
RealChoice = tuple[Fraction, int, tuple[Fraction, ...]]
ONE = Fraction(1)


def refuse_grid_dependent(alg: Algorithm) -> None:
    """InputError (one line) unless ``alg`` is a function of real positions."""
    if not alg.grid_independent:
        why = (alg.grid_bound if alg.table is not None or alg.name not in ALGORITHMS
               else "its decision on a finer grid is not the scaled decision")
        raise InputError(f"algorithm '{alg.name}' is grid-dependent ({why}), so it has no decision on real positions")


def least_grid(values, n: int) -> int:
    """The least tick count G, a multiple of n, on which every value (a fraction of a turn) is a tick."""
    return lcm(n, *(Fraction(v).denominator for v in values))


def scaled_ring(positions) -> Ring:
    """The configuration on its least grid (positions: distinct fractions of a turn in [0, 1))."""
    g = least_grid(positions, len(positions))
    return Ring(g, tuple(sorted(int(x * g) for x in positions)))


def _key(positions: tuple[Fraction, ...]):
    """(canonical gap tuple on the least grid of the gaps, sign, index of the robot canonical 0 sits on).

    The candidates are the 2n gap sequences read clockwise or counter-clockwise from a robot, as
    ``oracle.ring_canonical`` compares them; the key does not depend on where the class sits on the
    circle, so rotations by any real amount share it."""
    n = len(positions)
    g = least_grid(positions, n)
    ticks = [int(x * g) for x in positions]
    gaps = [(ticks[(i + 1) % n] - ticks[i]) % g for i in range(n)]
    h = gcd(g // n, *gaps)
    gaps = [x // h for x in gaps]
    g2 = gaps + gaps
    r2 = gaps[::-1] * 2
    best = None
    at = (1, 0)
    for i in range(n):
        cw = tuple(g2[i:i + n])
        j = (n - i) % n
        ccw = tuple(r2[j:j + n])
        if best is None or cw < best:
            best, at = cw, (1, i)
        if ccw < best:
            best, at = ccw, (-1, i)
    return best, at[0], at[1]


class RealDecisions:
    """Decisions and D* of ``alg`` on real positions, cached per configuration class.

    ``choices(positions)``: for each robot (positions sorted) the distinct decisions over the two
    frame orientations, None for a null move, as ``oracle.choices`` returns them on ticks.
    """

    def __init__(self, alg: Algorithm, max_exact: int = 50_000):
        refuse_grid_dependent(alg)
        self.alg = alg
        self._classes: dict = {}  # canonical gaps -> (per canonical robot choices, D*), in canonical turns
        self._exact: dict = {}  # sorted positions -> mapped choices
        self.max_exact = max_exact

    def _class(self, gaps: tuple[int, ...]):
        got = self._classes.get(gaps)
        if got is None:
            g = sum(gaps)
            pos = [0]
            for x in gaps[:-1]:
                pos.append(pos[-1] + x)
            ring = Ring(g, tuple(pos))
            per = []
            for k in range(ring.n):
                cs: list = []
                for o in (1, -1):
                    d = self.alg.look_circle(ring, k, o)
                    c = None if d is None else (Fraction(d.target, g), d.direction,
                                                tuple(Fraction(v, g) for v in d.polygon))
                    if c not in cs:
                        cs.append(c)
                per.append(tuple(cs))
            got = self._classes[gaps] = (tuple(per), Fraction(d_star(ring), g))
        return got

    def choices(self, positions: tuple[Fraction, ...]) -> tuple[tuple[RealChoice | None, ...], ...]:
        """Every robot's distinct decisions; ``positions`` sorted, distinct, in [0, 1)."""
        got = self._exact.get(positions)
        if got is not None:
            return got
        gaps, sign, i = _key(positions)
        per, _ = self._class(gaps)
        n = len(positions)
        p0 = positions[i]
        out: list = [None] * n
        for k, cs in enumerate(per):
            mapped = []
            for c in cs:
                if c is None:
                    mapped.append(None)
                    continue
                t, d, poly = c
                mapped.append(((p0 + sign * t) % ONE, sign * d, tuple(sorted((p0 + sign * v) % ONE for v in poly))))
            out[(i + sign * k) % n] = tuple(mapped)
        got = tuple(out)
        if len(self._exact) >= self.max_exact:
            self._exact.clear()
        self._exact[positions] = got
        return got

    def d_star(self, positions: tuple[Fraction, ...]) -> Fraction:
        """D* in turns (``costs.d_star`` on the least grid); ``positions`` sorted."""
        return self._class(_key(positions)[0])[1]


def is_uniform(positions) -> bool:
    """Whether the sorted ``positions`` are a regular n-gon."""
    n = len(positions)
    side = Fraction(1, n)
    return all((positions[(i + 1) % n] - positions[i]) % ONE == side for i in range(n))


def real_matching_cost(start, final) -> Fraction:
    """``costs.matching_cost`` of two configurations in turns, on their common least grid."""
    g = least_grid(tuple(start) + tuple(final), len(start))
    return Fraction(matching_cost([int(x * g) for x in start], [int(x * g) for x in final], g), g)


def real_anchored_costs(positions) -> tuple[Fraction, ...]:
    """D_{r_i} for every robot, in turns (``costs.anchored_costs`` on the least grid)."""
    ring = scaled_ring(positions)
    return tuple(Fraction(c, ring.ticks) for c in anchored_costs(ring))


def is_symmetric(positions) -> bool:
    """Whether the configuration has a line of symmetry or a rotational symmetry."""
    ring = scaled_ring(positions)
    return bool(reflections(ring)) or rotation_order(ring) > 1
