"""Independent brute-force reference for the tests of ``model``.

Everything here is computed from the most direct reading of the paper's
definitions, with loops over every candidate instead of the shortcuts the
model takes.  It deliberately imports nothing from ``model`` except
``model.geometry.Ring`` (the input value), so that an error in
``model.costs``, ``model.symmetry``, ``model.classes`` or ``model.views``
cannot be copied here.

Conventions (the same as the model's docstrings, which the paper leaves
implicit): positions are ticks ``0 <= x < m``, clockwise is increasing ticks,
robot ``i`` is the i-th robot clockwise from tick 0, a reflection is
``x -> c - x (mod m)`` and robot ``x`` lies on its axis iff ``2x = c (mod m)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from itertools import permutations

from model.geometry import Ring


def arc(a, b, m):
    """Length of the shorter arc between a and b (ints or Fractions)."""
    d = (b - a) % m
    return min(d, m - d)


def robots(ring: Ring) -> list[int]:
    """Positions in clockwise order from tick 0 (does not trust Ring's sorting)."""
    return sorted(ring.positions)


def anchored_cost(m: int, pos: list[int], i: int) -> int:
    """D_{r_i}: robot i stays, robot i+k (cyclically) goes to p_i + k*m/n."""
    n = len(pos)
    total = 0
    for k in range(n):
        x = pos[(i + k) % n]
        target = pos[i] + Fraction(k * m, n)
        total += arc(x, target, m)
    assert total.denominator == 1  # m/n is whole for a Ring
    return int(total)


def anchored_costs(ring: Ring) -> list[int]:
    pos = robots(ring)
    return [anchored_cost(ring.ticks, pos, i) for i in range(len(pos))]


def d_star(ring: Ring) -> int:
    return min(anchored_costs(ring))


def extremal_positions(ring: Ring) -> list[int]:
    costs = anchored_costs(ring)
    best = min(costs)
    pos = robots(ring)
    return sorted(pos[i] for i, c in enumerate(costs) if c == best)


def polygon(m: int, n: int, theta) -> tuple:
    """Sorted vertices of the regular n-gon with a vertex at theta."""
    verts = [(theta + Fraction(j * m, n)) % m for j in range(n)]
    return tuple(sorted(int(v) if Fraction(v).denominator == 1 else Fraction(v) for v in verts))


def optimal_polygons(ring: Ring) -> list[tuple]:
    n, m = ring.n, ring.ticks
    return sorted({polygon(m, n, x) for x in extremal_positions(ring)})


def reflections(ring: Ring) -> list[int]:
    """Every c in [0, m) with {c - x mod m} equal to the set of positions."""
    m, s = ring.ticks, set(ring.positions)
    return [c for c in range(m) if {(c - x) % m for x in s} == s]


def rotations(ring: Ring) -> list[int]:
    """Every r in [0, m) with {x + r mod m} equal to the set of positions (0 included)."""
    m, s = ring.ticks, set(ring.positions)
    return [r for r in range(m) if {(x + r) % m for x in s} == s]


def on_axis(x: int, c: int, m: int) -> bool:
    return (2 * x - c) % m == 0


def class_of(ring: Ring) -> str:
    """The paper's I1..I6 ("Partitioning of Initial Configurations")."""
    m = ring.ticks
    lines = reflections(ring)
    w = len(rotations(ring))
    ext = extremal_positions(ring)
    if not lines and w == 1:
        return "I1"
    if not lines:
        return "I4"
    ext_on_some_line = any(on_axis(x, c, m) for c in lines for x in ext)
    if len(lines) == 1:
        return "I2" if ext_on_some_line else "I3"
    return "I5" if ext_on_some_line else "I6"


def subclass_of(ring: Ring) -> str:
    cls = class_of(ring)
    if cls != "I1":
        return cls
    return "I1'" if len(extremal_positions(ring)) == 1 else "I1''"


def uniform(ring: Ring) -> bool:
    m, n = ring.ticks, ring.n
    return set(ring.positions) == set(polygon(m, n, ring.positions[0]))


def matching_cost(positions, vertices, m):
    """Cheapest bijection robots -> vertices over ALL n! bijections (itertools.permutations).

    Computed in half ticks (every coordinate doubled) so that the inner loop
    adds ints; the result is exact (an int, or a Fraction for half ticks).
    """
    m2 = 2 * m
    ps = [int(2 * Fraction(x)) for x in positions]
    vs = [2 * Fraction(v) for v in vertices]
    if any(v.denominator != 1 for v in vs):
        raise ValueError("vertices must lie on the half-tick grid")
    vs = [int(v) for v in vs]
    rows = [[min((v - x) % m2, (x - v) % m2) for v in vs] for x in ps]
    idx = range(len(ps))
    best = min(sum(rows[i][perm[i]] for i in idx) for perm in permutations(range(len(vs))))
    return Fraction(best, 2) if best % 2 else best // 2


def invariant(vertices, ring: Ring) -> bool:
    """Is the vertex set mapped onto itself by every rotation and reflection of the robots?"""
    m = ring.ticks
    vs = set(Fraction(v) for v in vertices)
    for r in rotations(ring):
        if {(v + r) % m for v in vs} != vs:
            return False
    for c in reflections(ring):
        if {(c - v) % m for v in vs} != vs:
            return False
    return True


def invariant_optimal_polygons(ring: Ring) -> list[tuple]:
    """Polygons at any rotation theta = k/2 (half-tick grid) that are invariant
    under the whole symmetry group and whose best matching costs D*."""
    m, n = ring.ticks, ring.n
    best = d_star(ring)
    out = set()
    for k in range(2 * m // n):  # theta in [0, m/n) on the half-tick grid: every n-gon once
        verts = polygon(m, n, Fraction(k, 2))
        if not invariant(verts, ring):
            continue
        if matching_cost(ring.positions, verts, m) == best:
            out.add(verts)
    return sorted(out)


def has_invariant_optimal_polygon(ring: Ring) -> bool:
    """Some polygon on the half-tick grid is invariant and optimal (stops at the first)."""
    m, n = ring.ticks, ring.n
    best = d_star(ring)
    return any(invariant(v, ring) and matching_cost(ring.positions, v, m) == best
               for v in (polygon(m, n, Fraction(k, 2)) for k in range(2 * m // n)))


def global_optimum(ring: Ring) -> int:
    """Min over every rotation of the n-gon on the tick grid and every bijection.

    Assumes neither Result r-02 nor r-2.  The tick grid is enough: as a
    function of theta the cost of a fixed bijection is piecewise linear, and
    its only convex kinks are where a robot sits on a vertex (theta a whole
    tick); the minimum over bijections is therefore attained at such a
    theta.  ``global_optimum_half`` checks this on the finer grid."""
    m, n = ring.ticks, ring.n
    best = None
    for theta in range(m // n):
        c = matching_cost(ring.positions, polygon(m, n, theta), m)
        if best is None or c < best:
            best = c
    return int(best)


def global_optimum_half(ring: Ring) -> Fraction:
    """As global_optimum, on the half-tick grid."""
    m, n = ring.ticks, ring.n
    return min(matching_cost(ring.positions, polygon(m, n, Fraction(k, 2)), m) for k in range(2 * m // n))


@dataclass(frozen=True)
class Report:
    ticks: int
    n: int
    positions: tuple
    cls: str
    subclass: str
    d_star: int
    extremal: tuple
    optimal_polygons: tuple
    reflections: tuple
    rotation_order: int
    uniform: bool
    invariant_optimal_polygons: tuple
    has_invariant_optimal_polygon: bool


def report(ring: Ring) -> Report:
    inv = tuple(invariant_optimal_polygons(ring))
    return Report(
        ticks=ring.ticks,
        n=ring.n,
        positions=tuple(robots(ring)),
        cls=class_of(ring),
        subclass=subclass_of(ring),
        d_star=d_star(ring),
        extremal=tuple(extremal_positions(ring)),
        optimal_polygons=tuple(optimal_polygons(ring)),
        reflections=tuple(reflections(ring)),
        rotation_order=len(rotations(ring)),
        uniform=uniform(ring),
        invariant_optimal_polygons=inv,
        has_invariant_optimal_polygon=bool(inv),
    )
