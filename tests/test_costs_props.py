"""Property tests of model.costs, model.symmetry, model.views and model.classes.

Hypothesis runs derandomized with no example database, so CI sees the same
examples every time.  Random configurations are rarely symmetric, so the
strategies mix plain random rings with rings built around a line of symmetry
and rings built with a rotational symmetry.  ``tests/brute.py`` is the
independent reference.
"""

from __future__ import annotations

import random
import sys
from collections import Counter
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
import brute  # noqa: E402  (tests/brute.py)

from model.classes import CLASSES, class_of, classify  # noqa: E402
from model.costs import (  # noqa: E402
    anchored_cost, anchored_costs, anchored_targets, brute_force_optimum, brute_matching_cost, d_star, extremal,
    matching_cost, optimal_polygons, polygon_through,
)
from model.geometry import Ring, Transform, arc_dist  # noqa: E402
from model.symmetry import (  # noqa: E402
    is_asymmetric, lines_of_symmetry, mirror_index, reflections, robots_on_line, rotation_classes, rotation_order,
    rotations, symmetry_group,
)
from model.views import order_by_view, view, view_minus, view_plus, views  # noqa: E402

PROPS = settings(max_examples=120, derandomize=True, database=None, deadline=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
FEW = settings(PROPS, max_examples=60)


# --- strategies -------------------------------------------------------------------


def _size(draw, nmin, nmax, max_ticks):
    n = draw(st.integers(nmin, nmax))
    return n, n * draw(st.integers(1, max(1, max_ticks // n)))


@st.composite
def random_rings(draw, nmin=2, nmax=6, max_ticks=30):
    n, m = _size(draw, nmin, nmax, max_ticks)
    pos = draw(st.lists(st.integers(0, m - 1), min_size=n, max_size=n, unique=True))
    return Ring(m, tuple(pos))


@st.composite
def mirror_rings(draw, nmin=2, nmax=6, max_ticks=30):
    """Rings symmetric under x -> c - x for a drawn c (possibly more symmetric)."""
    n, m = _size(draw, nmin, nmax, max_ticks)
    c = draw(st.integers(0, m - 1))
    axis = [x for x in range(m) if (2 * x - c) % m == 0]
    pairs = sorted({tuple(sorted((x, (c - x) % m))) for x in range(m) if (2 * x - c) % m})
    counts = [a for a in range(len(axis) + 1) if (n - a) % 2 == 0 and (n - a) // 2 <= len(pairs)]
    assume(counts)
    a = draw(st.sampled_from(counts))
    on = draw(st.permutations(axis))[:a]
    chosen = draw(st.permutations(pairs))[:(n - a) // 2]
    return Ring(m, tuple(list(on) + [x for p in chosen for x in p]))


@st.composite
def rotational_rings(draw, max_ticks=30):
    """Rings invariant under the rotation by m/w for a drawn w >= 2 dividing n."""
    n = draw(st.sampled_from((2, 3, 4, 5, 6)))
    w = draw(st.sampled_from([d for d in range(2, n + 1) if n % d == 0]))
    m = n * draw(st.integers(1, max_ticks // n))
    block = m // w
    base = draw(st.lists(st.integers(0, block - 1), min_size=n // w, max_size=n // w, unique=True))
    return Ring(m, tuple(b + j * block for b in base for j in range(w)))


any_rings = st.one_of(random_rings(), mirror_rings(), rotational_rings())


@st.composite
def ring_and_transform(draw, rings=any_rings):
    r = draw(rings)
    return r, Transform(draw(st.sampled_from((1, -1))), draw(st.integers(0, r.ticks - 1)))


def fr(poly):
    return tuple(Fraction(v) for v in poly)


def image_polys(polys, t: Transform, m: int):
    return sorted(tuple(sorted(t.apply(Fraction(v), m) for v in p)) for p in polys)


def costs_by_position(r: Ring) -> dict[int, int]:
    return dict(zip(r.positions, anchored_costs(r)))


def test_strategies_reach_every_class():
    """The mixed strategy must produce every class, or the properties below prove little."""
    seen = Counter()

    @settings(PROPS, max_examples=300)
    @given(any_rings)
    def collect(r):
        seen[class_of(r)] += 1

    collect()
    assert set(seen) == set(CLASSES), seen


# --- equivariance -------------------------------------------------------------------


@PROPS
@given(ring_and_transform())
def test_classification_is_equivariant(rt):
    r, t = rt
    m = r.ticks
    img = r.transform(t)
    a, b = classify(r), classify(img)
    for attr in ("cls", "subclass", "unique_optimum", "d_star", "rotation_order", "lines_of_symmetry",
                 "uniform", "has_invariant_optimal_polygon"):
        assert getattr(a, attr) == getattr(b, attr), attr
    assert sorted(t.apply(x, m) for x in a.extremal_positions()) == list(b.extremal_positions())
    assert image_polys(a.optimal_polygons, t, m) == [fr(p) for p in b.optimal_polygons]
    assert image_polys(a.invariant_optimal_polygons, t, m) == [fr(p) for p in b.invariant_optimal_polygons]
    # the axis of x -> c - x is carried to that of x -> sign*c + 2*shift
    assert sorted((t.sign * c + 2 * t.shift) % m for c in a.reflections) == list(b.reflections)
    # anchored cost is a function of the robot, not of its label
    cost_a, cost_b = costs_by_position(r), costs_by_position(img)
    assert all(cost_b[t.apply(x, m)] == c for x, c in cost_a.items())


@PROPS
@given(any_rings, st.randoms(use_true_random=False))
def test_relabelling_changes_nothing(r, rnd):
    """Robots are anonymous: listing the positions in another order, or starting
    the cyclic order at another robot (Result r-2's A_1), changes no notion."""
    pos = list(r.positions)
    rnd.shuffle(pos)
    r2 = Ring(r.ticks, tuple(pos))
    assert classify(r2) == classify(r)
    # cyclic relabelling: brute computes D_{r_i} from the order starting at robot s
    m, n = r.ticks, r.n
    s = rnd.randrange(n)
    cyc = r.positions[s:] + r.positions[:s]
    by_pos = costs_by_position(r)
    assert all(brute.anchored_cost(m, list(cyc), i) == by_pos[cyc[i]] for i in range(n))


# --- D* against the brute-force optimum ----------------------------------------------


@PROPS
@given(any_rings)
def test_d_star_is_the_global_optimum(r):
    """Results r-02 / r-2: the best anchored assignment is optimal among all
    bijections and all rotations of the n-gon (n <= 6, exhaustive)."""
    ds = d_star(r)
    assert ds == brute.d_star(r)
    assert ds == brute.global_optimum(r)
    assert ds == brute.global_optimum_half(r)
    opt, thetas = brute_force_optimum(r)
    assert opt == ds and thetas
    # every extremal polygon is reached with cost D*, every other anchored one is not cheaper
    for i in range(r.n):
        assert anchored_cost(r, i) >= ds
        assert brute.matching_cost(r.positions, polygon_through(r, r.positions[i]), r.ticks) <= anchored_cost(r, i)
    for p in optimal_polygons(r):
        assert brute.matching_cost(r.positions, p, r.ticks) == ds


@PROPS
@given(random_rings(nmax=6), st.integers(0, 59))
def test_cyclic_matching_equals_all_bijections(r, k):
    m, n = r.ticks, r.n
    theta = Fraction(k % (2 * m), 2)
    verts = polygon_through(r, theta)
    c = matching_cost(r.positions, verts, m)
    assert c == brute_matching_cost(r.positions, verts, m) == brute.matching_cost(r.positions, verts, m)


@PROPS
@given(any_rings)
def test_anchored_assignment_is_result_r2(r):
    m, n, s = r.ticks, r.n, r.side
    for i in range(n):
        t = anchored_targets(r, i)
        assert t[i] == r.positions[i]
        assert sorted(t) == list(polygon_through(r, r.positions[i]))
        # consecutive robots clockwise go to consecutive vertices clockwise
        assert all((t[(i + k + 1) % n] - t[(i + k) % n]) % m == s for k in range(n))
        assert anchored_cost(r, i) == sum(arc_dist(x, y, m) for x, y in zip(r.positions, t))


def test_result_r02_holds_only_as_there_exists():
    """Result r-02 says every optimal assignment fixes a robot and r-2 that every
    optimal assignment is anchored.  With n even the cost can be flat in the
    rotation and neither holds as stated; only "some optimal assignment is
    anchored" does (which is all the model relies on)."""
    r = Ring(16, (0, 1, 2, 4))
    assert d_star(r) == brute.global_optimum(r) == 11
    assert extremal(r) == (1, 2)
    # an optimal bijection that fixes nobody, onto a polygon through two NON-extremal robots
    assignment = {0: 12, 1: 0, 2: 4, 4: 8}
    assert sum(arc_dist(x, y, 16) for x, y in assignment.items()) == 11
    assert all(x != y for x, y in assignment.items())
    assert (0, 4, 8, 12) not in optimal_polygons(r)
    assert anchored_cost(r, 0) > 11 and anchored_cost(r, 3) > 11


@FEW
@given(any_rings)
def test_flat_optimal_stretches_end_at_extremal_polygons(r):
    """invariant_optimal_polygons' docstring: without reflections the optimal
    polygons through extremal robots stand for all optimal polygons, because a
    flat optimal stretch of rotations ends at such polygons (half-tick grid)."""
    m, n = r.ticks, r.n
    ds = d_star(r)
    K = 2 * m // n
    polys = [brute.polygon(m, n, Fraction(k, 2)) for k in range(K)]
    opt = [brute.matching_cost(r.positions, p, m) == ds for p in polys]
    ext = {fr(p) for p in optimal_polygons(r)}
    assert any(opt)
    if all(opt):
        return
    for k in range(K):
        if opt[k] and not (opt[(k - 1) % K] and opt[(k + 1) % K]):
            assert fr(polys[k]) in ext


# --- symmetry and Lemma l-5 ------------------------------------------------------------


@PROPS
@given(st.one_of(mirror_rings(), rotational_rings()))
def test_lemma_l5_mirror_robots_have_equal_anchored_cost(r):
    for c in reflections(r):
        for i in range(r.n):
            j = mirror_index(r, c, i)
            assert r.positions[j] == (c - r.positions[i]) % r.ticks
            assert anchored_cost(r, i) == anchored_cost(r, j)
            assert mirror_index(r, c, j) == i
    # rotational images too (all robots of a rotational class are alike)
    for cls in rotation_classes(r):
        assert len({anchored_cost(r, i) for i in cls}) == 1


@PROPS
@given(mirror_rings())
def test_mirror_strategy_has_its_line(r):
    assert lines_of_symmetry(r) >= 1


@PROPS
@given(any_rings)
def test_symmetries_against_brute(r):
    assert list(reflections(r)) == brute.reflections(r)
    assert list(rotations(r)) == brute.rotations(r)
    assert rotation_order(r) == len(brute.rotations(r))
    for c in reflections(r):
        assert [r.positions[i] for i in robots_on_line(r, c)] == [x for x in r.positions if brute.on_axis(x, c, r.ticks)]
        assert len(robots_on_line(r, c)) <= 2
    g = symmetry_group(r)
    assert len(g) == rotation_order(r) + lines_of_symmetry(r)
    assert all(r.transform(t) == r for t in g)
    assert is_asymmetric(r) == (len(g) == 1)
    # a group of rotations of order w; with a line it is dihedral (w lines)
    assert r.ticks % rotation_order(r) == 0 and r.n % rotation_order(r) == 0
    assert lines_of_symmetry(r) in (0, rotation_order(r))


@PROPS
@given(any_rings)
def test_views_are_the_papers_angles(r):
    """V+ and V- as the paper defines them, angle by angle (views.py computes them by slices, for speed)."""
    p, m, n = r.positions, r.ticks, r.n
    for i in range(n):
        assert view_plus(r, i) == tuple((p[(i + k) % n] - p[i]) % m for k in range(n))
        assert view_minus(r, i) == tuple((p[i] - p[(i - k) % n]) % m for k in range(n))


@PROPS
@given(any_rings)
def test_result_symm_line_iff_plus_view_equals_minus_view(r):
    """Result symm: a line of symmetry iff V+(r_i) = V-(r_j) for some i, j.
    Stronger: each line gives exactly n such pairs (i, mu_L(i))."""
    n = r.n
    pairs = [(i, j) for i in range(n) for j in range(n) if view_plus(r, i) == view_minus(r, j)]
    assert bool(pairs) == (lines_of_symmetry(r) > 0)
    assert len(pairs) == n * lines_of_symmetry(r)
    assert {(r.positions[i] + r.positions[j]) % r.ticks for i, j in pairs} == set(reflections(r))


@PROPS
@given(any_rings)
def test_rotational_symmetry_iff_two_equal_plus_views(r):
    n = r.n
    pairs = [(i, j) for i in range(n) for j in range(n) if i != j and view_plus(r, i) == view_plus(r, j)]
    assert bool(pairs) == (rotation_order(r) > 1)
    assert len(pairs) == n * (rotation_order(r) - 1)


@PROPS
@given(any_rings)
def test_views(r):
    m, n, p = r.ticks, r.n, r.positions
    for i in range(n):
        vp, vm = view_plus(r, i), view_minus(r, i)
        # V+: clockwise angles, increasing from 0; V-: the same seen counter-clockwise
        assert vp[0] == 0 and list(vp) == sorted(vp) and sorted((x - p[i]) % m for x in p) == list(vp)
        assert vm[0] == 0 and list(vm) == sorted(vm) and sorted((p[i] - x) % m for x in p) == list(vm)
        assert view(r, i) == min(vp, vm)
        # the mirror image swaps V+ and V-
        img = r.reflect(0)
        k = img.positions.index((-p[i]) % m)
        assert view_plus(img, k) == vm and view_minus(img, k) == vp and view(img, k) == view(r, i)
    order = order_by_view(r)
    assert sorted(order) == list(range(n))
    if is_asymmetric(r):
        assert len(set(views(r))) == n  # Observation obs:asymmetric-ordering: a total order


# --- classes ---------------------------------------------------------------------------


@PROPS
@given(any_rings)
def test_classes_are_disjoint_and_cover(r):
    c = classify(r)
    L, w = c.lines_of_symmetry, c.rotation_order
    ext = set(c.extremal)
    on_some = any(set(robots_on_line(r, cc)) & ext for cc in c.reflections)
    membership = {
        "I1": L == 0 and w == 1,
        "I2": L == 1 and on_some,
        "I3": L == 1 and not on_some,
        "I4": L == 0 and w >= 2,
        "I5": L >= 2 and on_some,
        "I6": L >= 2 and not on_some,
    }
    assert [k for k, v in membership.items() if v] == [c.cls]
    assert c.cls in CLASSES and class_of(r) == c.cls
    # structure the definitions imply
    if c.cls in ("I2", "I3"):
        assert w == 1  # two lines would compose to a rotation
    if c.cls in ("I5", "I6"):
        assert w == L >= 2
    if c.uniform:
        assert c.cls == "I5" and c.d_star == 0 and len(ext) == r.n
    assert c.subclass in ("I1'", "I1''") if c.cls == "I1" else c.subclass == c.cls
    assert c.unique_optimum == (len(ext) == 1)


@PROPS
@given(any_rings)
def test_classify_agrees_with_brute(r):
    c, b = classify(r), brute.report(r)
    assert c.cls == b.cls and c.subclass == b.subclass
    assert c.d_star == b.d_star
    assert c.extremal_positions() == b.extremal
    assert [fr(p) for p in c.optimal_polygons] == [fr(p) for p in b.optimal_polygons]
    assert c.reflections == b.reflections and c.rotation_order == b.rotation_order
    assert c.uniform == b.uniform
    assert c.has_invariant_optimal_polygon == b.has_invariant_optimal_polygon == brute.has_invariant_optimal_polygon(r)
    model_inv = [fr(p) for p in c.invariant_optimal_polygons]
    brute_inv = [fr(p) for p in b.invariant_optimal_polygons]
    if c.reflections:
        # finitely many invariant polygons, all on the half-tick grid: the lists agree
        assert model_inv == brute_inv
    else:
        # every polygon is invariant, the optimal ones may form a continuum; the
        # model lists those through extremal robots (its docstring), brute those
        # on the half-tick grid
        assert model_inv == [fr(p) for p in c.optimal_polygons]
        assert set(model_inv) <= set(brute_inv)


def test_hand_checked_examples():
    # Ring(16, (0,1,3,5)): D_0 = 3+5+7, D_1 = 2+4+3, D_3 = 2+5+2, D_5 = 7+4+2
    r = Ring(16, (0, 1, 3, 5))
    assert anchored_costs(r) == (15, 9, 9, 13)
    c = classify(r)
    assert (c.cls, c.subclass, c.d_star, c.extremal_positions()) == ("I1", "I1''", 9, (1, 3))
    assert c.optimal_polygons == ((1, 5, 9, 13), (3, 7, 11, 15))
    # one line (x -> 4 - x), mirror pair 1 <-> 3 extremal, nobody on the axis: I3,
    # yet the invariant polygon (0,4,8,12) costs D* = 10 (Lemma lemma-8 does not apply)
    c = classify(Ring(16, (0, 1, 3, 4)))
    assert (c.cls, c.d_star, c.reflections, c.extremal_positions()) == ("I3", 10, (4,), (1, 3))
    assert c.invariant_optimal_polygons == ((0, 4, 8, 12),) and c.has_invariant_optimal_polygon
    # odd n with a line: the robot on it is extremal here (I2)
    c = classify(Ring(12, (0, 1, 11)))
    assert (c.cls, c.extremal_positions(), c.d_star) == ("I2", (0,), 6)
    # half-tick invariant polygon
    c = classify(Ring(12, (0, 1, 5, 6)))
    assert c.cls == "I3" and c.invariant_optimal_polygons == ((Fraction(3, 2), Fraction(9, 2), Fraction(15, 2),
                                                               Fraction(21, 2)),)
    # uniform: I5, everything extremal
    c = classify(Ring(12, (0, 3, 6, 9)))
    assert (c.cls, c.d_star, c.lines_of_symmetry, c.rotation_order, c.uniform) == ("I5", 0, 4, 4, True)
    # rotational symmetry without a line: I4
    c = classify(Ring(12, (0, 1, 3, 6, 7, 9)))
    assert (c.cls, c.rotation_order, c.lines_of_symmetry) == ("I4", 2, 0)


@pytest.mark.parametrize("seed", range(3))
def test_classify_agrees_with_brute_random_sample(seed):
    """A plain random.Random sample as well, independent of Hypothesis' shrinking bias."""
    rnd = random.Random(seed)
    for _ in range(40):
        n = rnd.randint(2, 6)
        m = n * rnd.randint(1, 30 // n)
        r = Ring(m, tuple(rnd.sample(range(m), n)))
        c, b = classify(r), brute.report(r)
        assert (c.subclass, c.d_star, c.extremal_positions(), c.has_invariant_optimal_polygon) == (b.subclass, b.d_star, b.extremal, b.has_invariant_optimal_polygon)
        assert d_star(r) == brute.global_optimum(r)
