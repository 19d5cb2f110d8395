"""One state graph for many starts of a circle sweep, up to every isometry of the ring (a "joint graph").

A start explored alone may identify two states only by an isometry that fixes the start and its
fixed polygon (``reduction``), because target_invariance and reaches_optimum refer to them.  Four
of the properties need much less.  The step rule and the algorithm commute with every isometry g
of the ring (the decisions are one class entry mapped back by the configuration's own transform,
``kernel_canon.k_world_options``; D* is a class fact), so the runs of a state g.u are the runs of u
moved by g, step for step, and every property the run alone decides (``Property.depends_on`` empty) is
violated from u iff from g.u, because an isometry keeps what the judge reads of an edge:

* collision_free: a collision is reachable from u iff from g.u (two robots on one tick stay so);
* min_sum: a move of u lowers D* by other than one iff its image from g.u does (D* is invariant);
* any other rule of the judge on an edge's arcs, D* and robots likewise (an isometry keeps arcs);
* terminates: a deadlock (all idle, nobody would move, not a regular n-gon) likewise;
* reaches_optimum: which regular n-gons the runs stop on.  An n-gon is its offset o = x mod m/n;
  if u's runs stop on offset o, g.u's stop on the offset of g(o).

So one graph whose states are classes under all 2m isometries serves every start: the kernel on the
joint store (``joint_compact``) stores the representative of each successor (``kernel_canon.k_canon_full``)
and, on each edge, the isometry g that mapped the successor onto it; each state starts with the bits of
what the judge says it and its edges violate.  ``joint_compact.k_close_reach`` then computes, for every
state, what its runs reach: a bit per property violated, a state left unexpanded, and the goal offsets
in the coordinates of its representative (the least fixpoint of reach(u) = own | g^-1 reach(g.u) over
the edges).  A start's representative is its canonical image h.s; mapped back by h^-1 the offsets are
the polygons the start's own runs stop on, and it breaks reaches_optimum iff the judge finds one of them
costs it more than its D* (``joint_verdicts.verdicts_of``).

terminates also fails by a fair cycle that avoids the goal.  Without a min_sum break (and δ >= 1)
every move lowers D* by one, so no run has infinitely many moves, and the explorers search for a
fair cycle only otherwise (``judge.may_cycle``); the joint graph does not search, so terminates is
decided here only by a deadlock (violated) or by neither a deadlock nor a min_sum break (holds), and
left unknown otherwise.  target_invariance refers to the start's own fixed
polygon and stays with the per-start explorations.

The graph has every state reachable from the starts, expanded by the same ``kernel.k_expand`` as one
start's graph (goals, collisions and deadlocks not expanded).  The starts go in one at a time, each
explored to the end before the next; a violation reached is real even where the bound cut the
graph, and a verdict holds only for a start none of whose reachable states was left unexpanded.
The starts share the states of their common runs, which makes the graph much smaller than their
graphs one by one (6 @ 24: 1,116,297 states for all 2,920 starts, against 26,212,123).
``tests/test_joint.py`` checks the verdicts against the plain explorer on every start of n <= 5
at the default ticks (and more), and against SPIN on a few small starts.  This module is the joint
graphs' entry: ``explore_joint`` (``joint_compact``'s) and what it decides (``joint_verdicts``).
"""

from __future__ import annotations

from scheduler_explorer.joint_graphs.joint_compact import explore_joint_compact
from scheduler_explorer.joint_graphs.joint_verdicts import (  # noqa: F401  (the joint graphs' API)
    JOINT_PROPERTIES, JointResult, joint_inputs, reached_polygons, stops_anytime, verdicts_of,
)

# The one store of a joint graph; ``run_sweep``'s joint_store "graph" and "compact" both name it (the
# second store, which built the same graph, was removed).
explore_joint = explore_joint_compact
