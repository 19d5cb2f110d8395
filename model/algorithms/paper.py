"""``--algorithm paper``: the paper's algorithms as written, as an algorithm of ``model.algorithms.protocol``.

MinSumUniformCircleFormation on the circle (``circle``), 1dMinSumL on the segment (``line``), each for
the reading of the pseudo-code the options choose (``model.algorithms.options``).  Every function either
calls (views, symmetry, anchored costs, classes) is integer arithmetic over the n positions and the side
m/n, so the decision on k*C over k*m ticks is k times the decision on C: ``grid_independent``
(tests/test_grid_independence.py checks it).
"""

from __future__ import annotations

from collections.abc import Mapping

from model.algorithms.circle import MinSumUniformCircleFormation
from model.algorithms.frame import CircleView, Decision, SegmentView
from model.algorithms.line import OneDimMinSumL
from model.algorithms.options import resolve_options


class Paper:
    """The paper's algorithms for one reading of every option; a planted bug (``model.algorithms.bugs``)
    replaces ``Circle`` or ``Line`` by a subclass that wraps one step."""

    grid_independent = True
    Circle = MinSumUniformCircleFormation
    Line = OneDimMinSumL

    def __init__(self, options: Mapping[str, str] | None = None):
        self.options = resolve_options(options)
        self.circle = self.Circle(self.options)
        self.line = self.Line(self.options)

    def decide_circle(self, view: CircleView) -> Decision | None:
        return self.circle.decide(view)

    def decide_segment(self, view: SegmentView) -> Decision | None:
        return self.line.decide(view)
