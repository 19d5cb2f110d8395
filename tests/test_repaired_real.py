"""``repaired-real``: the repaired rule on real positions (docs/repaired-algorithm.md, "On real positions").

What is asserted: its decisions do not depend on the grid (the scaling test of issue 25, computed
here, not pinned), its targets are exact points (a half tick stays a half tick, and the explorer
reports it), the exact pieces it is built from, and the ladder of n = 3 solved on every rung.
"""

from __future__ import annotations

from fractions import Fraction

import pytest

from model.algorithms import repaired_real as R
from model.algorithms.frame import CircleView
from model.algorithms.grid_independence import compare_grids
from model.algorithms.registry import get_algorithm
from model.algorithms.repaired_boxes import symmetric_box_moves_polygon
from model.algorithms.repaired_geometry import cost, cost_end_of_full_rate, d_star, optimal_set
from model.geometry import all_rings
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import run_sweep
from verify.compare import solved

ALG = get_algorithm("repaired-real")


def _turns(ticks, xs):
    return tuple(Fraction(x, ticks) for x in xs)


@pytest.mark.parametrize("k", [2, 3])
def test_decisions_of_n3_scale_with_the_grid(k):
    assert compare_grids(ALG, 3, 12, k).disagreements == ()


@pytest.mark.slow
@pytest.mark.parametrize("n, ticks", [(4, 16), (5, 20)])
def test_decisions_of_n4_and_n5_scale_with_the_grid(n, ticks):
    assert compare_grids(ALG, n, ticks, 2).disagreements == ()


def test_the_issues_n3_example_is_one_decision_on_both_grids():
    # repaired: on 12 ticks robot 0 of 0,1,6 moves to 10, on 24 ticks (0,2,12) robot 0 stays and robot 1 moves
    for ticks, xs in ((12, (0, 1, 6)), (24, (0, 2, 12)), (36, (0, 3, 18))):
        p = R.plan(_turns(ticks, xs))
        assert [(mv.robot, mv.target) for mv in p.moves] == [(1, Fraction(1, 6))]


def test_a_half_tick_target_stays_exact_and_is_reported_off_the_grid():
    d = ALG.decide_circle(CircleView(16, (0, 3, 4, 15)))  # robot 0 of 0,1,4,5 seen from robot 1
    assert d is not None and d.target == Fraction(-1, 2) % 16 and isinstance(d.target, Fraction)
    s = run_sweep(4, 16, ExploreSettings(ALG), starts=[(0, 1, 4, 5)], with_traces=False).starts[0]
    assert s.off_grid is not None and "off-grid" in s.off_grid
    s = run_sweep(4, 32, ExploreSettings(ALG), starts=[(0, 2, 8, 10)], with_traces=False).starts[0]
    assert s.off_grid is None and solved(s)


def test_the_lookahead_samples_every_breakpoint_and_every_open_piece():
    # robot 0 of 0,2,12,18 @ 32 going back to 27 on {3, 11, 19, 27}: it meets a multiple of 1/8 from
    # another robot or from the polygon after 1, 2, 4 and 5 ticks
    pos = _turns(32, (0, 2, 12, 18))
    ts = R.path_samples(pos, 0, -1, Fraction(5, 32), Fraction(3, 32))
    assert [t * 32 for t in ts] == [Fraction(1, 2), 1, Fraction(3, 2), 2, 3, 4, Fraction(9, 2), 5]


def test_the_snapshot_is_decided_by_the_checked_rule():
    # robot 1 of 0,5,14,20 @ 32 stopped halfway to 6: the checked rule, under the hypothesis of that
    # move, goes on with it, so the move is consistent
    snap = _turns(32, (0, Fraction(11, 2), 14, 20))
    hyp = frozenset({(Fraction(6, 32), 1, Fraction(6, 32))})
    assert [(mv.robot, mv.target) for mv in R.plan(snap, True, hyp).moves] == [(1, Fraction(6, 32))]
    assert R.plan(_turns(32, (0, 5, 14, 20))).moves != ()


@pytest.mark.parametrize("xs, catch_up", [
    # robot 2 of 0,2,14,16 @ 32 arrived at 12 with robot 1 held at 3: 0,3,12,16 is also robot 3's
    # move out of 0,3,12,15, where the pair 0, 15 ranks first by its key but fails rule 5 and the
    # pair 3, 12 moves; read as that pair's move, robot 0 left for 27.5 and the start deadlocked
    ((0, 3, 12, 16), (1, Fraction(4, 32))),
    # robot 1 of 0,5,14,20 @ 32 halfway to 6: read as robot 3's move out of 0,5.5,14,19.5 it sent
    # robot 0 to another polygon (23/128); in that configuration robots 1 and 2 are the ones that move
    ((0, Fraction(11, 2), 14, 20), (1, Fraction(6, 32))),
])
def test_a_catch_up_reads_only_a_pair_that_moves(xs, catch_up):
    pos = _turns(32, xs)
    assert {(b, q) for _, q, b, _ in R._lagging(pos, d_star(pos))} == {(catch_up[0], catch_up[1])}
    assert [(mv.robot, mv.target) for mv in R.plan(pos, False).moves] == [catch_up]


def test_the_i3_start_that_deadlocked_on_32_ticks_is_solved():
    # 0,1,7,8 @ 16 on the second rung; verify synthesize calls it SOLVABLE on 32 ticks
    s = run_sweep(4, 32, ExploreSettings(ALG), starts=[(0, 2, 14, 16)], with_traces=False).starts[0]
    assert s.off_grid is None and solved(s)


def test_a_move_under_the_hypothesis_is_accepted_without_looking_again():
    pos = _turns(32, (0, 5, 14, 20))
    mv = R.RMove(1, Fraction(6, 32), 1, Fraction(1, 32))
    q = Fraction(6, 32)
    assert R._consistent(pos, q, d_star(pos), mv, frozenset({(mv.target, mv.direction, q)}))


@pytest.mark.parametrize("start", [(0, 2, 12, 18), (0, 2, 14, 18)])
def test_the_lookahead_runs_of_issue_25_are_solved_on_32_ticks(start):
    # 0,1,6,9 and 0,1,7,9 @ 16: with only the first sample checked, robot 0 of the first was stopped
    # at 30 and a later Look of robot 1 chose another polygon (min_sum), and robot 1 of the second
    # committed to 6 after heading for 5 (target_invariance)
    s = run_sweep(4, 32, ExploreSettings(ALG), starts=[start], with_traces=False).starts[0]
    assert s.off_grid is None and solved(s)


@pytest.mark.parametrize("xs", [(0, 1, 4, 12), (0, 1, 3, 11), (0, 2, 5, 13), (0, 1, 6, 7)])
def test_the_optimal_set_is_exact_points_and_flat_intervals(xs):
    # checked against the cost itself on a sample eight times finer than the grid of the positions
    pos = _turns(16, xs)
    best = d_star(pos)
    pts, ivs = optimal_set(pos, best)
    for k in range(32):
        q = Fraction(k, 128)
        inside = q in pts or any(lo < q < hi or lo < q + Fraction(1, 4) < hi for lo, hi in ivs)
        assert inside == (cost(pos, q) == best)


def test_the_trail_ends_where_the_robot_would_meet_another():
    # 1,4,8,12 @ 16 and the polygon {0,4,8,12}: moving robot 0 clockwise raises its distance to 0 at the
    # full rate (every other assignment costs far more) until it would meet the robot at 4
    pos = _turns(16, (1, 4, 8, 12))
    assert cost_end_of_full_rate(pos, {0: 1}, Fraction(0), Fraction(1, 16)) == Fraction(3, 16)
    # moving it back towards 0 lowers the cost at once: no trail
    assert cost_end_of_full_rate(pos, {0: -1}, Fraction(0), Fraction(1, 16)) == 0


def test_a_mirror_pair_moving_out_of_step_keeps_no_symmetry_that_moves_the_polygon():
    pos = _turns(16, (0, 1, 3, 4))
    moves = (R.RMove(0, Fraction(12, 16), -1, Fraction(4, 16)), R.RMove(3, Fraction(8, 16), 1, Fraction(4, 16)))
    assert not symmetric_box_moves_polygon(pos, moves, Fraction(0))
    # aimed at a polygon the mirror does not fix, the step-in-step points (k, k) move it
    assert symmetric_box_moves_polygon(pos, moves, Fraction(1, 16))


@pytest.mark.parametrize("k", [1, 2, 3])
def test_every_start_of_n3_is_solved_on_every_rung(k):
    starts = [tuple(k * x for x in r.positions) for r in all_rings(3, 12)]
    sweep = run_sweep(3, 12 * k, ExploreSettings(ALG), starts=starts, with_traces=False)
    assert len(sweep.starts) == 12 and all(solved(s) for s in sweep.starts)


@pytest.mark.slow
def test_the_ladder_of_4_at_16_misses_only_the_i6_starts_on_32_ticks():
    # docs/repaired-algorithm.md, "Measured": on 32 ticks every start but the three I6 ones (UNSOLVABLE
    # there by verify synthesize) is solved, and those deadlock without any other violation
    starts = [tuple(2 * x for x in r.positions) for r in all_rings(4, 16)]
    sweep = run_sweep(4, 32, ExploreSettings(ALG), starts=starts, with_traces=False)
    missed = {s.positions: s for s in sweep.starts if not solved(s)}
    assert set(missed) == {(0, 2, 16, 18), (0, 4, 16, 20), (0, 6, 16, 22)}
    for s in missed.values():
        assert s.off_grid is None and {p for p, v in s.verdicts if v != "holds"} == {"terminates"}
