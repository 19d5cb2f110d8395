"""Algorithms by name: the paper's reference algorithm and planted-bug variants.

An Algorithm is a value: its name, the options in force, and the two
decision functions (circle and segment).  Variants are separate names so a
report can never confuse a planted bug with the paper.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from model.algorithms import circle, line, repaired, repaired_real
from model.algorithms.frame import (
    CircleView, Decision, SegmentView, circle_to_world, circle_view, segment_to_world, segment_view,
)
from model.algorithms.options import resolve_options
from model.algorithms.table import PREFIX as TABLE_PREFIX
from model.algorithms.table import DecisionTable, load_table
from model.errors import InputError
from model.geometry import Ring, Segment

ALGORITHMS: Mapping[str, tuple[str | None, str]] = MappingProxyType({
    "paper": (None, "the paper's algorithms as written (MinSumUniformCircleFormation; 1dMinSumL on the segment)"),
    "bug-no-free-path": ("no_free_path", "planted bug: candidates ignore the free-path check"),
    "bug-longer-arc": ("longer_arc", "planted bug: a robot checks the shorter arc for a free path, then travels the longer one"),
    "bug-orientation-tie": ("orientation_tie", "planted bug: the extremal robot and ties between candidates are chosen by the clockwise view of the robot's own frame instead of the view, so the two orientations can disagree"),
    "repaired": (None, "a repaired MinSumUniformCircleFormation (model/algorithms/repaired.py, docs/repaired-algorithm.md); 1dMinSumL on the segment"),
    "repaired-real": (None, "the repaired algorithm restated on real positions, grid-independent (model/algorithms/repaired_real.py, docs/repaired-algorithm.md); 1dMinSumL on the segment"),
})
REPAIRED = "repaired"  # not the paper's text, so it takes none of the options that read that text
REPAIRED_REAL = "repaired-real"
_OPTIONLESS = {REPAIRED: repaired.decide, REPAIRED_REAL: repaired_real.decide}
# Whose decision on (k*C, k*m ticks) is k times the decision on (C, m): only these are functions of the real
# configuration, so only their grid runs are runs on the real circle (tests/test_grid_independence.py
# checks both the members and the one that is not).  A decision table belongs to the grid it was made on.
GRID_DEPENDENT = frozenset({REPAIRED})


@dataclass(frozen=True)
class Algorithm:
    name: str
    option_items: tuple[tuple[str, str], ...] = ()
    table: DecisionTable | None = None  # ``table:FILE``: the decisions read from FILE (``table``)

    @property
    def options(self) -> dict[str, str]:
        """Every option in force (a fresh dict: the Algorithm itself stays immutable)."""
        return dict(self.option_items)

    @property
    def grid_independent(self) -> bool:
        """Whether this algorithm is a function of real positions (see ``GRID_DEPENDENT``)."""
        return self.table is None and self.name not in GRID_DEPENDENT

    @property
    def variant(self) -> str | None:
        return None if self.table is not None else ALGORITHMS[self.name][0]

    def decide_circle(self, v: CircleView) -> Decision | None:
        if self.table is not None:
            return self.table.decide(v)
        if self.name in _OPTIONLESS:
            return _OPTIONLESS[self.name](v)
        return circle.decide(v, self.options, self.variant)

    def decide_segment(self, v: SegmentView) -> Decision | None:
        if self.table is not None:
            raise InputError("a decision table is an algorithm for the circle, not the segment")
        # the repaired algorithm keeps no options; on the segment it is 1dMinSumL as the defaults read it
        return line.decide(v, resolve_options(self.options), self.variant)

    def look_circle(self, ring: Ring, i: int, orientation: int) -> Decision | None:
        """Robot i's decision in world coordinates, its frame oriented by ``orientation``."""
        d = self.decide_circle(circle_view(ring, i, orientation))
        return None if d is None else circle_to_world(d, ring, i, orientation)

    def look_segment(self, seg: Segment, i: int, orientation: int) -> Decision | None:
        v = segment_view(seg, i, orientation)
        d = self.decide_segment(v)
        return None if d is None else segment_to_world(d, seg, orientation)


def get_algorithm(name: str, options: Mapping[str, str] | None = None) -> Algorithm:
    """An algorithm by name: one of ``ALGORITHMS``, or ``table:FILE`` for a decision table (``table``)."""
    if name.startswith(TABLE_PREFIX):
        if resolve_options(options) != resolve_options():
            raise InputError("a decision table has no interpretation options (--option applies to the paper's algorithms)")
        return Algorithm(name, (), load_table(name[len(TABLE_PREFIX):]))
    if name in _OPTIONLESS:
        if resolve_options(options) != resolve_options():
            raise InputError(f"the {name} algorithm has no interpretation options (--option applies to the paper's algorithms)")
        return Algorithm(name)
    if name not in ALGORITHMS:
        raise InputError(f"unknown algorithm '{name}' (known: {', '.join(ALGORITHMS)}, or {TABLE_PREFIX}FILE)")
    return Algorithm(name, tuple(sorted(resolve_options(options).items())))


def is_algorithm_name(name: str) -> bool:
    """Whether ``name`` names an algorithm (without loading a table)."""
    return name in ALGORITHMS or (name.startswith(TABLE_PREFIX) and len(name) > len(TABLE_PREFIX))
