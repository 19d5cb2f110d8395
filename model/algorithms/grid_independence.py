"""Whether an algorithm's decisions depend on the tick grid (issue 24).

The paper's robots live on the real circle; the toolkit runs them on a grid of
m ticks.  A grid run is a run on the real circle only if the algorithm is a
function of real positions, that is, if refining the grid k times changes
nothing: its decision on (k*C, k*m ticks) is k times its decision on (C, m)
(target and polygon scaled by k, the same direction and routine, or no move
on both).

What is compared.  A decision is a function of the observer's view alone
(``CircleView``: the n offsets of the robots, 0 among them, in its own frame).
Every robot of every configuration under either orientation sees one of these
views, and every set of n offsets of [0, m) containing 0 is such a view (that
of the robot at 0 of the configuration whose positions are the offsets,
oriented +1).  So enumerating every view covers every configuration, robot and
orientation once per view, with no repetition.  Counted per configuration
instead: each view is seen by exactly 2m (configuration, robot, orientation)
triples (m positions of the observer, two orientations, and the configuration
is then fixed), so C(m-1, n-1) views are the 2m * C(m-1, n-1) = 2n * C(m, n)
decisions of the C(m, n) configurations.  ``GridComparison`` reports both.

Coordinates are compared exactly: a target or a vertex may be an ``int`` or a
``Fraction`` (an exact point, in ticks of the view's grid), so the coarse
decision is scaled by k and compared with ``==``, never through floats.
"""

from __future__ import annotations

import enum
from collections.abc import Iterator
from dataclasses import dataclass
from itertools import combinations
from math import comb

from model.algorithms.frame import CircleView, Decision
from model.algorithms.protocol import Algorithm
from model.errors import InputError
from model.geometry import Ring


class Kind(enum.StrEnum):
    DIFFERS = "differs"  # the fine decision is not the coarse one scaled by k
    # the fine target or a vertex of its polygon is no tick of the coarse grid (divided by k, not an integer):
    # a coarse decision on ticks can never match it, whatever the coarse algorithm does
    OFF_COARSE_GRID = "off-coarse-grid"


@dataclass(frozen=True)
class Disagreement:
    """One view whose decision changes when the grid is refined k times.

    ``view`` is the coarse view; the fine view is every offset times k.  As a
    configuration it is the robot at 0 (robot 0) of ``configuration``,
    oriented +1, and it stands for ``decisions`` = 2m configuration decisions
    (module docstring).
    """

    view: CircleView
    k: int
    coarse: Decision | None
    fine: Decision | None
    kind: Kind

    @property
    def configuration(self) -> Ring:
        return Ring(self.view.ticks, self.view.offsets)

    @property
    def robot(self) -> int:
        return 0  # the offsets are sorted from 0, so the observer is the first robot clockwise from tick 0

    @property
    def orientation(self) -> int:
        return 1

    @property
    def decisions(self) -> int:
        return 2 * self.view.ticks


@dataclass(frozen=True)
class GridComparison:
    """Every view of n robots on ``ticks`` ticks against the same view on k * ``ticks`` ticks."""

    algorithm: str
    n: int
    ticks: int
    k: int
    views: int  # views compared (each one decision on each grid)
    disagreements: tuple[Disagreement, ...]

    @property
    def decisions(self) -> int:
        """Configuration decisions compared: (configuration, robot, orientation) triples on the coarse grid."""
        return 2 * self.ticks * self.views

    def views_disagreeing(self, kind: Kind | None = None) -> int:
        return sum(1 for d in self.disagreements if kind is None or d.kind is kind)

    def decisions_disagreeing(self, kind: Kind | None = None) -> int:
        return 2 * self.ticks * self.views_disagreeing(kind)


def all_views(n: int, ticks: int) -> Iterator[CircleView]:
    """Every view of n robots on ``ticks`` ticks: each set of n offsets containing 0, in increasing order."""
    for rest in combinations(range(1, ticks), n - 1):
        yield CircleView(ticks, (0, *rest))


def scaled(d: Decision | None, k: int) -> Decision | None:
    """``d`` on the grid k times finer: the same points, their coordinates times k."""
    if d is None:
        return None
    return Decision(k * d.target, d.direction, tuple(k * v for v in d.polygon), d.routine)


def _off_grid(d: Decision | None, k: int) -> bool:
    # ``%`` is exact on int and Fraction alike: x / k is an integer iff x % k == 0
    return d is not None and any(x % k != 0 for x in (d.target, *d.polygon))


def compare_view(algorithm: Algorithm, view: CircleView, k: int) -> Disagreement | None:
    """The disagreement of ``view`` with its k-times finer copy, or None if the decisions agree."""
    coarse = algorithm.decide_circle(view)
    fine = algorithm.decide_circle(CircleView(k * view.ticks, tuple(k * x for x in view.offsets)))
    if fine == scaled(coarse, k):
        return None
    return Disagreement(view, k, coarse, fine, Kind.OFF_COARSE_GRID if _off_grid(fine, k) else Kind.DIFFERS)


def compare_grids(algorithm: Algorithm, n: int, ticks: int, k: int) -> GridComparison:
    """Every decision of n robots on ``ticks`` ticks against the same on k * ``ticks`` ticks (module docstring).

    ``algorithm``: any algorithm of ``model.algorithms.protocol`` (a registered one, ``get_algorithm(name)``,
    or your own object); an empty ``disagreements`` is what ``grid_independent = True`` claims."""
    if not isinstance(k, int) or k < 2:
        raise InputError(f"the refinement factor must be an integer of at least 2, got {k!r}")
    if not isinstance(n, int) or n < 2:
        raise InputError(f"need at least 2 robots, got {n!r}")
    if not isinstance(ticks, int) or ticks < n or ticks % n != 0:
        raise InputError(f"the tick count must be a multiple of n = {n}, got {ticks!r}")
    found = tuple(d for v in all_views(n, ticks) if (d := compare_view(algorithm, v, k)) is not None)
    name = getattr(algorithm, "name", None) or type(algorithm).__name__
    return GridComparison(name, n, ticks, k, comb(ticks - 1, n - 1), found)
