"""Algorithms by name: the paper's reference algorithm and planted-bug variants.

An Algorithm is a value: its name, the options in force, and the two
decision functions (circle and segment).  Variants are separate names so a
report can never confuse a planted bug with the paper.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from model.algorithms import circle, line
from model.algorithms.frame import (
    CircleView, Decision, SegmentView, circle_to_world, circle_view, segment_to_world, segment_view,
)
from model.algorithms.options import resolve_options
from model.errors import InputError
from model.geometry import Ring, Segment

ALGORITHMS: Mapping[str, tuple[str | None, str]] = MappingProxyType({
    "paper": (None, "the paper's algorithms as written (MinSumUniformCircleFormation; 1dMinSumL on the segment)"),
    "bug-no-free-path": ("no_free_path", "planted bug: candidates ignore the free-path check"),
    "bug-longer-arc": ("longer_arc", "planted bug: a robot checks the shorter arc for a free path, then travels the longer one"),
    "bug-orientation-tie": ("orientation_tie", "planted bug: the extremal robot and ties between candidates are chosen by the clockwise view of the robot's own frame instead of the view, so the two orientations can disagree"),
})


@dataclass(frozen=True)
class Algorithm:
    name: str
    option_items: tuple[tuple[str, str], ...] = ()

    @property
    def options(self) -> dict[str, str]:
        """Every option in force (a fresh dict: the Algorithm itself stays immutable)."""
        return dict(self.option_items)

    @property
    def variant(self) -> str | None:
        return ALGORITHMS[self.name][0]

    def decide_circle(self, v: CircleView) -> Decision | None:
        return circle.decide(v, self.options, self.variant)

    def decide_segment(self, v: SegmentView) -> Decision | None:
        return line.decide(v, self.options, self.variant)

    def look_circle(self, ring: Ring, i: int, orientation: int) -> Decision | None:
        """Robot i's decision in world coordinates, its frame oriented by ``orientation``."""
        d = self.decide_circle(circle_view(ring, i, orientation))
        return None if d is None else circle_to_world(d, ring, i, orientation)

    def look_segment(self, seg: Segment, i: int, orientation: int) -> Decision | None:
        v = segment_view(seg, i, orientation)
        d = self.decide_segment(v)
        return None if d is None else segment_to_world(d, seg, orientation)


def get_algorithm(name: str, options: Mapping[str, str] | None = None) -> Algorithm:
    if name not in ALGORITHMS:
        raise InputError(f"unknown algorithm '{name}' (known: {', '.join(ALGORITHMS)})")
    return Algorithm(name, tuple(sorted(resolve_options(options).items())))
