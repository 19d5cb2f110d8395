"""Every start of 3 robots on the real circle, region by region (docs/continuous.md, issue 26).

The regions are polyhedra over the start gaps (``symbolic_regions``); each is one symbolic search.  The cross-check
against the grid explorer is on rungs k·m: every state the grid explorer reaches from a start lies in the
symbolic reach set of the region (or the single start) that holds it.
"""

from __future__ import annotations

import io
from collections import Counter
from fractions import Fraction
from itertools import combinations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from model.algorithms.registry import get_algorithm
from model.verdicts import Verdict
from scheduler_explorer.symbolic.symbolic_regions import (canonical_gaps, combine, decide_regions, fundamental,
                                                          region_of, split)
from scheduler_explorer.symbolic.symbolic_search import Vars
from scheduler_explorer.symbolic.symbolic_verdicts import cross_check, decide, gaps_of, point_region
from verify.cli import main

PAPER = get_algorithm("paper")
H, R, U = Verdict.HOLDS, Verdict.REFUTED, Verdict.UNKNOWN


@pytest.fixture(scope="module")
def regions3():
    return split(3)


def starts(n, m):
    return [(0,) + rest for rest in combinations(range(1, m), n - 1)]


def positions_of(gaps, m):
    """Tick positions, robot 0 at 0, of gaps given in turns."""
    pos, x = [], Fraction(0)
    for g in gaps:
        pos.append(int(x * m))
        x += g
    return tuple(pos)


@settings(max_examples=80, deadline=None)
@given(st.lists(st.integers(1, 12), min_size=3, max_size=6))
def test_canonical_gaps_is_a_rotation_or_reversal_in_the_fundamental_region(ws):
    total = sum(ws)
    gaps = [Fraction(w, total) for w in ws]
    c = canonical_gaps(gaps)
    n = len(gaps)
    images = {tuple(s[k:] + s[:k]) for s in (gaps, gaps[::-1]) for k in range(n)}
    assert c in images
    v = Vars(n)
    assert fundamental(n).holds({v.a(k): x for k, x in enumerate(c)})


def test_the_regions_of_three_robots(regions3):
    """Measured: 22 regions up to rotation and reflection, 5 points, 11 segments, 6 open triangles (or
    quadrilaterals); the uniform start is one point with no move."""
    assert Counter(r.dimension for r in regions3) == {0: 5, 1: 11, 2: 6}
    uniform = [r for r in regions3 if all(x is None for x in r.first)]
    assert len(uniform) == 1 and uniform[0].dimension == 0


@pytest.mark.parametrize("m", [12, 24, 36, 48])
def test_every_grid_start_lies_in_exactly_one_region(regions3, m):
    """Every start of the ladder's rungs 3 @ 12, 24, 36, 48 is, up to symmetry, in one region (they partition)."""
    for s in starts(3, m):
        region_of(regions3, gaps_of(m, s))


@pytest.mark.parametrize("start,rungs", [((0, 1, 5), (12, 24))])
def test_grid_rungs_lie_in_the_symbolic_reach_set_of_a_start(start, rungs):
    """k = 1, 2: every state the grid explorer reaches from the start scaled onto k·12 ticks is a symbolic state."""
    res = decide(PAPER, 3, point_region(3, gaps_of(12, start)), "t")
    assert res.search.complete
    for m in rungs:
        checked, outside = cross_check(res.search, m, [x * m // 12 for x in start], PAPER)
        assert checked > 0 and outside == []


@pytest.mark.slow
def test_grid_rungs_lie_in_the_symbolic_reach_set_of_their_region(regions3):
    """A 2-dimensional region searched once: every start of 3 @ 12 and 3 @ 24 in it, explored on the grid, reaches
    only states of the region's symbolic reach set."""
    reg = next(r for r in regions3 if r.dimension == 2
               and any(region_of(regions3, gaps_of(12, s)) == regions3.index(r) for s in starts(3, 12)))
    res = decide(PAPER, 3, reg.poly, "t")
    assert res.search.complete
    k = regions3.index(reg)
    tried = 0
    for m in (12, 24):
        for s in starts(3, m):
            gaps = canonical_gaps(gaps_of(m, s))
            if region_of(regions3, gaps) != k:
                continue
            checked, outside = cross_check(res.search, m, positions_of(gaps, m), PAPER)
            assert checked > 0 and outside == []
            tried += 1
    assert tried >= 2


@pytest.mark.slow
def test_every_start_of_three_robots_holds_on_the_real_circle(regions3):
    """Every region reaches its fixpoint with no violation and no Look cycle: HOLDS for every start, agreeing
    with the ladder 3 @ 12, 24, 36, 48 (no violation on any rung)."""
    rvs = decide_regions(PAPER, 3, regions=regions3)
    for rv in rvs:
        assert rv.result.search.complete
        assert rv.verdicts == {"collision_free": H, "min_sum": H, "terminates": H}
    for prop in ("collision_free", "min_sum", "terminates"):
        assert combine(rv.verdicts[prop] for rv in rvs) is H


def test_combine():
    assert combine([H, H]) is H and combine([H, U]) is U and combine([U, R]) is R and combine([]) is U


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(a) for a in argv], out, err)
    return rc, out.getvalue(), err.getvalue()


def test_explore_continuous_is_verify_continuous():
    """One implementation: the same output and exit code, ticks or fractions of a turn."""
    a = run("explore", "--continuous", "0,1,5", "--ticks", "12")
    b = run("continuous", "0,1,5", "--ticks", "12")
    assert a[0] == b[0] == 0
    strip = lambda text: [ln for ln in text.splitlines() if "solver checks" not in ln]  # noqa: E731 (times differ)
    assert strip(a[1]) == strip(b[1])
    c = run("explore", "--continuous", "0,1/12,5/12")
    assert c[0] == 0 and strip(c[1])[1:] == strip(a[1])[1:]


@pytest.mark.parametrize("argv", [
    ("explore", "--continuous", "0,1,5", "--ticks", "12", "--rigid"),
    ("explore", "--continuous", "0,1,5", "--ticks", "12", "--ladder", "2"),
    ("explore", "--continuous", "0,1,5", "--ticks", "12", "--algorithm", "repaired"),
    ("explore", "--continuous", "0,1,5", "--ticks", "12", "--properties", "reaches_optimum"),
    ("continuous", "0,1,5", "--ticks", "12", "--all", "3"),
    ("continuous", "0,1,1", "--ticks", "12"),
    ("continuous", "--all", "2"),
])
def test_bad_continuous_input_is_one_line_exit_2(argv):
    rc, out, err = run(*argv)
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_cli_all_prints_each_region_as_a_polyhedron(regions3, monkeypatch):
    """--all N: one block per region (its polyhedron over the gaps, its search, its verdicts), then the verdicts
    of every start; here on two of the 22 regions (the uniform point and a 5-state point), so that it is fast."""
    import scheduler_explorer.symbolic.symbolic_regions as sr

    few = [regions3[0], regions3[3]]
    monkeypatch.setattr(sr, "split", lambda n, region=None, stats=None: few)
    rc, out, err = run("continuous", "--all", "3")
    assert rc == 0
    assert "in 2 regions" in out and "region 1 (dimension 0): a0 >= a1, a1 >= a2, 2*a0 = a1 + a2" in out
    assert out.count("fixpoint") == 2 and out.rstrip().endswith("terminates      holds")
