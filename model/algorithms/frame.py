"""What a robot sees, and how its answer maps back to the world.

Robots are disoriented: a robot's frame has its own position at 0 and an
orientation the adversary chooses (+1: the world's clockwise is the frame's
clockwise, -1: mirrored).  An algorithm receives a view in that frame and
returns a Decision in the same frame, or None for a null move.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from model.geometry import Ring, Segment


@dataclass(frozen=True)
class CircleView:
    """Positions of all robots relative to the observer (at 0), in its frame."""

    ticks: int
    offsets: tuple[int, ...]


@dataclass(frozen=True)
class SegmentView:
    """The segment as the observer's frame shows it: endpoint a of the frame at 0."""

    length: int
    positions: tuple[int, ...]
    me: int


@dataclass(frozen=True)
class Decision:
    """Move to ``target`` along ``direction`` (+1 clockwise / towards b, -1 the other way).

    ``target`` is an exact point, in ticks of the view's grid: an int, or a ``Fraction`` where the
    algorithm's point is not a tick (the explorer reports such a move as off the grid; it never
    rounds it).  ``polygon`` is the target vertex set the algorithm fixed (for the segment, the
    target points); ``routine`` names the paper's sub-algorithm that decided.  All coordinates are
    in the frame the decision was made in.
    """

    target: int | Fraction
    direction: int
    polygon: tuple[int | Fraction, ...]
    routine: str


def circle_view(ring: Ring, i: int, orientation: int) -> CircleView:
    p, m = ring.positions[i], ring.ticks
    return CircleView(m, tuple(sorted((orientation * (x - p)) % m for x in ring.positions)))


def circle_to_world(d: Decision, ring: Ring, i: int, orientation: int) -> Decision:
    p, m = ring.positions[i], ring.ticks
    return Decision(
        target=(p + orientation * d.target) % m,
        direction=orientation * d.direction,
        polygon=tuple(sorted((p + orientation * v) % m for v in d.polygon)),
        routine=d.routine,
    )


def segment_view(seg: Segment, i: int, orientation: int) -> SegmentView:
    if orientation == 1:
        return SegmentView(seg.length, seg.positions, i)
    m = seg.length
    return SegmentView(m, tuple(sorted(m - x for x in seg.positions)), seg.n - 1 - i)


def segment_to_world(d: Decision, seg: Segment, orientation: int) -> Decision:
    if orientation == 1:
        return d
    m = seg.length
    return Decision(m - d.target, -d.direction, tuple(sorted(m - v for v in d.polygon)), d.routine)
