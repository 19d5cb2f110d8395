"""Every configuration of small rings: pinned class counts, checked against tests/brute.py.

The numbers below were computed once with ``model.classes.classify`` and
cross-checked with the independent brute force of ``tests/brute.py`` (which
agreed on every configuration).  A change in any of them means the model's
notion of D*, extremal robot, symmetry or class has changed.

Counts are of configurations up to rotation and reflection
(``model.geometry.all_rings``).  ``has_invariant_optimal_polygon`` is the model's notion (some
optimal polygon invariant under the whole symmetry group, see model.classes);
at these sizes every start has one, including all of I3
and I6, which the paper's Table tab:config-summary lists as unsolvable.
"""

from __future__ import annotations

import sys
from collections import Counter
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import brute  # noqa: E402  (tests/brute.py)

from model.classes import classify  # noqa: E402
from model.geometry import all_rings  # noqa: E402

# (n, m): (configurations, per subclass, solvable per class, uniform, non-uniform I5).
# Where from: model.classes on all_rings, and independently tests/brute.py (test_pinned_counts_match_brute below
# recomputes them from first principles); the configuration counts are Burnside's (verify/check.py).
PINNED = {
    (3, 12): (12, {"I1'": 4, "I1''": 3, "I2": 4, "I5": 1},
              {"I1": 7, "I2": 4, "I5": 1}, 1, 0),
    (4, 16): (72, {"I1''": 44, "I2": 3, "I3": 21, "I5": 1, "I6": 3},
              {"I1": 44, "I2": 3, "I3": 21, "I5": 1, "I6": 3}, 1, 0),
    (5, 20): (406, {"I1'": 185, "I1''": 185, "I2": 35, "I5": 1},
              {"I1": 370, "I2": 35, "I5": 1}, 1, 0),
    (6, 12): (50, {"I1''": 29, "I2": 4, "I3": 13, "I4": 1, "I5": 2, "I6": 1},
              {"I1": 29, "I2": 4, "I3": 13, "I4": 1, "I5": 2, "I6": 1}, 1, 1),
    (6, 18): (561, {"I1''": 474, "I2": 12, "I3": 66, "I4": 3, "I5": 4, "I6": 2},
              {"I1": 474, "I2": 12, "I3": 66, "I4": 3, "I5": 4, "I6": 2}, 1, 3),
}
# Heavier sweeps (model only), run with -m slow.
PINNED_SLOW = {
    (6, 24): (2920, {"I1''": 2693, "I2": 25, "I3": 187, "I4": 7, "I5": 5, "I6": 3},
              {"I1": 2693, "I2": 25, "I3": 187, "I4": 7, "I5": 5, "I6": 3}, 1, 4),
    (8, 16): (440, {"I1''": 368, "I2": 16, "I3": 48, "I4": 2, "I5": 2, "I6": 4},
              {"I1": 368, "I2": 16, "I3": 48, "I4": 2, "I5": 2, "I6": 4}, 1, 1),
}


def ids(size):
    return f"n{size[0]}_m{size[1]}"


@lru_cache(maxsize=None)
def classified(n, m):
    return tuple(classify(r) for r in all_rings(n, m))


def tally(cs):
    return (
        len(cs),
        dict(Counter(c.subclass for c in cs)),
        dict(Counter(c.cls for c in cs if c.has_invariant_optimal_polygon)),
        sum(c.uniform for c in cs),
        sum(1 for c in cs if c.cls == "I5" and not c.uniform),
    )


@pytest.mark.parametrize("size", list(PINNED), ids=ids)
def test_pinned_class_counts(size):
    assert tally(classified(*size)) == PINNED[size]


@pytest.mark.slow
@pytest.mark.parametrize("size", list(PINNED_SLOW), ids=ids)
def test_pinned_class_counts_slow(size):
    assert tally(classified(*size)) == PINNED_SLOW[size]


def test_pins_are_consistent():
    for total, sub, solv, uniform, _ in {**PINNED, **PINNED_SLOW}.values():
        assert sum(sub.values()) == total
        per_class = Counter()
        for k, v in sub.items():
            per_class["I1" if k.startswith("I1") else k] += v
        assert all(solv.get(k, 0) <= v for k, v in per_class.items())
        assert uniform == 1  # exactly one regular n-gon up to rotation


@lru_cache(maxsize=None)
def brute_reports(n, m):
    return {r: brute.report(r) for r in all_rings(n, m)}


def brute_tally(n, m):
    reports = list(brute_reports(n, m).values())
    return (
        len(reports),
        dict(Counter(b.subclass for b in reports)),
        dict(Counter(b.cls for b in reports if b.has_invariant_optimal_polygon)),
        sum(b.uniform for b in reports),
        sum(1 for b in reports if b.cls == "I5" and not b.uniform),
    )


@pytest.mark.parametrize("size", [(3, 12), (4, 16), (5, 20), (6, 12)], ids=ids)
def test_pinned_counts_match_brute(size):
    assert brute_tally(*size) == PINNED[size]


@pytest.mark.slow
def test_pinned_counts_match_brute_6_18():
    assert brute_tally(6, 18) == PINNED[(6, 18)]


def fr(polys):
    return [tuple(Fraction(v) for v in p) for p in polys]


def assert_agrees_with_brute(c):
    r = c.ring
    b = brute_reports(r.n, r.ticks)[r]
    assert c.cls == b.cls and c.subclass == b.subclass, r
    assert c.d_star == b.d_star == brute.global_optimum(r), r
    assert c.extremal_positions() == b.extremal, r
    assert fr(c.optimal_polygons) == fr(b.optimal_polygons), r
    assert c.reflections == b.reflections and c.rotation_order == b.rotation_order, r
    assert c.uniform == b.uniform and c.has_invariant_optimal_polygon == b.has_invariant_optimal_polygon, r
    if c.reflections:
        assert fr(c.invariant_optimal_polygons) == fr(b.invariant_optimal_polygons), r
    else:
        assert set(fr(c.invariant_optimal_polygons)) <= set(fr(b.invariant_optimal_polygons)), r


@pytest.mark.parametrize("size", [(4, 16), (5, 20)], ids=ids)
def test_classify_agrees_with_brute_everywhere(size):
    """Every configuration of (4,16) and (5,20): classify == brute force, and
    D* (Result r-2) == the optimum over all rotations and all bijections."""
    for c in classified(*size):
        assert_agrees_with_brute(c)


@pytest.mark.slow
def test_classify_agrees_with_brute_everywhere_6_18():
    for c in classified(6, 18):
        assert_agrees_with_brute(c)


def test_odd_n_has_no_i3_and_even_n_no_i1_prime():
    """Two regularities the pinned tables show, asserted on their own so that a
    change is easy to read: with n odd, the robot on a single line of symmetry
    is always extremal (no I3); with n even, an asymmetric start never has a
    unique extremal robot (no I1')."""
    for n, m in PINNED:
        subs = Counter(c.subclass for c in classified(n, m))
        if n % 2:
            assert subs["I3"] == 0 and subs["I6"] == 0
        else:
            assert subs["I1'"] == 0
