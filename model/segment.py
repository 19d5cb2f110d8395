"""The line-segment setting of Section 3 (Result r-1, Observation obs-endpoint-invariant)."""

from __future__ import annotations

from itertools import permutations

from model.geometry import Segment


def targets(seg: Segment) -> tuple[int, ...]:
    """x_i* = (2i - 1) m / (2n) for i = 1..n (Result r-1 scaled to [0, m])."""
    m, n = seg.length, seg.n
    return tuple((2 * i - 1) * m // (2 * n) for i in range(1, n + 1))


def assignment(seg: Segment) -> tuple[int, ...]:
    """The i-th robot from endpoint a goes to x_i* (order-preserving assignment)."""
    return targets(seg)


def assignment_from_b(seg: Segment) -> tuple[int, ...]:
    """The same rule with robots ordered from endpoint b (obs-endpoint-invariant)."""
    m = seg.length
    mirrored = seg.mirror()
    # Robot k from b is robot n-1-k from a; map its target back.
    back = [m - t for t in assignment(mirrored)]
    return tuple(reversed(back))


def cost(seg: Segment) -> int:
    return sum(abs(x - t) for x, t in zip(seg.positions, assignment(seg)))


def brute_force_cost(seg: Segment) -> int:
    """Cheapest bijection robots -> targets over all n! bijections."""
    ts = targets(seg)
    return min(sum(abs(x - t) for x, t in zip(seg.positions, perm)) for perm in permutations(ts))
