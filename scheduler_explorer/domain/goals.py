"""The goal of a run: every robot idle on a regular n-gon (the circle) or on 1dMinSumL's targets (the segment)."""

from __future__ import annotations

import functools

from model.geometry import Ring, Segment
from model.segment import targets as segment_targets
from scheduler_explorer.domain.oracle import DomainSpec


def is_goal(spec: DomainSpec, pos) -> bool:
    """Whether the positions are the goal (the caller checks that every robot is idle)."""
    if spec.domain == "circle":
        return Ring(spec.ticks, tuple(sorted(pos))).is_uniform()
    return tuple(sorted(pos)) == segment_targets(Segment(spec.ticks, tuple(sorted(pos))))


@functools.cache
def goal_masks(spec: DomainSpec, n: int) -> frozenset:
    """Bit sets (bit x: a robot at tick x) of every goal configuration of n robots."""
    m = spec.ticks
    if spec.domain == "circle":
        side = m // n
        cands = [tuple(sorted((r + k * side) % m for k in range(n))) for r in range(side)]
    else:
        cands = [segment_targets(Segment(m, tuple(range(n))))]
    return frozenset(sum(1 << x for x in c) for c in cands if is_goal(spec, c))
