"""The symbolic explorer of the real circle (docs/continuous.md): pieces, search, witnesses, cross-check."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from model.algorithms.frame import circle_view
from model.algorithms.registry import get_algorithm
from model.costs import d_star
from model.errors import InputError
from model.geometry import Ring
from model.verdicts import Verdict
from scheduler_explorer.symbolic import symbolic_decision as sd
from scheduler_explorer.symbolic.symbolic_linear import Lin, Poly, ge, gt
from scheduler_explorer.symbolic.symbolic_paths import CONCRETE, pieces
from scheduler_explorer.symbolic.symbolic_search import Vars, simplex
from scheduler_explorer.symbolic.symbolic_verdicts import cross_check, decide, gaps_of, point_region
from scheduler_explorer.symbolic.symbolic_witness import replay

PAPER = get_algorithm("paper")


@st.composite
def grid_configs(draw):
    n = draw(st.integers(3, 5))
    m = n * draw(st.integers(2, 8))
    pos = tuple(sorted(draw(st.sets(st.integers(0, m - 1), min_size=n, max_size=n))))
    return Ring(m, pos)


@settings(max_examples=60, deadline=None)
@given(grid_configs())
def test_rewritten_decision_is_the_models(ring):
    """The symbolic engine's decision function, run on exact numbers, is circle.decide robot by robot, frame by frame."""
    m = ring.ticks
    for i in range(ring.n):
        for o in (1, -1):
            d = PAPER.look_circle(ring, i, o)
            s = sd.decide(CONCRETE, [Fraction(x, m) for x in circle_view(ring, i, o).offsets])
            assert (d is None) == (s is None)
            if s is not None:
                assert o * s.direction == d.direction
                assert (ring.positions[i] + o * s.direction * s.distance * m) % m == d.target
    p = [Fraction(x - ring.positions[0], m) for x in ring.positions]
    assert sd.d_star(CONCRETE, p) == Fraction(d_star(ring), m)


def _gap_context(n):
    v = Vars(n)
    return v, Poly(()) & simplex(v, v.g)


@pytest.mark.slow
def test_pieces_partition_the_simplex_and_agree_with_the_model():
    """n = 3: every grid configuration lies in exactly one piece of robot 0's decision, and the piece's affine
    distance is the model's."""
    v, ctx = _gap_context(3)
    ps = pieces(lambda K: sd.decide(K, v.view(0, 1)), ctx)
    assert 30 < len(ps) < 200  # measured: 69 paths, 32 with a move (docs/continuous.md)
    m = 24
    for a in range(1, m):
        for b in range(1, m - a):
            ring = Ring(m, (0, a, a + b))
            point = {v.g(0): Fraction(a, m), v.g(1): Fraction(b, m), v.g(2): Fraction(m - a - b, m)}
            hits = [pc for pc in ps if pc.cond.holds(point)]
            assert len(hits) == 1
            d = PAPER.look_circle(ring, 0, 1)
            got = hits[0].result
            assert (d is None) == (got is None)
            if got is not None:
                assert (got.direction * Lin.of(got.distance).value(point) * m) % m == d.target


def test_fourier_motzkin_keeps_strictness():
    p = Poly(()) & [gt(Lin.var(0), Lin.var(1)), ge(Lin.var(1), 0), ge(1, Lin.var(0))]
    q = p.eliminate(1)  # exists y: 0 <= y < x <= 1  <=>  0 < x <= 1
    assert q.holds({0: Fraction(1)}) and not q.holds({0: Fraction(0)}) and q.holds({0: Fraction(1, 3)})


@pytest.mark.parametrize("start,rungs", [((0, 1, 5), (12,)),
                                         pytest.param((0, 2, 3), (12, 24, 36), marks=pytest.mark.slow)])
def test_n3_grid_starts_hold_on_the_real_circle_and_contain_the_grid(start, rungs):
    res = decide(PAPER, 3, point_region(3, gaps_of(12, start)), "t")
    assert res.search.complete
    assert res.verdicts == {"collision_free": Verdict.HOLDS, "min_sum": Verdict.HOLDS, "terminates": Verdict.HOLDS}
    for m in rungs:
        checked, outside = cross_check(res.search, m, [x * m // 12 for x in start], PAPER)
        assert checked > 0 and outside == []


@pytest.fixture(scope="module")
def n4_refuted():
    return decide(PAPER, 4, point_region(4, gaps_of(16, (0, 3, 6, 10))), "t", stop_on=("min_sum",))


@pytest.mark.slow
def test_n4_start_refuted_with_a_replayed_witness(n4_refuted):
    """0,3,6,10 @ 16: min_sum holds on 16 ticks and fails on 32; the real circle refutes it."""
    res = n4_refuted
    assert res.verdicts["min_sum"] == Verdict.REFUTED
    w = res.witnesses["min_sum"]
    assert w.confirmed and w.delta > 0
    assert replay(PAPER, w.start, w.steps, w.delta, "min_sum") == "min_sum"
    # the witness is not a 16-tick execution: some stop is off that grid
    assert any(s.to is not None and (s.to * 16).denominator != 1 for s in w.steps)


@pytest.mark.slow
def test_a_tampered_witness_does_not_replay(n4_refuted):
    w = n4_refuted.witnesses["min_sum"]
    look = w.steps[0]
    bad = (type(look)("look", look.robot, look.target + Fraction(1, 1000), look.direction),) + w.steps[1:]
    with pytest.raises(ValueError):
        replay(PAPER, w.start, bad, w.delta, "min_sum")


def test_other_algorithms_are_refused():
    with pytest.raises(InputError):
        decide(get_algorithm("bug-longer-arc"), 3, point_region(3, gaps_of(12, (0, 1, 5))), "t")


def test_cli_continuous():
    import io

    from verify.cli import main

    out, err = io.StringIO(), io.StringIO()
    assert main(["continuous", "0,1,5", "--ticks", "12"], out, err) == 0
    text = out.getvalue()
    assert "fixpoint" in text and "min_sum" in text


def test_stop_when_all_leaves_a_fixpoint_without_violations_complete():
    """--stop-when-all ends the search only once each property has a violation: with none, it is a fixpoint."""
    res = decide(PAPER, 3, point_region(3, gaps_of(12, (0, 1, 5))), "t", stop_all=("min_sum", "terminates"))
    assert res.search.complete and res.verdicts["terminates"] == Verdict.HOLDS


@pytest.mark.slow
def test_n4_start_refuted_on_min_sum_and_terminates_in_one_run():
    """0,1,2,4 @ 16: one search yields both a min_sum witness and a deadlock, each replayed exactly."""
    res = decide(PAPER, 4, point_region(4, gaps_of(16, (0, 1, 2, 4))), "t", stop_all=("min_sum", "terminates"))
    assert not res.search.complete
    for prop in ("min_sum", "terminates"):
        assert res.verdicts[prop] == Verdict.REFUTED
        w = res.witnesses[prop]
        assert replay(PAPER, w.start, w.steps, w.delta, prop) == prop


def test_a_deadlock_reached_through_a_min_sum_violation_replays_as_a_deadlock():
    """0,3,6,10 @ 16: the search's deadlock witness breaks min_sum on the way (the replay used to stop there
    and call the witness a defect); it is still an execution ending in a deadlock, and min_sum is reported
    for the same steps when asked."""
    from scheduler_explorer.simulation.continuous import RealStep

    F = Fraction
    start = (F(0), F(3, 16), F(3, 8), F(5, 8))
    steps = (RealStep("look", 1, F(1, 8), -1), RealStep("move", 1, to=F(45, 256)),
             RealStep("look", 2, F(109, 256), 1), RealStep("move", 1, to=F(1, 8)),
             RealStep("look", 0, F(7, 8), -1), RealStep("move", 0, to=F(117, 128)), RealStep("stop", 0),
             RealStep("move", 2, to=F(53, 128)), RealStep("stop", 2))
    assert replay(PAPER, start, steps, F(3, 256), "terminates") == "terminates"
    assert replay(PAPER, start, steps, F(3, 256), "min_sum") == "min_sum"
    assert replay(PAPER, start, steps[:-1], F(3, 256), "terminates") == "min_sum"  # robot 2 still under way
