"""The repaired algorithm (model/algorithms/repaired.py): the counterexamples that motivated each departure
from the paper, pinned sweeps, equivariance, and the side-by-side helpers of ``verify.check``.

The ledgers of n = 3..6 are pinned by verify/expectations/repaired-n*.json (CI runs ``verify check --expect``).
Here every start of n = 3 (12, 18, 24 ticks) and n = 4 (16 ticks) with its solved counts per class, and, slow,
n = 4 at 24 ticks, n = 5 and n = 7; every sweep also asserts that no start is made worse.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from model.algorithms import repaired
from model.algorithms.frame import circle_to_world, circle_view
from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.costs import d_star, is_invariant, matching_cost
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from model.errors import InputError
from model.geometry import Ring, all_rings
from model.symmetry import symmetry_group
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.sweeps.sweep import run_sweep
from verify.args import algorithm_names
from verify.compare import invariant_on_ticks, solved, solved_starts

REPAIRED = get_algorithm("repaired")
PAPER = get_algorithm("paper")
HOLDS = dict.fromkeys(PROPERTY_NAMES, "holds")  # every property the explorer checks


def verdicts(alg, ticks, positions):
    e = explore_start(ticks, positions, ExploreSettings(alg))
    return {p: v.value for p, v in e.verdicts().items()}


# --- each departure from the paper, by the start that motivated it (docs/repaired-algorithm.md) -----------

@pytest.mark.parametrize("ticks, start, paper_fails", [
    (16, (0, 1, 5, 6), {"terminates"}),  # I3 with an invariant optimal polygon: the paper stops
    (24, (0, 2, 4, 12, 14, 16), {"terminates"}),  # I5, not uniform: the paper stops
    (24, (0, 1, 2, 12, 13, 14), {"terminates"}),  # I5, not uniform
    (16, (0, 2, 4, 7), {"min_sum", "target_invariance", "terminates"}),  # I1'': AsymM1dMinSumC's stale polygon
    (16, (0, 1, 2, 6), {"terminates"}),  # I1'': AsymM1dMinSumC drives the run into an I3 configuration
    (24, (0, 2, 4, 6, 8, 16), {"terminates"}),  # I2 at n = 6: SymU1dMinSumC deadlocks
    (16, (0, 1, 3, 4), {"terminates"}),  # I3 whose mirror pair must travel 4 ticks each: catch-up (rule 3)
    (24, (0, 1, 5, 6), {"terminates"}),  # the same at 6 ticks each: the pair with the longer trail goes on
])
def test_the_repaired_algorithm_solves_the_starts_that_motivated_it(ticks, start, paper_fails):
    paper = verdicts(PAPER, ticks, start)
    assert {p for p, v in paper.items() if v != "holds"} == paper_fails
    assert verdicts(REPAIRED, ticks, start) == HOLDS


def test_a_start_whose_invariant_polygons_are_on_half_ticks_is_left_alone():
    # 0,1,6,11 @ 16: its one invariant optimal polygon has vertices at 2.5, 6.5, ...; no run on 16 ticks
    # reaches it, and the robots do not move (a deadlock, but no collision and no min_sum violation).
    ring = Ring(16, (0, 1, 6, 11))
    assert classify(ring).has_invariant_optimal_polygon and not invariant_on_ticks(classify(ring))
    assert repaired.plan(ring).routine == "stop:no-invariant-polygon"
    assert verdicts(REPAIRED, 16, ring.positions) == dict(HOLDS, terminates="violated")
    # on twice the ticks the polygon is on the grid, and it is reached
    assert verdicts(REPAIRED, 32, (0, 2, 12, 22)) == HOLDS


# --- sweeps ---------------------------------------------------------------------------------------------

def _sweep(n, ticks):
    res = run_sweep(n, ticks, ExploreSettings(REPAIRED), with_traces=False)
    by = {}
    for s in res.starts:
        c = classify(Ring(ticks, s.positions))
        row = by.setdefault(c.subclass, [0, 0, 0])
        row[0] += 1
        row[1] += int(invariant_on_ticks(c))
        row[2] += int(solved(s))
        # no start is made worse: whatever else happens, nobody collides and every tick is optimal
        assert s.verdict("collision_free") == "holds" and s.verdict("min_sum") == "holds", s.positions
        assert s.verdict("target_invariance") == "holds", s.positions
        assert s.complete, s.positions
    return {k: tuple(v) for k, v in sorted(by.items())}


def test_n3_every_start_is_solved():
    assert _sweep(3, 12) == {"I1'": (4, 4, 4), "I1''": (3, 3, 3), "I2": (4, 4, 4), "I5": (1, 1, 1)}


def test_n4_pinned_solved_per_class():
    # (starts, with an invariant optimal polygon on ticks, solved); the paper solves 31 / 3 / 0 / 1 / 0
    assert _sweep(4, 16) == {"I1''": (44, 44, 44), "I2": (3, 3, 3), "I3": (21, 9, 9), "I5": (1, 1, 1),
                             "I6": (3, 1, 0)}


@pytest.mark.parametrize("ticks", [18, 24])
def test_n3_on_finer_grids_every_start_is_solved(ticks):
    got = _sweep(3, ticks)
    assert all(solved == starts for starts, _, solved in got.values()), got


@pytest.mark.slow
def test_n4_at_24_ticks_pinned_solved_per_class():
    # every start verify synthesize calls SOLVABLE on this grid (221) is solved
    assert _sweep(4, 24) == {"I1''": (190, 190, 190), "I2": (5, 5, 5), "I3": (55, 25, 25), "I5": (1, 1, 1),
                             "I6": (5, 2, 0)}


@pytest.mark.slow
def test_n5_every_start_is_solved():
    got = _sweep(5, 20)
    assert all(solved == starts for starts, _, solved in got.values()), got


@pytest.mark.slow
def test_n7_every_start_is_solved():
    # _sweep asserts for every start that nothing is made worse (no collision, every tick optimal)
    got = _sweep(7, 28)
    assert sum(v[0] for v in got.values()) == 21_287
    assert all(solved == starts for starts, _, solved in got.values()), got


def test_solved_starts_lists_the_i3_starts_the_repaired_algorithm_solves():
    got = solved_starts(4, 16, "I3")
    assert (0, 1, 5, 6) in got and (0, 1, 3, 4) in got and (0, 1, 2, 3) not in got
    assert len(got) == 9
    assert solved_starts(4, 16, "I3", "paper") == ()


# --- the rule itself --------------------------------------------------------------------------------------

def test_a_mirror_pair_moved_unequally_catches_up_on_the_polygon_of_the_symmetric_start():
    # 0,1,3,4 @ 16: the pair 0, 4 goes out to 12 and 8 on {0, 4, 8, 12}.  After robot 0's first tick all
    # three optimal polygons are still optimal; the greedy rank chose {3, 7, 11, 15} there, against the
    # move robot 4 may still hold.  The catch-up candidate moves robot 4 on instead, to 8.
    start = repaired.plan(Ring(16, (0, 1, 3, 4)))
    assert start.polygon == (0, 4, 8, 12) and {(mv.target, mv.direction) for mv in start.moves} == {(12, -1), (8, 1)}
    after = repaired.plan(Ring(16, (1, 3, 4, 15)))
    assert after.polygon == (0, 4, 8, 12)
    assert [(after.moves[0].robot, after.moves[0].target)] == [(2, 8)] and len(after.moves) == 1
    # equal progress: the pair with the trail (it may still be moving) goes on, not the pair 1, 3
    equal = repaired.plan(Ring(16, (1, 3, 5, 15)))
    assert {mv.target for mv in equal.moves} == {8, 12}


@pytest.mark.parametrize("start", [
    (0, 1, 2, 4, 5, 6), (0, 1, 3, 4, 10, 18),  # I3, n = 6: not solved before the catch-up candidates
    (0, 1, 2, 4, 6, 22),  # I1'': kept solved by rule 4's check of the snapshots on the way
])
def test_six_robots_the_starts_the_catch_up_rule_is_for(start):
    assert verdicts(REPAIRED, 24, start) == HOLDS


def test_the_polygon_fixed_is_optimal_invariant_and_on_ticks():
    for ring in all_rings(4, 16):
        p = repaired.plan(ring)
        if not p.moves:
            continue
        assert matching_cost(ring.positions, p.polygon, 16) == d_star(ring)
        assert is_invariant(p.polygon, symmetry_group(ring), 16)
        for mv in p.moves:
            assert mv.target in p.polygon


rings = st.integers(3, 6).flatmap(lambda n: st.sets(st.integers(0, 4 * n - 1), min_size=n, max_size=n).map(
    lambda s, n=n: Ring(4 * n, tuple(sorted(s)))))


@settings(max_examples=40, deadline=None)
@given(rings, st.integers(0, 100), st.sampled_from((1, -1)))
def test_decisions_do_not_depend_on_where_the_ring_is_seen_from(ring, shift, sign):
    # the same configuration rotated / reflected gives the same decisions, moved along
    m = ring.ticks
    moved = Ring(m, tuple(sorted((sign * x + shift) % m for x in ring.positions)))
    for i, x in enumerate(ring.positions):
        j = moved.positions.index((sign * x + shift) % m)
        for o in (1, -1):
            d = REPAIRED.decide_circle(circle_view(ring, i, o))
            e = REPAIRED.decide_circle(circle_view(moved, j, o * sign))
            assert (d is None) == (e is None)
            if d is not None:
                dw, ew = circle_to_world(d, ring, i, o), circle_to_world(e, moved, j, o * sign)
                assert ew.target == (sign * dw.target + shift) % m and ew.direction == sign * dw.direction


def test_the_repaired_algorithm_takes_no_options():
    with pytest.raises(InputError, match="no interpretation options"):
        get_algorithm("repaired", {"unsolvable": "proceed"})
    assert REPAIRED.options == {}


def test_algorithm_lists():
    assert algorithm_names("paper") == ["paper"]
    assert algorithm_names("paper, repaired") == ["paper", "repaired"]
    assert algorithm_names("repaired,table:a,b.json") == ["repaired", "table:a,b.json"]
    for bad in ("", "paper,", ",paper", "paper,,repaired", "paper,paper"):
        with pytest.raises(InputError):
            algorithm_names(bad)
