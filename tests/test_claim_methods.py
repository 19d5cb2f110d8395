"""Every (claim, method) pair catches a counterexample planted where it is supposed to look (issue 16, item 2).

The enumeration is fed starts that violate the claim -- real ones where the claim is false (r-02, r-2,
lemma-8, thm-main:I3:premise, I6:premise at n = 4 and 5), elsewhere a start whose classification or model function is
altered just enough to break the claim -- and each test also runs the unaltered start, which must pass:
a check that flags everything would fail there.  The exploration is fed sweep results with one
violated property.  Z3's refutations are pinned in tests/test_proofs.py.
"""

from __future__ import annotations

import dataclasses

import pytest

from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.geometry import Ring, Segment
from model.symmetry import robots_on_line, rotation_classes
from model.verdicts import Verdict
from proofs import enumeration
from proofs.registry import BY_ID, CLAIMS, LEDGER
from proofs.verdict import ENUMERATION, EXPLORATION, Z3, ClaimResult
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import StartResult, SweepResult
from verify.check import CheckResult, _explored
from verify.ledger import LedgerRow, row_verdict

# Starts of each kind (checked by classify in the tests that use them).
I1U = Ring(12, (0, 1, 3))  # I1', n = 3
I2 = Ring(12, (0, 1, 11))  # I2, n = 3: one line, through robot 0
I2_TWO = Ring(16, (0, 1, 8, 15))  # I2, n = 4: the line meets robots 0 and 8
I3 = Ring(16, (0, 1, 2, 3))  # I3: optimal polygons invariant, so lemma-8 and thm-main:I3:premise fail (Z3 agrees at n = 4)
I4 = Ring(24, (0, 1, 4, 12, 13, 16))  # I4, n = 6: gaps 1, 3, 8 twice, no reflection
I5 = Ring(12, (0, 4, 8))  # I5, uniform
I6 = Ring(16, (0, 1, 8, 9))  # I6: an invariant optimal polygon (thm-main:I6:premise fails, Z3 agrees at n = 4)
R2_WITNESS = Ring(20, (0, 6, 8, 10, 12))  # Z3's r-2 witness at n = 5, scaled to the 20-tick grid of verify check


def decide(cid, *cs):
    return enumeration.decide_circle(BY_ID[cid], {c.ring.positions: c for c in cs}, cs[0].ring.ticks, cs[0].ring.n)


def assert_caught(cid, planted, honest=None):
    """``planted`` is refuted; ``honest`` (the same start unaltered, when the claim holds there) is not."""
    r = decide(cid, planted)
    assert r.verdict is Verdict.REFUTED and r.counterexamples == 1, (cid, r)
    assert r.examples[0]["positions"] == list(planted.ring.positions)
    if honest is not None:
        ok = decide(cid, honest)
        assert ok.verdict is Verdict.HOLDS and not ok.vacuous, (cid, ok)


def test_the_starts_are_of_the_classes_named():
    assert [classify(r).subclass for r in (I1U, I2, I2_TWO, I3, I4, I5, I6)] == ["I1'", "I2", "I2", "I3", "I4", "I5", "I6"]
    assert len(robots_on_line(I2_TWO, classify(I2_TWO).reflections[0])) == 2


# --- enumeration: one planted counterexample per claim -------------------------------


def test_r2_catches_the_assignment_z3_found_at_n5():
    # The polygon through robot 0 is optimal and has robots on it, so a polygon-level check passes; the
    # assignment 10 -> 16, 12 -> 12 costs D* too and is none of the anchored ones.
    assert_caught("r-2", classify(R2_WITNESS))
    w = decide("r-2", classify(R2_WITNESS)).examples[0]
    assert [10, 16] in w["assignment"] and w["polygon"] == [0, 4, 8, 12, 16]
    # r-02 holds there: some robot stays in every optimal assignment
    assert decide("r-02", classify(R2_WITNESS)).verdict is Verdict.HOLDS


def test_r02_catches_an_optimal_assignment_that_moves_every_robot():
    assert_caught("r-02", classify(I3), honest=classify(I1U))


@pytest.mark.parametrize("cid", ["r-02:exists", "r-2:value"])
def test_optimum_claims_catch_a_d_star_above_the_grid_optimum(cid):
    c = classify(I1U)
    assert_caught(cid, dataclasses.replace(c, d_star=c.d_star + 1), honest=c)


def test_l5_catches_unequal_mirror_costs(monkeypatch):
    c = classify(I2)
    honest = decide("l-5", c)
    monkeypatch.setattr(enumeration, "anchored_costs", lambda ring: tuple(range(ring.n)))
    assert honest.verdict is Verdict.HOLDS and decide("l-5", c).verdict is Verdict.REFUTED


def test_l6_catches_an_extremal_robot_off_the_line():
    c = classify(I2)
    off = next(i for i in range(3) if i not in robots_on_line(I2, c.reflections[0]))
    assert c.unique_optimum
    assert_caught("l-6", dataclasses.replace(c, extremal=(off,)), honest=c)


def test_obs_two_on_los_catches_a_second_optimal_polygon():
    # The uniqueness of the polygon is part of the claim; a check of "both on one polygon" alone missed this.
    c = classify(I2_TWO)
    assert len(c.optimal_polygons) == 1
    extra = tuple(sorted((v + 1) % 16 for v in c.optimal_polygons[0]))
    assert_caught("obs-two-on-los", dataclasses.replace(c, optimal_polygons=c.optimal_polygons + (extra,)), honest=c)
    on = robots_on_line(I2_TWO, c.reflections[0])
    assert_caught("obs-two-on-los", dataclasses.replace(c, extremal=tuple(i for i in c.extremal if i != on[1])))


def test_obs_multi_los_catches_a_non_uniform_i5_start():
    c = classify(I5)
    assert_caught("obs-multi-los", dataclasses.replace(c, uniform=False), honest=c)


def test_i4_claims_catch_planted_extremal_sets():
    c = classify(I4)
    classes = rotation_classes(I4)
    assert_caught("lemma-extremal-rot", dataclasses.replace(c, extremal=(classes[0][0], classes[1][0])), honest=c)
    assert_caught("obs-rot-no-unique", dataclasses.replace(c, extremal=(classes[0][0],), unique_optimum=True), honest=c)


def test_lemma8_and_unsolvable_classes_catch_invariant_optimal_polygons():
    assert_caught("lemma-8", classify(I3))
    assert_caught("thm-main:I3:premise", classify(I3))
    assert_caught("thm-main:I6:premise", classify(I6))


@pytest.mark.parametrize("cid, ring", [("thm-main:I1:premise", I1U), ("thm-main:I2:premise", I2), ("thm-main:I4:premise", I4), ("thm-main:I5:premise", I5)])
def test_solvable_classes_catch_a_start_without_invariant_optimal_polygon(cid, ring):
    c = classify(ring)
    assert_caught(cid, dataclasses.replace(c, invariant_optimal_polygons=()), honest=c)


def test_l4_catches_a_changed_assignment_on_arrival(monkeypatch):
    c = classify(I1U)
    honest = decide("l-4", c)
    # anchoring at different robots of the arrived configuration now gives different costs
    monkeypatch.setattr(enumeration, "anchored_cost", lambda ring, i: i)
    assert honest.verdict is Verdict.HOLDS and not honest.vacuous
    assert decide("l-4", c).verdict is Verdict.REFUTED


def test_r1_catches_a_cheaper_bijection_at_any_n(monkeypatch):
    # n = 8: the old check compared with a brute force only up to n = 7 and passed everything beyond
    seg = Segment(16, (0, 1, 2, 3, 4, 5, 6, 7))
    claim = BY_ID["r-1"]
    assert enumeration.decide_segment(claim, [seg], 16, 8).verdict is Verdict.HOLDS
    real = enumeration.cost
    monkeypatch.setattr(enumeration, "cost", lambda s: real(s) + 1)
    r = enumeration.decide_segment(claim, [seg], 16, 8)
    assert r.verdict is Verdict.REFUTED and r.counterexamples == 1


def test_r1_dynamic_programme_is_the_brute_force():
    from itertools import combinations

    from model.segment import brute_force_cost, targets

    for pos in combinations(range(9), 4):
        seg = Segment(8, pos)
        assert enumeration._cheapest_assignment(seg.positions, targets(seg)) == brute_force_cost(seg)


def test_obs_endpoint_catches_differing_assignments(monkeypatch):
    seg = Segment(6, (0, 2, 5))
    claim = BY_ID["obs-endpoint-invariant"]
    assert enumeration.decide_segment(claim, [seg], 6, 3).verdict is Verdict.HOLDS
    monkeypatch.setattr(enumeration, "assignment_from_b", lambda s: tuple(reversed(enumeration.assignment(s))))
    assert enumeration.decide_segment(claim, [seg], 6, 3).verdict is Verdict.REFUTED


def test_every_enumerated_claim_has_a_planted_test_above():
    tested = {"r-2", "r-02", "r-02:exists", "r-2:value", "l-5", "l-6", "obs-two-on-los", "obs-multi-los",
              "lemma-extremal-rot", "obs-rot-no-unique", "lemma-8", "thm-main:I3:premise", "thm-main:I6:premise", "thm-main:I1:premise",
              "thm-main:I2:premise", "thm-main:I4:premise", "thm-main:I5:premise", "l-4", "r-1", "obs-endpoint-invariant"}
    assert {c.id for c in CLAIMS if c.enumeration} == tested


def test_a_start_outside_the_hypothesis_is_not_checked_and_makes_the_method_vacuous():
    c = classify(I1U)  # no line of symmetry
    r = decide("l-5", c)
    assert r.verdict is Verdict.HOLDS and r.vacuous and "vacuous" in r.reason


# --- exploration: one violated property per claim ------------------------------------


def _check_result(rings, violated, prop, segment=False):
    n = rings[0].n
    m = rings[0].length if segment else rings[0].ticks
    alg = get_algorithm("paper")
    props = ("collision_free", "min_sum", "target_invariance", "terminates", "reaches_optimum")
    starts = [StartResult(r.positions, "x", 1, 1, True, tuple(
        (p, Verdict.REFUTED.value if (r.positions == violated and p == prop) else Verdict.HOLDS.value) for p in props))
        for r in rings]
    res = CheckResult(n, m, m, ExploreSettings(alg))
    sweep = SweepResult({}, m, n, starts)
    if segment:
        res.segment = sweep
    else:
        res.classifications = {r.positions: classify(r) for r in rings}
        res.circle = sweep
    return res


EXPLORED = [c for c in LEDGER if c.classes]
CLASS_STARTS = {"I1'": I1U, "I1''": Ring(16, (0, 1, 3, 7)), "I2": I2, "I4": I4, "I5": I5}


@pytest.mark.parametrize("spec", EXPLORED, ids=lambda c: c.id)
def test_exploration_catches_a_violated_property_in_the_claims_classes(spec):
    if spec.classes == ("segment",):
        ring = Segment(6, (0, 2, 5))
        res = _check_result([ring], ring.positions, spec.properties[-1], segment=True)
    else:
        ring = CLASS_STARTS[spec.classes[-1]]
        assert classify(ring).subclass == spec.classes[-1]
        res = _check_result([ring], ring.positions, spec.properties[-1])
    m, _ = _explored(res, spec)
    assert m.verdict is Verdict.REFUTED and m.counterexamples == 1 and m.examples[0] == list(ring.positions)
    # a violation of a property the claim is not about, or outside its classes, is not its counterexample
    other = next(p for p in ("collision_free", "target_invariance") if p not in spec.properties)
    m, _ = _explored(_check_result([ring], ring.positions, other, segment=res.circle is None), spec)
    assert m.verdict is Verdict.HOLDS


def test_exploration_ignores_violations_outside_the_claims_classes():
    spec = BY_ID["obs-01"]  # I1' only
    m, _ = _explored(_check_result([I2], I2.positions, "min_sum"), spec)
    assert m.verdict is Verdict.HOLDS and m.vacuous


# --- the combined verdict: a narrower method refutes but never confirms ----------------


def _r(method, verdict, exact=True):
    return ClaimResult("x", method, 3, verdict, exact=exact)


def test_a_narrower_method_alone_never_makes_a_claim_hold():
    assert row_verdict([_r(EXPLORATION, Verdict.HOLDS, exact=False)]) is Verdict.UNKNOWN
    assert row_verdict([_r(EXPLORATION, Verdict.HOLDS, exact=False), _r(Z3, Verdict.HOLDS)]) is Verdict.HOLDS
    assert row_verdict([_r(EXPLORATION, Verdict.HOLDS, exact=False), _r(Z3, Verdict.UNKNOWN)]) is Verdict.UNKNOWN
    assert row_verdict([_r(EXPLORATION, Verdict.REFUTED, exact=False), _r(Z3, Verdict.HOLDS)]) is Verdict.REFUTED
    assert row_verdict([_r(ENUMERATION, Verdict.HOLDS), _r(Z3, Verdict.HOLDS)]) is Verdict.HOLDS
    assert row_verdict([]) is Verdict.UNKNOWN


def test_the_narrower_exploration_rows_say_so_and_do_not_count():
    spec = BY_ID["l-3"]
    assert spec.narrower_scope(EXPLORATION) and spec.narrower_scope(Z3) is None
    m, _ = _explored(_check_result([I1U], (), "min_sum"), spec)
    assert m.verdict is Verdict.HOLDS and not m.exact and "narrower: target_invariance only" in m.scope
    assert LedgerRow(spec, (m,)).verdict is Verdict.UNKNOWN
