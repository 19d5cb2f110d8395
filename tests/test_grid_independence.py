"""Grid independence (model/algorithms/grid_independence.py, issue 24): an algorithm's decision on
(k*C, k*m ticks) is k times its decision on (C, m), for every built-in algorithm the registry calls
grid-independent; ``repaired`` is not, and its disagreements are pinned.  A plug-in (issue 27) gets the
same test when it claims ``grid_independent = True``: every entry point of ``minsum_verify.algorithms``
installed where the tests run, and the samples of tests/plugin_samples.py; one that does not claim it is
not tested (there is nothing to check), and a false claim is caught.

Every view of n = 3, 4, 5 on 4n ticks is compared exhaustively with k = 2 and 3 (each view stands for 2m
configuration decisions: 1,320, 14,560 and 155,040 of them); n = 6 on 24 ticks by Hypothesis.  The costly
algorithms (``COSTLY``, on exact real positions) run n = 3 by default and n = 4, 5 under ``slow`` (every view
of n = 5: 11.6 s with k = 2, 1.7 s with k = 3); not n = 6, where one view can take minutes
(0,3,5,6,9,14 @ 24: 194 s).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction
from itertools import combinations
from math import comb

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from model.algorithms.frame import CircleView, Decision
from model.algorithms.grid_independence import Kind, all_views, compare_grids, compare_view, scaled
from model.algorithms.registry import ALGORITHMS, Algorithm, get_algorithm, names
from model.errors import InputError
from model.geometry import Ring
from plugin_samples import SAMPLES, install_dist  # tests/plugin_samples.py

GRID_INDEPENDENT = tuple(name for name in ALGORITHMS if get_algorithm(name).grid_independent)
GRID_DEPENDENT = tuple(name for name in ALGORITHMS if not get_algorithm(name).grid_independent)


def plugin_names() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(the installed entry points, the plug-ins whose claim is checked: those of them and of the samples that
    claim grid independence)."""
    eps = tuple(name for name in names() if name not in ALGORITHMS)
    return eps, tuple(name for name in eps + SAMPLES if get_algorithm(name).grid_independent)


ENTRY_POINTS, PLUGINS = plugin_names()  # no entry point unless a distribution registers one

# repaired's grid dependence as measured: (n, k) on 4n ticks -> (views that differ, views whose fine
# decision is off the coarse grid); each view is 2 * 4n configuration decisions.  Delete this table and
# test_repaired_disagreements_pinned when repaired is made grid-independent (and drop it from GRID_DEPENDENT).
REPAIRED_MEASURED = {
    (3, 2): (4, 0),  # 96 of 1,320 decisions, all "differs"
    (3, 3): (4, 0),
    (4, 2): (46, 68),  # 1,472 + 2,176 = 3,648 of 14,560 decisions
    (4, 3): (32, 40),  # 1,024 + 1,280 = 2,304 of 14,560
    (5, 2): (92, 0),  # 3,680 of 155,040
    (5, 3): (92, 0),
}
# repaired is slow on 48 ticks (about 20 s for n = 4) and takes 3 s or more for each n = 5
SLOW_FOR_DEPENDENT = {(4, 3), (5, 2), (5, 3)}
# Algorithms on exact real positions: up to a minute for every view of n = 4 (16 -> 32 ticks), and one view
# of 6 robots on 24 ticks can take minutes (0,3,5,6,9,14: about 190 s; Hypothesis favours clustered views
# such as 0,1,2,3,4,5, and 30 examples took 13 minutes), where the paper's n = 5 takes under a second.  A
# cost annotation only: every registered algorithm is tested, these on n = 3 by default, the rest when slow.
# A third party's cost is unknown, and the samples add nothing at n >= 4 that n = 3 does not show: both when slow.
COSTLY = frozenset({"repaired-real", *ENTRY_POINTS, *SAMPLES})


@functools.cache
def comparison(name: str, n: int, k: int):
    """One exhaustive comparison on 4n ticks, shared by the tests that read it."""
    return compare_grids(get_algorithm(name), n, 4 * n, k)


def _summary(name: str, n: int, k: int) -> str:
    if name == "repaired" and (n, k) in REPAIRED_MEASURED:
        differs, off = REPAIRED_MEASURED[n, k]
        m = 4 * n
        return (f"repaired is grid-dependent: {n} robots, {m} -> {k * m} ticks: {differs} + {off} of "
                f"{comb(m - 1, n - 1)} views ({2 * m * (differs + off)} of {2 * n * comb(m, n)} decisions) disagree")
    return f"{name} is registered as grid-dependent"


def _exhaustive_params(plugins=PLUGINS, costly=COSTLY):
    for name in (*ALGORITHMS, *plugins):
        dependent = name in GRID_DEPENDENT
        for n in (3, 4, 5):
            for k in (2, 3):
                slow = (name in costly and n >= 4) or (dependent and (n, k) in SLOW_FOR_DEPENDENT)
                marks = [pytest.mark.slow] if slow else []
                if dependent:
                    marks.append(pytest.mark.xfail(strict=True, reason=_summary(name, n, k)))
                yield pytest.param(name, n, k, marks=marks, id=f"{name}-{n}@{4 * n}x{k}")


@pytest.mark.parametrize("name, n, k", list(_exhaustive_params()))
def test_every_view_agrees_with_its_refinement(name, n, k):
    c = comparison(name, n, k)
    assert c.views == comb(4 * n - 1, n - 1)
    assert c.decisions == 2 * n * comb(4 * n, n)
    assert c.disagreements == (), c.disagreements[:3]


_views_6_24 = st.sets(st.integers(1, 23), min_size=5, max_size=5).map(lambda s: CircleView(24, (0, *sorted(s))))


@pytest.mark.parametrize("name", [name for name in GRID_INDEPENDENT + PLUGINS if name not in COSTLY])  # see COSTLY
@settings(max_examples=200, deadline=None)
@given(view=_views_6_24, k=st.sampled_from((2, 3)))
def test_six_robots_agree_with_their_refinement(name, view, k):
    assert compare_view(get_algorithm(name), view, k) is None


# --- repaired, pinned --------------------------------------------------------------------------------------

def _pinned_params():
    for (n, k), counts in REPAIRED_MEASURED.items():
        marks = [pytest.mark.slow] if (n, k) in SLOW_FOR_DEPENDENT else []
        yield pytest.param(n, k, counts, marks=marks, id=f"{n}@{4 * n}x{k}")


@pytest.mark.parametrize("n, k, counts", list(_pinned_params()))
def test_repaired_disagreements_pinned(n, k, counts):
    # delete with REPAIRED_MEASURED once repaired is grid-independent
    c = comparison("repaired", n, k)
    assert (c.views_disagreeing(Kind.DIFFERS), c.views_disagreeing(Kind.OFF_COARSE_GRID)) == counts
    assert c.decisions_disagreeing() == 2 * 4 * n * sum(counts)


def test_repaired_known_disagreement():
    # 0,1,6 @ 12: robot 0 moves to 10; 0,2,12 @ 24: robot 0 stays (and robot 1, which stayed, moves)
    d = compare_view(get_algorithm("repaired"), CircleView(12, (0, 1, 6)), 2)
    assert d is not None and d.kind is Kind.DIFFERS
    assert (d.coarse.target, d.coarse.direction, d.fine) == (10, -1, None)
    assert (d.configuration, d.robot, d.orientation, d.decisions) == (Ring(12, (0, 1, 6)), 0, 1, 24)
    robot_1 = compare_view(get_algorithm("repaired"), CircleView(12, (0, 5, 11)), 2)
    assert robot_1.coarse is None and robot_1.fine.target == 2


def test_views_count_every_configuration_decision():
    """Counted per (configuration, robot, orientation) in world coordinates, repaired's disagreements at
    n = 3, 12 -> 24 ticks are 2m times the views' (the docstring's claim, checked the other way)."""
    alg, m, k = get_algorithm("repaired"), 12, 2
    differing = total = 0
    for positions in combinations(range(m), 3):
        coarse, fine = Ring(m, positions), Ring(k * m, tuple(k * p for p in positions))
        for i in range(3):
            for orientation in (1, -1):
                total += 1
                differing += alg.look_circle(fine, i, orientation) != scaled(alg.look_circle(coarse, i, orientation), k)
    c = comparison("repaired", 3, 2)
    assert (total, differing) == (c.decisions, c.decisions_disagreeing()) == (1320, 96)


# --- the registry's flag ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_registry_flag_matches_measurement(name):
    # a costly algorithm's n = 4 is the slow suite's, in test_every_view_agrees_with_its_refinement
    measured = all(comparison(name, n, 2).disagreements == () for n in ((3,) if name in COSTLY else (3, 4)))
    assert get_algorithm(name).grid_independent == measured


def test_some_algorithm_of_each_kind():
    # otherwise the parametrized tests above could silently test nothing of one kind
    assert "paper" in GRID_INDEPENDENT and "repaired" in GRID_DEPENDENT and set(SAMPLES) <= set(PLUGINS)


def test_a_plugins_false_claim_is_caught():
    alg = get_algorithm("plugin_samples:fine_grids_stay")
    assert alg.grid_independent  # claimed, and false:
    assert {d.view for d in comparison("plugin_samples:fine_grids_stay", 3, 2).disagreements} == _moving_views(3, 12)


def test_an_entry_point_is_tested_when_it_claims(monkeypatch, tmp_path):
    """The parametrisation above takes every installed entry point: one that a distribution registers where the
    tests run is among the algorithms whose claim is checked (n = 3 by default, n = 4 and 5 when slow)."""
    install_dist(tmp_path, "ep_dist", {"ep-sample": "plugin_samples:halfway", "ep-unclaimed": "plugin_samples:unclaimed"})
    monkeypatch.syspath_prepend(str(tmp_path))
    eps, plugins = plugin_names()
    assert eps == ("ep-sample", "ep-unclaimed") and "ep-sample" in plugins and "ep-unclaimed" not in plugins
    params = [p for p in _exhaustive_params(plugins, COSTLY | set(eps)) if p.values[0] == "ep-sample"]
    assert [(p.values[1], bool(p.marks)) for p in params] == [(3, False), (3, False), (4, True), (4, True), (5, True), (5, True)]
    assert compare_grids(get_algorithm("ep-sample"), 3, 12, 2).disagreements == ()


# --- the comparison can fail ------------------------------------------------------------------------------

PAPER = get_algorithm("paper")


class _StaysOnFineGrids(Algorithm):
    """The paper's algorithm on 4n ticks; nobody moves on finer grids."""

    def decide_circle(self, v: CircleView) -> Decision | None:
        return PAPER.decide_circle(v) if v.ticks <= 4 * len(v.offsets) else None


@dataclass(frozen=True)
class _ShortOnFineGrids(Algorithm):
    """The paper's algorithm on 4n ticks; on finer grids each move stops ``short`` ticks before its target."""

    short: int = 1

    def decide_circle(self, v: CircleView) -> Decision | None:
        d = PAPER.decide_circle(v)
        if d is None or v.ticks <= 4 * len(v.offsets):
            return d
        return Decision((d.target - self.short * d.direction) % v.ticks, d.direction, d.polygon, d.routine)


class _RoutineNamesItsGrid(Algorithm):
    """The paper's moves, the routine's name carrying the tick count: only the name differs."""

    def decide_circle(self, v: CircleView) -> Decision | None:
        d = PAPER.decide_circle(v)
        return None if d is None else Decision(d.target, d.direction, d.polygon, f"{d.routine}@{v.ticks}")


@dataclass(frozen=True)
class _ExactPoint(Algorithm):
    """Targets off every grid, exact Fractions: 1/q of the way to the next robot clockwise, its polygon that point
    and the next robot; q = 2 on every grid (grid-independent), or, ``dependent``, 2 on 4n ticks and 3 on finer."""

    dependent: bool = False

    def decide_circle(self, v: CircleView) -> Decision | None:
        q = 3 if self.dependent and v.ticks > 4 * len(v.offsets) else 2
        return Decision(Fraction(v.offsets[1], q), 1, (Fraction(v.offsets[1], q), v.offsets[1]), "exact")


def _moving_views(n, m):
    views = {v for v in all_views(n, m) if PAPER.decide_circle(v) is not None}
    assert views  # else a planted algorithm that changes moves only would agree with its refinement everywhere
    return views


def test_a_grid_dependent_algorithm_is_caught():
    moving = _moving_views(3, 12)
    c = compare_grids(_StaysOnFineGrids("planted-stays"), 3, 12, 2)
    assert {d.view for d in c.disagreements} == moving
    assert all(d.kind is Kind.DIFFERS and d.fine is None for d in c.disagreements)
    assert c.decisions_disagreeing() == 24 * len(moving)


@pytest.mark.parametrize("short, k, kind", [
    (1, 2, Kind.OFF_COARSE_GRID),  # half a coarse tick short
    (2, 2, Kind.DIFFERS),  # one coarse tick short: a tick of the coarse grid, not the coarse decision
    (1, 3, Kind.OFF_COARSE_GRID),
    (3, 3, Kind.DIFFERS),
])
def test_a_move_off_the_coarse_grid_is_told_apart(short, k, kind):
    c = compare_grids(_ShortOnFineGrids("planted-short", short=short), 3, 12, k)
    assert {d.view for d in c.disagreements} == _moving_views(3, 12)
    assert c.views_disagreeing(kind) == c.views_disagreeing()


def test_the_routine_name_counts():
    c = compare_grids(_RoutineNamesItsGrid("planted-name"), 3, 12, 2)
    assert {d.view for d in c.disagreements} == _moving_views(3, 12)


def test_exact_points_off_the_grid_compare_exactly():
    assert compare_grids(_ExactPoint("planted-exact"), 4, 16, 3).disagreements == ()
    # 1/2 against 1/3 of the way: 3/2 scaled by 2 is 3, not 3/3 = 1 (a coarse tick) nor 5/3 (off the coarse grid)
    c = compare_grids(_ExactPoint("planted-exact", dependent=True), 3, 12, 2)
    assert c.views_disagreeing() == c.views == 55
    kinds = {v.offsets[1]: d.kind for d in c.disagreements for v in (d.view,)}
    assert kinds[3] is Kind.DIFFERS and kinds[1] is Kind.OFF_COARSE_GRID


@pytest.mark.parametrize("args", [(3, 12, 1), (3, 12, 0), (3, 13, 2), (1, 12, 2), (3, 0, 2)])
def test_bad_grids_are_input_errors(args):
    with pytest.raises(InputError):
        compare_grids(PAPER, *args)
