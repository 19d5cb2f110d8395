"""The compiled kernel's interface: the named tuples it takes (numba compiles them as structs) and its
enums, each with its size, and the Python side's constructors of both.

``k_explore(store, grid, rules, classes, sums, start)``: ``Grid`` (the grid and the robot codes' fields,
``kernel_codes.BitCodes``), ``Rules`` (``async_rule``'s tables in those codes), ``Classes`` (the decision
table of configuration classes, ``loop_compiled.ClassArrays``), ``Summaries`` (``summaries.SummaryTable``'s
arrays and the start's D*, -1 without summaries), ``Start`` (what the start fixes: its symmetries, the
judge's checks, the goal configurations, the state bound), and a store: ``RunStore`` (one start's graph,
``loop_compiled``) or ``JointStore`` (a joint graph, ``joint_graphs.joint_compact``), both behind the same
operations (``kernel_stores``).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as _np

from scheduler_explorer.domain import judge as J
from scheduler_explorer.loops.jit import njit

# what k_explore returns (K_GO: k_expand's "this state is done, go on")
K_DONE, K_NEED_CLASS, K_NEED_SPACE, K_PAUSE, K_GO = range(5)
# K_PAUSE: back to Python after this many states however far the run has to go, because Python hears
# Ctrl-C only between calls: at about 460,000 states/s that is a few times a second.
PAUSE_STATES = 1 << 16

# a store's counters, ``ctr``
C_NS, C_NE, C_IDX, C_NGOAL, C_DEAD, C_COLL, C_COMPLETE, C_NEED, C_LOOPS = range(9)
N_COUNTERS = 9  # C_LOOPS: states with a null Look (a joint store counts them, a run store keeps them)

# a store's ``acc``: the targets committed here, and what the summarised starts reached add
A_TLOCAL, A_TLEAF, A_PLEAF, A_FLEAF, A_LEAVES = range(5)
N_ACC = 5

NEED_MAX = 512  # ``need``: the classes the kernel asks Python for at once

# a run store's first violation of each property (``vfirst[k]``: property k of the registry): the state,
# its successor (-1: a state's own violation, a deadlock), then the edge's event (``judge.EV_*``)
V_SRC, V_DST, V_EVENT = 0, 1, 2
V_SIZE = V_EVENT + J.EV_SIZE

T_COLL = 1  # a run store's ``term``: a collision state, not expanded

# a joint store's reach bits: bits 0 .. side - 1 the goal polygons by offset; RB_PROP + k: property k of the
# registry violated by something reachable; B_CRASH: a collision state (not expanded); B_OPEN: not expanded
RB_PROP = 32
B_CRASH, B_OPEN = 61, 62
REACH_FLAGS = -(1 << RB_PROP)  # every bit but the goal offsets
assert RB_PROP + J.N_PROPS <= B_CRASH


@njit
def successor_room(n):
    """Rows one expansion may add, states or edges (at most two successors a robot), with a margin."""
    return 3 * n + 1


Grid = namedtuple("Grid", "n m circle SX ST SD TM CB")
Rules = namedtuple("Rules", "after_move move_to wraps after_stop look")
Classes = namedtuple("Classes", "keys vals count targets directions dstar")
Summaries = namedtuple("Summaries", "keys vals targets polygons flags dstart")
Start = namedtuple("Start", "group checks goals max_states")
RunStore = namedtuple("RunStore", "S htab parent term loops E goals ctr vcount vfirst need acc")
JointStore = namedtuple("JointStore", "keys htab reach eptr edst etr ctr need acc side")


def grid_of(bits, n: int) -> Grid:
    return Grid(int(n), bits.m, bool(bits.circle), bits.SX, bits.ST, bits.SD, bits.TM, bits.CB)


def rules_of(bits, rigid: bool) -> Rules:
    return Rules(*bits.rule_tables(rigid))


def classes_of(tbl) -> Classes:
    return Classes(tbl.ckeys, tbl.cvals, tbl.copt_cnt, tbl.copt_t, tbl.copt_d, tbl.cdstar)


def summaries_of(keys, vals, targets, polygons, flags, dstart: int) -> Summaries:
    return Summaries(keys, vals, targets, polygons, flags, int(dstart))


def start_of(group, chk, goals, max_states: int) -> Start:
    return Start(_np.asarray(group, _np.int64).reshape(-1, 2), tuple(int(c) for c in chk),
                 _np.asarray(goals, _np.int64), int(max_states))


def counters():
    c = _np.zeros(N_COUNTERS, _np.int64)
    c[C_COMPLETE] = 1
    return c


def accumulators():
    return _np.zeros(N_ACC, _np.int64)


def needs():
    return _np.zeros(NEED_MAX, _np.int64)


def first_violations():
    return _np.full((J.N_PROPS, V_SIZE), -1, _np.int64)


def violation_counts():
    return _np.zeros(J.N_PROPS, _np.int64)
