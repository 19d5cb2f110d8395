"""proofs.enumeration's shared per-start work: the half-tick costs and optimal assignments against every
bijection, and the one pass over the starts (``decide_circles``) against deciding claim by claim."""

from __future__ import annotations

from fractions import Fraction
from itertools import permutations

import pytest

from model.classes import classify
from model.costs import brute_matching_cost
from model.geometry import Ring, all_rings
from proofs import enumeration
from verify.ledger import CLAIMS

GRIDS = ((2, 4), (3, 6), (3, 9), (4, 8), (4, 12), (5, 10))
CIRCLE_CLAIMS = [c for c in CLAIMS if c.enumeration == "circle"]


def _rotation(ring: Ring, theta: Fraction) -> list[Fraction]:
    return [theta + j * Fraction(ring.ticks, ring.n) for j in range(ring.n)]


def _rings():
    return [r for n, m in GRIDS for r in all_rings(n, m)]


def test_half_grid_costs_are_the_cheapest_of_every_bijection():
    for r in _rings():
        want = [(Fraction(k, 2), 2 * brute_matching_cost(r.positions, _rotation(r, Fraction(k, 2)), r.ticks))
                for k in range(2 * r.ticks // r.n)]
        assert enumeration._half_grid_costs(r) == want, r


def test_optimal_assignments_are_every_bijection_of_least_cost():
    for r in _rings():
        thetas = [Fraction(k, 2) for k in range(2 * r.ticks // r.n)]
        best = min(brute_matching_cost(r.positions, _rotation(r, t), r.ticks) for t in thetas)
        want = set()
        for t in thetas:
            verts = [v % r.ticks for v in _rotation(r, t)]
            for perm in permutations(verts):
                if sum(min((x - v) % r.ticks, (v - x) % r.ticks) for x, v in zip(r.positions, perm)) == best:
                    want.add((tuple(sorted(verts)), perm))
        got = list(enumeration._optimal_assignments(r))
        assert len(got) == len(set(got)) and set(got) == want, r


@pytest.mark.parametrize("n, m", [(4, 12), (5, 10), (5, 20)])
def test_one_pass_decides_as_claim_by_claim(n, m):
    cs = {r.positions: classify(r) for r in all_rings(n, m)}
    # r-2's witness start at n = 5 (tests/test_witness_figures.py): counterexamples go through the shared facts too
    if n == 5 and m == 10:
        r2 = Ring(10, (0, 3, 4, 5, 6))
        cs[r2.positions] = classify(r2)
    one = enumeration.decide_circles(CIRCLE_CLAIMS, cs, m, n, total=len(cs))
    assert one == [enumeration.decide_circle(c, cs, m, n, total=len(cs)) for c in CIRCLE_CLAIMS]
    part = dict(list(cs.items())[:7])
    one = enumeration.decide_circles(CIRCLE_CLAIMS, part, m, n, interrupted=True, total=len(cs))
    assert one == [enumeration.decide_circle(c, part, m, n, interrupted=True, total=len(cs)) for c in CIRCLE_CLAIMS]


def test_each_check_alone_equals_its_check_with_shared_facts():
    r = Ring(10, (0, 3, 4, 5, 6))
    c = classify(r)
    facts = enumeration.StartFacts(r)
    for claim in CIRCLE_CLAIMS:
        if claim.hypothesis is not None and not claim.hypothesis(c):
            continue  # a check sees only the starts of its claim's hypothesis
        check = enumeration.CHECKS[claim.id]
        assert check(c) == check(c, facts), claim.id
    assert enumeration.r2_literal(c, facts) is not None  # the start refutes r-2 as written
