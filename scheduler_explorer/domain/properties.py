"""The named properties the explorer checks, as data.

``kind`` follows stateright: "always" properties are violated by one bad
step or state; "eventually" ones by a run that never gets there.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Property:
    name: str
    kind: str
    statement: str


PROPERTIES = (
    Property("collision_free", "always",
             "no two robots ever share a point (no robot steps onto, or sweeps through, another)"),
    Property("min_sum", "always",
             "every single-tick move lowers D* by exactly one tick, so the run travels exactly D* of the start"),
    Property("target_invariance", "always",
             "every committed destination is a vertex of the one polygon the algorithm fixed at the start"),
    Property("terminates", "eventually",
             "no deadlock (all idle, nobody would move, not a regular n-gon) and no fair cycle that avoids the goal"),
    Property("reaches_optimum", "always",
             "when the robots stop on a regular n-gon it is one of the start's optimal polygons"),
)

PROPERTY_NAMES = tuple(p.name for p in PROPERTIES)
