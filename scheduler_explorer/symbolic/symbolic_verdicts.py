"""Verdicts on the real circle from the symbolic search, and its cross-check against the grid explorer.

Per property (``model.verdicts.Verdict``):
  collision_free, min_sum  REFUTED by a witness whose exact re-execution violates it; HOLDS when the
                           search reached its fixpoint with no violation of it; else UNKNOWN.
  terminates               REFUTED by a replayed deadlock; HOLDS when the fixpoint has no violation
                           at all and no cycle of Look, advance and arrival edges holds a Look (the
                           argument is docs/continuous.md); else UNKNOWN.
A symbolic violation whose witness does not replay is a defect of the search: it raises.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction

from model.algorithms.registry import Algorithm
from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.symbolic.symbolic_decision import supports
from scheduler_explorer.symbolic.symbolic_linear import Lin, Poly, eq
from scheduler_explorer.symbolic.symbolic_search import SearchResult, Vars, search, simplex
from scheduler_explorer.symbolic.symbolic_witness import witness

PROPS = ("collision_free", "min_sum", "terminates")


@dataclass
class ContinuousResult:
    n: int
    region: str  # how the start region was given
    search: SearchResult
    verdicts: dict
    witnesses: dict = field(default_factory=dict)  # prop -> Witness

    @property
    def stats(self) -> dict:
        return self.search.stats


def check_algorithm(alg: Algorithm) -> None:
    if alg.name != "paper" or not supports(alg.options):
        raise InputError("the symbolic explorer has the paper's algorithm at the default options only "
                         "(scheduler_explorer/symbolic/symbolic_decision.py rewrites that decision for symbolic numbers)")


def gaps_of(m: int, positions) -> list[Fraction]:
    pos = sorted(positions)
    n = len(pos)
    return [Fraction((pos[(k + 1) % n] - pos[k]) % m, m) for k in range(n)]


def point_region(n: int, gaps) -> Poly:
    """One start: its gaps (fractions of a turn, robot 0 to robot 1 first)."""
    v = Vars(n)
    return Poly(()) & [eq(Lin.var(v.a(k)), Fraction(g)) for k, g in enumerate(gaps)]


def all_starts(n: int) -> Poly:
    """Every start of n robots: all positive gaps summing to one turn."""
    v = Vars(n)
    return Poly(()) & simplex(v, v.a)


def decide(alg: Algorithm, n: int, region: Poly, label: str, max_states: int = 5_000,
           seconds: float | None = None, table=None, stop_on=(), stop_all=()) -> ContinuousResult:
    check_algorithm(alg)
    deadline = None if seconds is None else time.perf_counter() + seconds
    res = search(n, region, max_states=max_states, deadline=deadline, table=table, stop_on=tuple(stop_on),
                 stop_all=tuple(stop_all))
    out = ContinuousResult(n, label, res, {})
    for viol in res.violations:
        if viol.prop in out.witnesses:
            continue
        w = witness(res, viol, alg)
        if not w.confirmed:
            raise AssertionError(f"the {viol.prop} witness replays as {w.replayed}: {w}")
        out.witnesses[viol.prop] = w
    found = {x.prop for x in res.violations}
    for prop in PROPS:
        if prop in out.witnesses:
            out.verdicts[prop] = Verdict.REFUTED
        elif not res.complete:
            out.verdicts[prop] = Verdict.UNKNOWN
        elif prop == "terminates":
            out.verdicts[prop] = Verdict.HOLDS if not found and not res.look_cycle() else Verdict.UNKNOWN
        else:
            out.verdicts[prop] = Verdict.HOLDS
    return out


def grid_point(state, m: int, a) -> tuple[tuple, dict]:
    """A grid explorer's state (robots ``(pos, target, direction, moved)``) as (mode, point) in turns."""
    n = len(state)
    v = Vars(n)
    point = {v.a(k): a[k] for k in range(n)}
    mode = []
    for k in range(n):
        pos, target, d, _ = state[k]
        point[v.g(k)] = Fraction((state[(k + 1) % n][0] - pos) % m, m)
        point[v.r(k)] = Fraction(0) if d == 0 else Fraction(((target - pos) * d) % m, m)
        mode.append(d)
    return tuple(mode), point


def cross_check(res: SearchResult, m: int, positions, alg: Algorithm, max_states: int = 200_000):
    """(grid states checked, grid states outside the symbolic reach set) for the start on m ticks.

    The grid run is the reference loop without symmetry reduction, so its states are actual states;
    states with two robots on one tick (collisions, recorded and not expanded) are skipped."""
    from scheduler_explorer.loops.explorer import explore_start
    from scheduler_explorer.loops.settings import ExploreSettings

    ex = explore_start(m, positions, ExploreSettings(alg, reduction="none", max_states=max_states), loop="generic")
    a = gaps_of(m, positions)
    by_mode: dict = {}
    for nd in res.nodes:
        by_mode.setdefault(nd.mode, []).append(nd.poly)
    checked, outside = 0, []
    for st in ex.states:
        if len({r[0] for r in st}) < len(st):
            continue
        mode, point = grid_point(st, m, a)
        checked += 1
        if not any(p.holds(point) for p in by_mode.get(mode, ())):
            outside.append(st)
    return checked, outside
