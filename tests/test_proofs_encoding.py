"""The Z3 encoding, evaluated at exact rational points, agrees with model/ term by term."""

from __future__ import annotations

from fractions import Fraction

import pytest
import z3
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from model.algorithms.circle import plan
from model.algorithms.options import resolve_options
from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.costs import anchored_cost, brute_matching_cost, d_star, extremal, is_invariant, polygon_through
from model.geometry import Ring, arc_dist
from model.symmetry import reflections, rotations, symmetry_group
from model.views import view
from proofs.encoding import AnchoredRoutes, Config, arc, not_optimal, num, past_nearest, plan_misses

OPT = resolve_options()
ALG = get_algorithm("paper")
FAST = dict(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SLOW = dict(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def fast_and_slow(body):
    """Two tests from one body: a quick one (n <= 5) and a thorough @slow one (n <= 6)."""
    fast = settings(**FAST)(given(rings((3, 4, 5)), st.data())(body))
    slow = pytest.mark.slow(settings(**SLOW)(given(rings((3, 4, 5, 6)), st.data())(body)))
    return fast, slow


def ev(e):
    v = z3.simplify(e)
    if z3.is_bool(v):
        assert z3.is_true(v) or z3.is_false(v), v
        return z3.is_true(v)
    if z3.is_int_value(v):
        return Fraction(v.as_long())
    return Fraction(v.numerator_as_long(), v.denominator_as_long())


@st.composite
def rings(draw, ns):
    n = draw(st.sampled_from(ns))
    m = n * draw(st.integers(2, 8))
    rest = draw(st.lists(st.integers(1, m - 1), min_size=n - 1, max_size=n - 1, unique=True))
    return Ring(m, (0, *rest))


def config(ring: Ring) -> Config:
    return Config([num(Fraction(x, ring.ticks)) for x in ring.positions])


@given(st.fractions(-3, 3), st.integers(0, 2))
def test_arc_is_distance_to_nearest_integer(d, slack):
    lo, hi = d - slack, d + Fraction(slack, 3)
    assert ev(arc(num(d), lo, hi)) == arc_dist(d, 0, 1)


def costs_symmetry_classes_views(ring, data):
    c, n, m = config(ring), ring.n, ring.ticks
    assert [ev(d) for d in c.D] == [Fraction(anchored_cost(ring, i), m) for i in range(n)]
    assert ev(c.Dstar) == Fraction(d_star(ring), m)
    assert tuple(i for i in range(n) if ev(c.ext(i))) == extremal(ring)
    assert ev(c.lines) == len(reflections(ring))
    rots = set(rotations(ring))
    assert [ev(c.rot(j)) for j in range(n)] == [ring.positions[j] in rots for j in range(n)]
    assert ev(c.uniform) == ring.is_uniform()
    assert [k for k, b in c.classes.items() if ev(b)] == [classify(ring).cls]
    for i in range(n):
        for j in range(n):
            assert ev(c.view_le(i, j)) == (view(ring, i) <= view(ring, j))


def polygons(ring, data):
    c, n, m = config(ring), ring.n, ring.ticks
    v = data.draw(st.integers(0, m - 1))
    vf = Fraction(v, m)
    poly = polygon_through(ring, v)
    assert ev(c.invariant(num(vf), vf, vf)) == is_invariant(poly, symmetry_group(ring), m)
    assert ev(not_optimal(c, num(vf), vf, vf)) == (brute_matching_cost(ring.positions, poly, m) > d_star(ring))
    A = c.poly_arcs(num(vf), vf, vf)
    assert all(ev(A[j][s]) == Fraction(arc_dist(ring.positions[j], (v + s * m // n) % m, m), m)
               for j in range(n) for s in range(n))
    for i in range(n):
        B = c.robot_poly_arcs(i)
        assert all(ev(B[j][s]) == Fraction(arc_dist(ring.positions[j], ring.positions[i] + s * m // n, m), m)
                   for j in range(n) for s in range(n))
    for j in range(n):
        assert ev(c.on_poly(j, num(vf), vf, vf)) == (ring.positions[j] in poly)


def plan_polygon_and_selection(ring, data):
    n, m = ring.n, ring.ticks
    p = plan(ring, OPT)
    # plan_misses against an arbitrary robot's n-gon
    e = data.draw(st.integers(0, n - 1))
    xe = Fraction(ring.positions[e], m)
    misses = ev(plan_misses(config(ring), num(xe), xe, xe))
    assert misses == (p.polygon != polygon_through(ring, ring.positions[e]))
    if p.anchor is None or p.routine == "done":
        return
    # rotate the anchor to tick 0: the encoding's normalisation
    r0 = ring.rotate(-ring.positions[p.anchor])
    p0 = plan(r0, OPT)
    assert p0.anchor == 0
    routes = AnchoredRoutes(config(r0), 0, exclude_ext=p0.routine == "RotSymM1dMinSumC")
    for r in range(n):
        for o in (1, -1):
            d = ALG.look_circle(r0, r, o)
            sel = ev(routes.selected(r, z3.BoolVal(o == 1)))
            assert sel == (d is not None), (r0, r, o)
            if d is not None:
                assert ev(routes.plus(r, z3.BoolVal(o == 1))) == (d.direction == 1)
                assert Fraction(d.target, m) == ev(routes.target(r)) % 1
                assert ev(routes.dist[r]) == Fraction(arc_dist(r0.positions[r], d.target, m), m)


test_costs_symmetry_classes_views, test_costs_symmetry_classes_views_slow = fast_and_slow(costs_symmetry_classes_views)
test_polygons, test_polygons_slow = fast_and_slow(polygons)
test_plan_polygon_and_selection, test_plan_polygon_and_selection_slow = fast_and_slow(plan_polygon_and_selection)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_every_reflection_type_is_a_distinct_line(n):
    """The regular n-gon has n lines of symmetry, one per combinatorial type."""
    ring = Ring(n, tuple(range(n)))
    c = config(ring)
    assert [ev(c.refl(k)) for k in range(n)] == [True] * n
    assert ev(c.lines) == n == len(reflections(ring))


@given(st.fractions(-3, 3), st.integers(0, 2))
def test_past_nearest_is_where_arc_grows(d, slack):
    lo, hi = d - slack, d + Fraction(slack, 3)
    frac = d - (d.numerator // d.denominator)
    assert ev(past_nearest(num(d), lo, hi)) == (0 < frac < Fraction(1, 2))
    if frac not in (0, Fraction(1, 2)):
        eps = Fraction(1, 1000) * min(frac, abs(Fraction(1, 2) - frac), 1 - frac)
        grows = arc_dist(d + eps, 0, 1) > arc_dist(d, 0, 1)
        assert grows == ev(past_nearest(num(d), lo, hi))


@pytest.mark.parametrize("n,m", [(4, 12), (5, 10), (6, 12)])
def test_symmetric_starts_lose_no_configuration(n, m):
    """claims_symmetry.symmetric_start: every start with a line of symmetry has a relabelling with a line of type 0 (or 1,
    n even), and every start with a rotational symmetry has one by n/p positions, p prime."""
    from model.geometry import all_rings
    from proofs.claims_symmetry import prime_rotation, symmetric_start

    for ring in all_rings(n, m):
        relabelled = [config(Ring(m, tuple(sorted((x - ring.positions[r]) % m for x in ring.positions))))
                      for r in range(n)]
        if reflections(ring):
            S, _, wlog = symmetric_start(n, "line")
            assert any(ev(z3.substitute(z3.Or(wlog), *zip(S.p[1:], c.p[1:]))) for c in relabelled), ring
        if len(rotations(ring)) > 1:
            assert ev(prime_rotation(config(ring))), ring
