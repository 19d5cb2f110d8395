"""What a joint graph decides (``joint``): its properties, its result, and each start's verdicts from its reach bits."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as _np

from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.codecs.kernel_codes import BitCodes
from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain.goals import goal_masks
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.domain.properties import PROPERTIES
from scheduler_explorer.domain.semantics import initial_state
from scheduler_explorer.loops import kernel_structs as KS
from scheduler_explorer.loops.kernel_canon import k_canon_full
from scheduler_explorer.loops.loop_compiled import class_arrays
from scheduler_explorer.loops.settings import ExploreSettings, kernel_fits

# every property but those that need the start's own fixed polygon (``Property.depends_on``)
JOINT_PROPERTIES = tuple(p.name for p in PROPERTIES if p.depends_on != "polygon")
_JOINT = tuple(p for p in PROPERTIES if p.depends_on != "polygon")


@dataclass(frozen=True)
class JointResult:
    """The joint graph of some starts: its size, and per start the verdicts of ``JOINT_PROPERTIES``."""

    states: int
    transitions: int
    complete: bool
    verdicts: dict  # start -> ((property, Verdict), ...) for JOINT_PROPERTIES
    polygons: dict  # start -> the goal polygons its runs stop on, in its own coordinates


def stops_anytime(settings: ExploreSettings) -> ExploreSettings:
    """The settings of a joint graph in which the adversary may also stop a robot that has Looked but
    not moved yet (δ = 0), for settings with δ = 1; other settings unchanged.

    Runs of the two have the same sequences of positions and idle robots, so collision_free, min_sum (and
    what else the judge decides from a move alone), reaches_optimum (the goal states reached, from which runs)
    and the deadlocks are the same, in fewer states (the ticks moved since the Look, 0 or 1 at δ = 1, are no longer told apart):

    * every run at δ = 1 is one at δ = 0 (the moved count, capped at δ, only restrains Stop);
    * a run at δ = 0 that stops a robot i before it moved becomes one at δ = 1 if i's Look is left
      out: i stays idle where it is from that Look to that Stop.  No other robot sees the
      difference (a Look sees positions, and i's is the same), i's own decisions after the Stop are
      the same, and so is every later state; in between, the states differ only in i being idle
      instead of committed and unmoved.  So both have the same positions at every step, the same
      moves (collisions, the D* before and after each, the destination each heads for), and the same
      states in which every robot is idle (goals and deadlocks: i is idle in both there).

    terminates is not the same (at δ = 0 a robot may Look and stop for ever), and ``verdicts_of``
    leaves it unknown at δ = 0 unless a deadlock refutes it (``judge.may_cycle``); target_invariance is
    not a joint property.  At δ >= 2 a robot stopped after 1 tick would stand where no run at δ puts it:
    unchanged.
    """
    return replace(settings, delta=0) if settings.delta == 1 else settings


def canon_row(bits: BitCodes, start, n: int, m: int) -> tuple[tuple[int, ...], int]:
    """The start's state as stored in a joint graph, and the isometry onto it (``k_canon_full``'s)."""
    row = _np.array(sorted(bits.code(r) for r in initial_state(start)), _np.int64)
    tr = k_canon_full(row, KS.grid_of(bits, n), *(_np.empty(k * n, _np.int64) for k in (1, 4, 1, 1, 1)))
    return tuple(int(c) for c in row), int(tr)


def reached_polygons(reach: int, tr: int, n: int, m: int) -> tuple[tuple[int, ...], ...]:
    """The goal polygons of a state's reach bits, mapped back by the isometry ``tr`` onto its stored form."""
    side = m // n
    sg, sh = (-1, tr - m) if tr >= m else (1, tr)
    offs = sorted({(sg * (o - sh)) % side for o in range(side) if (reach >> o) & 1})
    return tuple(tuple(o + k * side for k in range(n)) for o in offs)


def joint_inputs(ticks: int, starts, settings: ExploreSettings, oracle=None):
    """What a joint graph of the (sorted, non-empty) ``starts`` needs: (n, m, spec, oracle, bit codes, each
    start's stored row and isometry, the class arrays, the goal masks, the rule tables)."""
    n, m = len(starts[0]), ticks
    if (settings.domain != "circle" or settings.scheduler != "async" or not settings.cache
            or any(len(p) != n for p in starts) or not kernel_fits(n, m, True, settings.delta)):
        raise InputError("a joint graph needs circle starts of one n, the ASYNC scheduler, the class cache "
                         "and the compiled kernel's grid")
    spec = DomainSpec("circle", m)
    if oracle is None:
        oracle = CachedOracle(settings.algorithm, spec)
    for p in starts:
        spec.config(p)  # validates
    bits = BitCodes.get(m, True, settings.delta)
    rows = {p: canon_row(bits, p, n, m) for p in starts}
    goals_mask = _np.array(sorted(goal_masks(spec, n)), _np.int64)
    return (n, m, spec, oracle, bits, rows, class_arrays(oracle, n), goals_mask, KS.rules_of(bits, settings.rigid))


def verdicts_of(reach: int, start, polygons, m: int, d_start: int, delta: int) -> tuple:
    """The verdicts of ``JOINT_PROPERTIES`` for a root with these reach bits, whose runs stop on
    ``polygons``: a violation reached is one (the judge's, as every loop records it); a property holds if
    none is reached and nothing reachable was left unexpanded, and an "eventually" property (terminates)
    only where no fair cycle can avoid the goal (``judge.may_cycle``: the joint graph does not search)."""
    seen = (reach >> KS.RB_PROP) & ((1 << J.N_PROPS) - 1)
    for q in polygons:
        seen |= J.judge_goal(start, q, m, True, d_start)
    open_ = Verdict.UNKNOWN if (reach >> KS.B_OPEN) & 1 else Verdict.HOLDS
    out = []
    for p in _JOINT:
        if seen & J.BIT[p.name]:
            v = Verdict.REFUTED
        elif p.kind == "eventually" and J.may_cycle(seen, delta):
            v = Verdict.UNKNOWN
        else:
            v = open_
        out.append((p.name, v))
    return tuple(out)
