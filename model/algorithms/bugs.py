"""The planted bugs (``--algorithm bug-*``): the paper's algorithm with one step wrapped.

Each is a ``model.algorithms.paper.Paper`` whose circle (or segment) algorithm is a subclass overriding
one step of ``MinSumUniformCircleFormation`` (``free``, ``route``, ``ranking_views``) or of
``OneDimMinSumL`` (``free``); everything else is the paper's, so the explorer's tests can show that
each bug is found, and only where it bites.  A bug is a separate name in the registry, so a report can
never confuse it with the paper.
"""

from __future__ import annotations

from model.algorithms.circle import MinSumUniformCircleFormation
from model.algorithms.line import OneDimMinSumL
from model.algorithms.paper import Paper


class _CircleIgnoringFreePaths(MinSumUniformCircleFormation):
    def free(self, ring, j, direction, dist) -> bool:
        return True


class _LineIgnoringFreePaths(OneDimMinSumL):
    def free(self, seg, i, t) -> bool:
        return True


class NoFreePath(Paper):
    """``bug-no-free-path``: candidates ignore the free-path check (on the circle and on the segment)."""

    Circle = _CircleIgnoringFreePaths
    Line = _LineIgnoringFreePaths


class _CircleTravellingTheLongerArc(MinSumUniformCircleFormation):
    def route(self, ring, j, target):
        r = super().route(ring, j, target)
        # the arc it checked for a free path is the one it meant to take; it travels the other one
        return None if r is None else (-r[0], ring.ticks - r[1])


class LongerArc(Paper):
    """``bug-longer-arc``: a robot checks the shorter arc for a free path, then travels the longer one."""

    Circle = _CircleTravellingTheLongerArc


class _CircleRankingByItsFrame(MinSumUniformCircleFormation):
    def ranking_views(self, vs, fv):
        return fv


class OrientationTie(Paper):
    """``bug-orientation-tie``: the extremal robot and ties between candidates are chosen by the clockwise
    view of the robot's own frame instead of the view, so the two orientations can disagree."""

    Circle = _CircleRankingByItsFrame
