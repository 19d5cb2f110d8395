"""Anchored costs, the min-sum optimum D*, extremal robots and optimal polygons.

Two independent computations live here on purpose:

* the paper's: ``anchored_cost`` is D_{r_i} of Result r-2 (robot i stays, the
  others go, in cyclic order, to the consecutive vertices of the n-gon through
  r_i), ``d_star`` is their minimum and ``extremal`` the robots attaining it;
* a brute force that assumes neither Result r-02 nor r-2: every rotation of
  the n-gon on a grid and every bijection robots -> vertices.

The tests and ``proofs`` compare them.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import permutations

from model.geometry import Ring, Transform, arc_dist


def anchored_targets(ring: Ring, i: int) -> tuple[int, ...]:
    """Destinations of Result r-2's assignment fixing r_i: robot i+k goes to p_i + k*m/n."""
    p, m, n, s = ring.positions, ring.ticks, ring.n, ring.side
    out = [0] * n
    for k in range(n):
        out[(i + k) % n] = (p[i] + k * s) % m
    return tuple(out)


def anchored_cost(ring: Ring, i: int) -> int:
    """D_{r_i} (Result r-2): total arc distance of the assignment that fixes r_i."""
    return _anchored_cost(ring.positions, ring.ticks, ring.side, i)


def _anchored_cost(p: tuple[int, ...], m: int, s: int, i: int) -> int:
    # anchored_targets and arc_dist inlined: every decision of every loop computes this for each robot,
    # and it was the model's hottest function (tests/test_costs_props.py holds it to tests/brute.py's independent form)
    n, pi, half, tot = len(p), p[i], m // 2, 0
    for k in range(n):
        d = (p[(i + k) % n] - pi - k * s) % m
        tot += d if d <= half else m - d
    return tot


def anchored_costs(ring: Ring) -> tuple[int, ...]:
    p, m, s = ring.positions, ring.ticks, ring.side
    return tuple(_anchored_cost(p, m, s, i) for i in range(len(p)))


def d_star(ring: Ring) -> int:
    """D* = min_i D_{r_i}, the optimum according to Results r-02 and r-2."""
    return min(anchored_costs(ring))


def extremal(ring: Ring) -> tuple[int, ...]:
    """E': indices of the extremal robots (those whose anchored cost is D*)."""
    costs = anchored_costs(ring)
    best = min(costs)
    return tuple(i for i, c in enumerate(costs) if c == best)


def polygon_through(ring: Ring, x) -> tuple:
    """Sorted vertex tuple of the regular n-gon with a vertex at ``x``."""
    m, n = ring.ticks, ring.n
    step = Fraction(m, n) if isinstance(x, Fraction) else ring.side
    return tuple(sorted((x + k * step) % m for k in range(n)))


def optimal_polygons(ring: Ring) -> tuple[tuple[int, ...], ...]:
    """Distinct vertex sets N_e for the extremal robots e, sorted."""
    return tuple(sorted({polygon_through(ring, ring.positions[e]) for e in extremal(ring)}))


def matching_cost(positions, vertices, m) -> Fraction | int:
    """Cheapest bijection robots -> vertices in arc distance, over cyclic shifts.

    Both lists sorted; an optimal matching on a circle keeps the cyclic order
    (uncrossing two crossing arcs never costs more), so the n cyclic shifts
    suffice.  ``brute_matching_cost`` checks this against every bijection.
    """
    n = len(positions)
    ps, vs = sorted(positions), sorted(vertices)
    # arc_dist inlined: the loops call this for every goal state they reach
    best = None
    for s in range(n):
        tot = 0
        for j in range(n):
            d = (vs[(j + s) % n] - ps[j]) % m
            tot += d if d <= m - d else m - d
        if best is None or tot < best:
            best = tot
    return best


def brute_matching_cost(positions, vertices, m):
    """Cheapest bijection robots -> vertices, trying all n! bijections."""
    return min(sum(arc_dist(x, v, m) for x, v in zip(positions, perm)) for perm in permutations(vertices))


def brute_force_optimum(ring: Ring, grid: int = 1) -> tuple[Fraction, tuple[Fraction, ...]]:
    """Global min-sum optimum over every n-gon rotation on a grid and every bijection.

    Rotations are ``theta = k / grid`` ticks for ``0 <= theta < m/n``; ``grid=1``
    is the tick grid, ``grid=2`` the half-tick grid.  Returns the optimum and
    the optimal rotations.  Exponential in n (n! bijections): for tests and for
    ``verify classify``'s independent check, n <= 7.
    """
    m, n = ring.ticks, ring.n
    step = Fraction(m, n)
    best = None
    argbest: list[Fraction] = []
    for k in range(grid * m // n):
        theta = Fraction(k, grid)
        verts = [theta + j * step for j in range(n)]
        c = brute_matching_cost(ring.positions, verts, m)
        if best is None or c < best:
            best, argbest = c, [theta]
        elif c == best:
            argbest.append(theta)
    return Fraction(best), tuple(argbest)


def is_invariant(vertices, group: tuple[Transform, ...], m: int) -> bool:
    vs = set(vertices)
    return all({(g.sign * v + g.shift) % m for v in vs} == vs for g in group)


def invariant_optimal_polygons(ring: Ring, group: tuple[Transform, ...]) -> tuple[tuple, ...]:
    """Optimal polygons (cost D*) invariant under every element of ``group``.

    Any rotation of the n-gon is considered, not only those through a robot:
    when the cost is flat between two anchored polygons, a polygon in between
    may be both optimal and invariant, and then a symmetric start is solvable
    (a mirror pair can meet it half way).  With a reflection ``x -> c - x`` in
    the group an invariant polygon has a vertex at ``c/2 + k m/(2n)``, so the
    candidates are finite and may sit on half ticks (returned as Fractions).
    Without reflections every rotation of the ring that maps the robots onto
    themselves is a multiple of m/w with w | n, so it fixes every n-gon: the
    invariant optimal polygons are then the optimal polygons through robots
    (the cost is piecewise linear in the rotation, and a flat optimal stretch
    ends at polygons through robots).
    """
    m, n = ring.ticks, ring.n
    refl = [g for g in group if g.sign == -1]
    if not refl:
        return optimal_polygons(ring)
    # In doubled ticks, where the half ticks are integers: exact without Fractions, which made this
    # most of ``classify``'s time.  A candidate vertex c/2 + k m/(2n) is c + k m/n there.
    mm, c, side = 2 * m, refl[0].shift, ring.side
    ps = [2 * x for x in ring.positions]
    best2 = 2 * d_star(ring)
    out = set()
    for k in range(2 * n):
        x = (c + k * side) % mm
        verts = sorted((x + j * 2 * side) % mm for j in range(n))
        vs = set(verts)
        if not all({(g.sign * v + 2 * g.shift) % mm for v in verts} == vs for g in group):
            continue
        if matching_cost(ps, verts, mm) == best2:
            out.add(tuple(v // 2 if v % 2 == 0 else Fraction(v, 2) for v in verts))
    return tuple(sorted(out))
