"""Configuration views (the paper's "Configuration view" paragraph).

The paper defines the clockwise view of r_i as the angles at which the other
robots are met when the radius through r_i turns clockwise, starting with 0
for r_i itself; the view is the lexicographic minimum of the clockwise and
counter-clockwise views.  Angles here are tick counts.
"""

from __future__ import annotations

from model.geometry import Ring


def view_plus(ring: Ring, i: int) -> tuple[int, ...]:
    """V+(r_i): clockwise angles from r_i to r_i, r_{i+1}, ..., r_{i+n-1}."""
    # positions are sorted ticks of [0, m): the robots after r_i, then those before it one turn on
    p, m = ring.positions, ring.ticks
    pi = p[i]
    return tuple(x - pi for x in p[i:]) + tuple(x + m - pi for x in p[:i])


def view_minus(ring: Ring, i: int) -> tuple[int, ...]:
    """V-(r_i): counter-clockwise angles from r_i to r_i, r_{i-1}, ..., r_{i-n+1}."""
    p, m = ring.positions, ring.ticks
    pi = p[i]
    return tuple(pi - x for x in p[i::-1]) + tuple(pi + m - x for x in p[:i:-1])


def view(ring: Ring, i: int) -> tuple[int, ...]:
    """V(r_i) = min(V+(r_i), V-(r_i)), lexicographically (the paper's view)."""
    return min(view_plus(ring, i), view_minus(ring, i))


def views(ring: Ring) -> tuple[tuple[int, ...], ...]:
    return tuple(view(ring, i) for i in range(ring.n))


def order_by_view(ring: Ring) -> tuple[int, ...]:
    """Robots sorted by view, smallest first (Observation obs:asymmetric-ordering).

    In an asymmetric configuration all views differ, so this is the paper's
    total order.  In a symmetric one, robots with equal views (images of each
    other under a symmetry) are left in index order; callers that need the
    paper's order must check asymmetry first.
    """
    vs = views(ring)
    return tuple(sorted(range(ring.n), key=lambda i: (vs[i], i)))
