"""Decisions on real positions (model/algorithms/real.py): the grid decision, scaled; no walk over ticks."""

from __future__ import annotations

import builtins
import importlib
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from model.algorithms.real import RealDecisions, is_symmetric, is_uniform, real_anchored_costs, real_matching_cost
from model.algorithms.registry import get_algorithm
from model.costs import anchored_costs, brute_force_optimum
from model.errors import InputError
from model.geometry import Ring, all_rings
from scheduler_explorer.domain.oracle import DomainSpec, NaiveOracle

PAPER = get_algorithm("paper")
ONE = Fraction(1)


def _grid_choices(alg, m, positions):
    """The explorer's decisions on ticks, as fractions of a turn."""
    out = []
    for cs in NaiveOracle(alg, DomainSpec("circle", m)).choices(positions):
        out.append(tuple(None if c is None else (Fraction(c[0], m), c[1], tuple(Fraction(v, m) for v in c[2]))
                         for c in cs))
    return tuple(out)


@pytest.mark.parametrize("name", ["paper", "bug-no-free-path", "bug-longer-arc", "bug-orientation-tie"])
@pytest.mark.parametrize("n,m", [(3, 12), (4, 16), pytest.param(5, 20, marks=pytest.mark.slow)])
def test_real_decisions_are_the_grid_decisions(name, n, m):
    alg = get_algorithm(name)
    real = RealDecisions(alg)
    rings = all_rings(n, m)
    for ring in rings:
        pos = tuple(Fraction(x, m) for x in ring.positions)
        assert real.choices(pos) == _grid_choices(alg, m, ring.positions), ring.positions
        assert real.d_star(pos) == Fraction(min(anchored_costs(ring)), m)
    assert len(rings) == {12: 12, 16: 72, 20: 406}[m]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(all_rings(4, 16) + all_rings(3, 12)), st.fractions(0, 1), st.booleans(), st.integers(2, 5))
def test_an_isometry_by_any_rational_maps_the_decisions(ring, shift, mirror, k):
    """Decisions are equivariant under every rotation and reflection of the real circle, and a
    configuration on k times the grid decides as the coarse one: the cache keyed by gaps is sound."""
    m = ring.ticks
    real = RealDecisions(PAPER)
    sign = -1 if mirror else 1
    base = tuple(Fraction(x, m) for x in ring.positions)
    moved = tuple(sorted((sign * x + shift) % ONE for x in base))
    got = real.choices(moved)
    want = real.choices(base)
    # robot at x goes to sign * x + shift: compare robot by robot through that map
    for x, cs in zip(base, want):
        j = moved.index((sign * x + shift) % ONE)
        img = {None if c is None else ((sign * c[0] + shift) % ONE, sign * c[1],
                                       tuple(sorted((sign * v + shift) % ONE for v in c[2]))) for c in cs}
        assert set(got[j]) == img
    assert real.d_star(moved) == real.d_star(base)
    fine = Ring(k * m, tuple(k * x for x in ring.positions))
    assert _grid_choices(PAPER, k * m, fine.positions) == want


def test_grid_dependent_algorithms_are_refused():
    with pytest.raises(InputError, match="grid-dependent"):
        RealDecisions(get_algorithm("repaired"))


MODEL_MODULES = ("model.views", "model.symmetry", "model.costs", "model.classes", "model.geometry",
                 "model.algorithms.circle", "model.algorithms.frame", "model.algorithms.registry",
                 "model.algorithms.real")


class TickWalk(AssertionError):
    pass


@pytest.fixture
def no_tick_loops(monkeypatch):
    """Every ``range`` in the model's modules limited to 2n items (n = 4 here): a loop over the ticks
    of a grid of millions fails at once instead of running."""
    def guarded(*a):
        r = builtins.range(*a)
        if len(r) > 8:
            raise TickWalk(f"range{a}")
        return r

    for name in MODEL_MODULES:
        monkeypatch.setattr(importlib.import_module(name), "range", guarded, raising=False)


def test_decisions_never_walk_the_ticks(no_tick_loops):
    """The claim the real-position decisions rest on: views, symmetry, costs, classes and the paper's
    plan are integer arithmetic over the n positions.  Here the least grid has about 10^12 ticks."""
    real = RealDecisions(PAPER)
    big = Fraction(1, 999_999_937 * 1000)
    pos = (Fraction(0), Fraction(1, 16) + big, Fraction(1, 8), Fraction(1, 4) - 3 * big)
    cs = real.choices(pos)
    assert sum(c is not None for r in cs for c in r) >= 1
    assert real.d_star(pos) > 0
    assert len(real_anchored_costs(pos)) == 4 and not is_uniform(pos)
    assert real_matching_cost(pos, (Fraction(0), Fraction(1, 4), Fraction(1, 2), Fraction(3, 4))) >= real.d_star(pos)
    assert not is_symmetric(pos)


def test_the_tick_guard_catches_a_tick_loop(no_tick_loops):
    """The guard is real: the brute force, which does walk rotations tick by tick, trips it."""
    with pytest.raises(TickWalk):
        brute_force_optimum(Ring(64, (0, 4, 8, 16)))  # m/n = 16 rotations


def test_a_configuration_between_ticks_decides():
    """Off every tick of the start's grid: a robot at 1/3 of a tick of 16 (least grid 48·4)."""
    real = RealDecisions(PAPER)
    pos = (Fraction(0), Fraction(1, 16), Fraction(1, 8), Fraction(13, 48))
    ring = Ring(48, (0, 3, 6, 13))
    assert real.choices(pos) == _grid_choices(PAPER, 48, ring.positions)
    assert real.d_star(pos) == Fraction(min(anchored_costs(ring)), 48)
