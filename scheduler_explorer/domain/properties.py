"""The named properties the explorer checks, as data: the property registry.

``kind`` follows stateright: "always" properties are violated by one bad
step or state; "eventually" ones by a run that never gets there.

``depends_on`` says what besides the run a verdict needs, and so where it can be decided:
"" (nothing: the run alone decides it, and any isometry of the ring maps a violating run onto one;
the joint graphs decide it for many starts at once, and a summary of an explored start carries it);
"polygon" (the polygon the start fixed: decided start by start only); "d_star" (the start's D*: the
joint graphs decide it from the polygons each start's runs stop on).

What violates each property is decided in one place, ``judge``; a new property is a record here and
its rule there.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Property:
    name: str
    kind: str
    statement: str
    depends_on: str = ""


PROPERTIES = (
    Property("collision_free", "always",
             "no two robots ever share a point (no robot steps onto, or sweeps through, another)"),
    Property("min_sum", "always",
             "every single-tick move lowers D* by exactly one tick, so the run travels exactly D* of the start"),
    Property("target_invariance", "always",
             "every committed destination is a vertex of the one polygon the algorithm fixed at the start", "polygon"),
    Property("terminates", "eventually",
             "no deadlock (all idle, nobody would move, not a regular n-gon) and no fair cycle that avoids the goal"),
    Property("reaches_optimum", "always",
             "when the robots stop on a regular n-gon it is one of the start's optimal polygons", "d_star"),
    Property("shortest_paths", "always",
             "every move brings the moving robot as many ticks closer to the destination it committed to as it "
             "travels: no robot heads away from its destination or goes the long way round"),
)

PROPERTY_NAMES = tuple(p.name for p in PROPERTIES)
