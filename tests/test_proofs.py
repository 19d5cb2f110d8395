"""Pinned Z3 verdicts for n = 3, 4, 5; refutation witnesses re-checked in model/; agreement with enumeration."""

from __future__ import annotations

import functools
import itertools
from fractions import Fraction

import pytest

from model.algorithms.circle import plan
from model.algorithms.options import resolve_options
from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.costs import (anchored_cost, anchored_targets, brute_force_optimum, brute_matching_cost, d_star,
                         polygon_through)
from model.geometry import Ring, all_rings, arc_dist
from model.symmetry import mirror_index, reflections, robots_on_line, rotation_classes
from model.verdicts import Verdict
from proofs import claim_ids, run_claims

OPT = resolve_options()
ALG = get_algorithm("paper")
P, R = Verdict.HOLDS, Verdict.REFUTED

REFUTED_AT = {
    3: set(),
    4: {"r-02", "r-2", "lemma-8", "thm-main:I3:premise", "thm-main:I6:premise", "l-8"},
    5: {"r-2"},
    7: {"r-2"},
}
# Written out, not read from the registry: a claim added there must be pinned here by hand.
ALL_CLAIMS = ("r-02", "r-02:exists", "r-2", "r-2:value", "l-5", "l-6", "obs-two-on-los", "obs-two-on-los:weak",
              "obs-multi-los", "lemma-extremal-rot", "obs-rot-no-unique", "lemma-8", "thm-main:I3:premise", "thm-main:I6:premise",
              "thm-main:I1:premise", "thm-main:I2:premise", "thm-main:I4:premise", "thm-main:I5:premise", "l-3", "l-4", "lem:n-robots",
              "lem:n-robots:pending", "l-8", "lem:rot-invariance", "lem:rot-invariance:pending", "r-1",
              "obs-endpoint-invariant")
EXPECTED = {n: {cid: (R if cid in bad else P) for cid in ALL_CLAIMS} for n, bad in REFUTED_AT.items()}


def _marks(n):
    return [pytest.mark.slow] if n >= 5 else []


@functools.lru_cache(maxsize=None)
def result(n, cid):
    (r,) = run_claims(n, [cid], timeout=60)
    return r


def test_every_claim_is_pinned():
    assert sorted(claim_ids()) == sorted(ALL_CLAIMS)


# --- model/ re-check of a witness, written against model/ only ------------------------


def _ring(w):
    m = w["ticks"]
    assert [Fraction(f) * m for f in w["fractions"]] == w["positions"]
    return Ring(m, tuple(w["positions"]))


def _check_assignment(cid, w):
    ring = _ring(w)
    m, n = ring.ticks, ring.n
    pairs = w["detail"]["assignment"]
    poly = sorted(t for _, t in pairs)
    assert poly == sorted(w["detail"]["polygon"]) and len(set(poly)) == n
    assert all((v - poly[0]) % (m // n) == 0 for v in poly)
    assert sorted(x for x, _ in pairs) == list(ring.positions)
    cost = sum(arc_dist(x, t, m) for x, t in pairs)
    assert cost == d_star(ring) == brute_force_optimum(ring, grid=2)[0]
    if cid == "r-02":
        assert all(x != t for x, t in pairs)
    else:
        targets = tuple(dict(pairs)[x] for x in ring.positions)
        assert targets not in {anchored_targets(ring, i) for i in range(n)}


def _check_static(cid, w):
    ring = _ring(w)
    c = classify(ring)
    if cid == "lemma-8":
        assert c.lines_of_symmetry == 1 and not robots_on_line(ring, c.reflections[0])
        assert c.invariant_optimal_polygons
    elif cid in ("thm-main:I3:premise", "thm-main:I6:premise"):
        assert c.cls == cid.split(":")[1] and c.invariant_optimal_polygons
    elif cid.startswith("thm-main:"):
        assert c.cls == cid.split(":")[1] and not c.invariant_optimal_polygons
    elif cid == "obs-multi-los":
        assert c.cls == "I5" and not c.uniform
    elif cid == "lemma-extremal-rot":
        assert c.cls == "I4" and len([k for k in rotation_classes(ring) if set(k) & set(c.extremal)]) > 1
    elif cid == "obs-rot-no-unique":
        assert c.cls == "I4" and len(c.extremal) == 1
    elif cid == "l-5":
        cc = c.reflections[0]
        assert c.lines_of_symmetry == 1 and any(
            anchored_cost(ring, i) != anchored_cost(ring, mirror_index(ring, cc, i)) for i in range(ring.n))
    else:
        pytest.fail(f"no model re-check written for {cid}")


def _check_move(cid, w):
    ring = _ring(w)
    m = ring.ticks
    P0 = plan(ring, OPT)
    assert P0.polygon == polygon_through(ring, 0) and P0.routine == w["moves"]["routine"]
    new = list(ring.positions)
    for mv in w["moves"]["movers"]:
        r = mv["robot"]
        d = ALG.look_circle(ring, r, mv["frame"])
        assert d is not None and d.target == mv["target"] and d.direction == mv["direction"]
        assert 0 < mv["amount"] <= (d.direction * (d.target - ring.positions[r])) % m
        new[r] = (ring.positions[r] + d.direction * mv["amount"]) % m
    order = sorted(range(ring.n), key=lambda i: new[i])
    if len(set(new)) < ring.n or order[order.index(0):] + order[:order.index(0)] != list(range(ring.n)):
        return  # a collision is a violation
    after = Ring(m, tuple(new))
    assert plan(after, OPT).polygon != P0.polygon


def recheck(cid, w):
    if cid in ("r-02", "r-2"):
        _check_assignment(cid, w)
    elif cid in ("l-3", "l-8") or cid.startswith("lem:"):
        _check_move(cid, w)
    else:
        _check_static(cid, w)


@pytest.mark.parametrize("n,cid", [pytest.param(n, cid, marks=_marks(n)) for n in EXPECTED for cid in EXPECTED[n]])
def test_pinned_verdict(n, cid):
    r = result(n, cid)
    assert r.verdict is EXPECTED[n][cid], r.reason
    assert r.seconds < 60
    if r.verdict is Verdict.REFUTED:
        recheck(cid, r.witness)
    else:
        assert r.witness is None


# --- agreement with an exhaustive tick enumeration in model/ ---------------------------


def _static_violation(cid, ring, c):
    """The claim fails at this start (model/ only)."""
    on = robots_on_line(ring, c.reflections[0]) if c.lines_of_symmetry == 1 else ()
    if cid == "obs-multi-los":
        return c.cls == "I5" and not c.uniform
    if cid == "lemma-extremal-rot":
        return c.cls == "I4" and len([k for k in rotation_classes(ring) if set(k) & set(c.extremal)]) > 1
    if cid == "obs-rot-no-unique":
        return c.cls == "I4" and len(c.extremal) == 1
    if cid == "lemma-8":
        return c.lines_of_symmetry == 1 and not on and bool(c.invariant_optimal_polygons)
    if cid in ("thm-main:I3:premise", "thm-main:I6:premise"):
        return c.cls == cid.split(":")[1] and bool(c.invariant_optimal_polygons)
    if cid.startswith("thm-main:"):
        return c.cls == cid.split(":")[1] and not c.invariant_optimal_polygons
    if cid == "l-6":
        return c.lines_of_symmetry == 1 and len(c.extremal) == 1 and c.extremal[0] not in on
    if cid == "l-5":
        return c.lines_of_symmetry == 1 and any(
            anchored_cost(ring, i) != anchored_cost(ring, mirror_index(ring, c.reflections[0], i)) for i in range(ring.n))
    if cid.startswith("obs-two-on-los"):
        if c.cls != "I2" or len(on) != 2:
            return False
        ok = set(on) <= set(c.extremal) and any({ring.positions[i] for i in on} <= set(p) for p in c.optimal_polygons)
        return not ok or (cid == "obs-two-on-los" and len(c.optimal_polygons) > 1)
    if cid in ("r-02", "r-2"):
        return _assignment_violation(cid, ring)
    raise AssertionError(cid)


def _assignment_violation(cid, ring):
    m, n = ring.ticks, ring.n
    best = d_star(ring)
    anchored = {anchored_targets(ring, i) for i in range(n)}
    for k in range(2 * m // n):  # rotations on half ticks: every flat optimal stretch contains one
        verts = [Fraction(k, 2) + s * Fraction(m, n) for s in range(n)]
        for perm in itertools.permutations(verts):
            if sum(arc_dist(x, v, m) for x, v in zip(ring.positions, perm)) != best:
                continue
            if cid == "r-02" and all(x != v for x, v in zip(ring.positions, perm)):
                return True
            if cid == "r-2" and tuple(v % m for v in perm) not in anchored:
                return True
    return False


STATIC = ("obs-multi-los", "lemma-extremal-rot", "obs-rot-no-unique", "lemma-8", "thm-main:I1:premise", "thm-main:I2:premise",
          "thm-main:I3:premise", "thm-main:I4:premise", "thm-main:I5:premise", "thm-main:I6:premise", "l-5", "l-6", "obs-two-on-los",
          "obs-two-on-los:weak")
TICKS = {3: 36, 4: 24, 5: 30}
ASSIGNMENT_TICKS = {3: 18, 4: 12, 5: 10}


@functools.lru_cache(maxsize=None)
def classified(n, m):
    return [(ring, classify(ring)) for ring in all_rings(n, m)]


@pytest.mark.parametrize("n,cid", [pytest.param(n, cid, marks=_marks(n)) for n in TICKS for cid in STATIC])
def test_static_claims_agree_with_enumeration(n, cid):
    found = any(_static_violation(cid, ring, c) for ring, c in classified(n, TICKS[n]))
    assert found == (EXPECTED[n][cid] == R)


@pytest.mark.parametrize("n,cid", [pytest.param(n, cid, marks=_marks(n)) for n in TICKS for cid in ("r-02", "r-2")])
def test_assignment_claims_agree_with_enumeration(n, cid):
    m = ASSIGNMENT_TICKS[n]
    found = any(_assignment_violation(cid, ring) for ring in all_rings(n, m))
    assert found == (EXPECTED[n][cid] == R)


def _one_move_violations(n, m):
    """Claim ids among l-3, l-8, lem:n-robots(:pending) that some tick move violates."""
    routine_claim = {"AsymU1dMinSumC": "l-3", "AsymM1dMinSumC": "l-8", "SymU1dMinSumC": "lem:n-robots",
                     "RotSymM1dMinSumC": "lem:rot-invariance"}
    out = set()
    for ring in all_rings(n, m):
        p = plan(ring, OPT)
        if p.routine not in routine_claim:
            continue
        cid = routine_claim[p.routine]
        movers = [(r, d) for r in range(n) for o in (1, -1) for d in [ALG.look_circle(ring, r, o)] if d]
        groups = [[mv] for mv in movers]
        if cid == "lem:n-robots":
            mu = {r: mirror_index(ring, reflections(ring)[0], r) for r in range(n)}
            groups = [[a, b] for a, b in itertools.combinations(movers, 2) if mu[a[0]] == b[0]]
            groups += [[mv] for mv in movers]
        for g in groups:
            spans = [range(1, (d.direction * (d.target - ring.positions[r])) % m + 1) for r, d in g]
            for amounts in itertools.product(*spans):
                new = list(ring.positions)
                for (r, d), a in zip(g, amounts):
                    new[r] = (new[r] + d.direction * a) % m
                label = cid + (":pending" if cid == "lem:n-robots" and len(g) == 1 else "")
                if len(set(new)) < n or plan(Ring(m, tuple(new)), OPT).polygon != p.polygon:
                    out.add(label)
    return out


@pytest.mark.parametrize("n", [pytest.param(n, marks=_marks(n)) for n in (3, 4, 5)])
def test_one_move_claims_agree_with_enumeration(n):
    found = _one_move_violations(n, {3: 24, 4: 24, 5: 20}[n])
    for cid in ("l-3", "l-8", "lem:n-robots", "lem:n-robots:pending", "lem:rot-invariance"):
        assert (cid in found) == (EXPECTED[n][cid] == R), cid


# --- joint queries, weaker queries with a fallback, solver parameters ----------------


@pytest.mark.parametrize("n", [3, 4])
def test_joint_query_gives_the_members_verdicts(n):
    from proofs.claims import JOINTS
    from proofs.runner import run_joint

    joint = JOINTS["r-02+r-2:value"]
    got = run_joint(joint.id, n, timeout=60)
    assert [r.id for r in got] == list(joint.members)
    assert {r.id: r.verdict for r in got} == {cid: EXPECTED[n][cid] for cid in joint.members}
    for r in got:
        if r.verdict is Verdict.REFUTED:
            # the joint model is a counterexample to r-02 itself: an assignment of cost D* onto an
            # n-gon that moves every robot
            ring = Ring(r.witness["ticks"], tuple(r.witness["positions"]))
            det = r.witness["detail"]
            pairs = det["assignment"]
            m = ring.ticks
            assert sorted(t % m for _, t in pairs) == det["polygon"] == sorted(polygon_through(ring, det["polygon"][0]))
            assert sorted(x for x, _ in pairs) == list(ring.positions)
            assert all(x % m != t % m for x, t in pairs)
            assert sum(arc_dist(x, t % m, m) for x, t in pairs) == d_star(ring)
        else:
            assert ("jointly" in r.reason) == (n == 3)


def test_a_rejected_model_of_a_weaker_query_falls_back_to_the_exact_one(monkeypatch):
    import z3

    from proofs import claims as cl
    from proofs import registry
    from proofs.runner import run_claim

    x = z3.Real("x")
    exact = cl.Query([[x > 0, x < 0]], lambda case, m: {}, lambda n, v: (None, None, ""))
    weaker = cl.Query([[x > 0]], lambda case, m: {}, lambda n, v: (None, "not a counterexample", ""),
                      fallback=lambda: exact)
    monkeypatch.setitem(registry.BY_ID, "fake", registry.Claim("fake", "x", z3=registry.Z3Query("x", "x")))
    monkeypatch.setitem(cl.QUERIES, "fake", lambda n: weaker)
    r = run_claim("fake", 3)
    assert r.verdict is Verdict.HOLDS and r.statistics["weaker_query_model_rejected"]
    # without a fallback the same model is reported as UNKNOWN, never as REFUTED
    monkeypatch.setitem(cl.QUERIES, "fake", lambda n: cl.Query(weaker.cases, weaker.extract, weaker.recheck))
    r = run_claim("fake", 3)
    assert r.verdict is Verdict.UNKNOWN and "not a counterexample" in r.reason


@pytest.mark.parametrize("n", [3, 4, 5])
def test_the_cyclic_order_bijections_are_as_cheap_as_all_over_the_reals(n):
    """encoding.optimal's n bijections against all n!, at every real configuration and rotation of the n-gon."""
    import z3

    from proofs.encoding import cyclic_costs, start

    S, cons = start(n)
    v, bound = z3.Real("v"), z3.Real("bound")
    A = S.poly_arcs(v, 0, Fraction(1, n))
    some = z3.Or([z3.Sum([A[j][p[j]] for j in range(n)]) <= bound for p in itertools.permutations(range(n))])
    s = z3.Solver()
    s.add(cons + [v >= 0, v < Fraction(1, n), some] + [k > bound for k in cyclic_costs(A)])
    assert s.check() == z3.unsat


@pytest.mark.parametrize("cid", ["lemma-8", "thm-main:I3:premise", "thm-main:I6:premise"])
def test_invariant_optimal_cases_agree_with_a_free_rotation(cid):
    """The cases at the two mirror n-gons of the line decide as theta free in [0, 1/n) and a bijection matrix did."""
    import z3

    from proofs.claims import QUERIES
    from proofs.claims_symmetry import symmetric_start
    from proofs.encoding import Bijection

    for n in (4, 5, 6):
        q = QUERIES[cid](n)
        S, cons, wlog = symmetric_start(n, "line")
        theta, B = z3.Real("theta"), Bijection(n, "pi")
        free = z3.And([theta >= 0, theta < Fraction(1, n), S.invariant(theta, 0, Fraction(1, n))] + B.constraints()
                      + [B.cost(S.poly_arcs(theta, 0, Fraction(1, n))) <= S.Dstar])
        if cid == "lemma-8":  # a single line through no robot: n even, an odd type
            hyp = [S.lines == 1, z3.Or([S.refl(k) for k in range(1, n, 2)]) if n % 2 == 0 else z3.BoolVal(False)]
        else:
            hyp = [S.classes[cid.split(":")[1]]]
        answers = []
        for cases in (q.cases, [cons + hyp + [w, free] for w in wlog]):
            sat = False
            for case in cases:
                s = z3.Solver()
                s.add(case)
                sat = sat or s.check() == z3.sat
            answers.append(sat)
        assert answers[0] == answers[1], (cid, n)
        if n in EXPECTED:
            assert answers[0] == (EXPECTED[n][cid] is R), (cid, n)


@pytest.mark.parametrize("n", [3, 4, pytest.param(5, marks=pytest.mark.slow)])
def test_the_mirror_free_mover_decides_as_any_mover(n):
    """_one_mover's symmetry breaking (robot 1 .. n/2 moves) loses no counterexample of l-3, l-4, l-8."""
    import z3

    from proofs import claims_move as cl

    for start_cond, routine, kind in ((cl._I1U, "AsymU1dMinSumC", "polygon"), (cl._I1U, "AsymU1dMinSumC", "l-4"),
                                      (cl._I1M, "AsymM1dMinSumC", "polygon")):
        answers = []
        for free in (True, False):
            q = cl._dynamic(n, start_cond, functools.partial(cl._one_mover, mirror_free=free), routine,
                            arrive=kind == "l-4", kind=kind)
            for assertions in (q.cases[0], q.premise):
                s = z3.Solver()
                s.add(assertions)
                answers.append(s.check())
        assert answers[:2] == answers[2:], (n, routine, kind, answers)


@pytest.mark.parametrize("cid", ["r-02", "lemma-8", "thm-main:I3:premise", "l-8"])
def test_the_implicant_of_a_counterexample_implies_the_negation(cid):
    """Witness tidying searches the implicant: it holds at the model's point and implies the case it came from."""
    import z3

    from proofs.claims import QUERIES
    from proofs.runner import _Implicant

    q = QUERIES[cid](4)
    for case in q.cases:
        s = z3.Solver()
        s.add(case)
        if s.check() != z3.sat:
            continue
        model = s.model()
        imp = _Implicant(model)
        for a in case:
            imp.formula(a)
        assert imp.out and z3.is_true(model.eval(z3.And(imp.out), model_completion=True))
        bools = [d() == model[d] for d in model.decls() if d.arity() == 0 and d.range() == z3.BoolSort()]
        t = z3.Solver()
        t.add(imp.out + bools + [z3.Not(z3.And(case))])
        assert t.check() == z3.unsat
        return
    pytest.fail(f"{cid} has no satisfiable case at n = 4")


def test_smt2_files_carry_the_solver_parameters(tmp_path):
    from proofs.runner import run_claim

    run_claim("l-3", 3, smt2_dir=str(tmp_path))
    (f,) = tmp_path.iterdir()
    assert f.read_text().startswith("(set-option :smt.arith.solver 2)\n")


def test_check_sends_joint_queries_instead_of_their_members():
    from verify.check import _z3_tasks

    tasks = _z3_tasks()
    assert tasks[0] == "r-02+r-2:value"
    assert "r-02" not in tasks and "r-2:value" not in tasks and "r-2" in tasks
    assert len(tasks) == len(set(tasks))


# --- the cheaper queries of n = 7, 8 ------------------------------------------------


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_line_cases_give_the_optimum_onto_the_polygon_through_a_robot_at_0(n):
    """Steps 2 and 3 of r-2:value's argument: with a robot at 0, the cheapest bijection onto the n-gon through it
    costs as much as the cheapest sorted line matching of the cases (each a bijection onto that n-gon)."""
    from proofs.claims_assignment import _line_cases

    cases = _line_cases(n)
    assert len(cases) == 2 ** ((n + 1) // 2) + 2 ** (n // 2) - 1
    for targets, perm in cases:
        assert sorted(perm) == list(range(n)) and targets == sorted(targets)
        assert all((t - Fraction(s, n)) % 1 == 0 for t, s in zip(targets, perm))
    m = 2 * n
    for ring in all_rings(n, m):
        if 0 not in ring.positions:
            continue
        best = brute_matching_cost(ring.positions, polygon_through(ring, 0), m)
        line = min(sum(abs(x - t * m) for x, t in zip(ring.positions, targets)) for targets, _ in cases)
        assert line == best, ring


def test_the_rotation_step_finds_the_optimum_with_a_robot_on_its_vertex():
    """Step 1: the optimum over half-tick rotations is attained with some robot on its vertex."""
    for n, m in ((3, 9), (4, 8), (5, 10)):
        for ring in all_rings(n, m):
            at_robots = min(brute_matching_cost(ring.positions, polygon_through(ring, x), m) for x in ring.positions)
            assert at_robots == brute_force_optimum(ring, grid=2)[0], ring


@pytest.mark.parametrize("cid", ["r-1", "obs-endpoint-invariant"])
def test_segment_claims_at_n7(cid):
    r = result(7, cid)
    assert r.verdict is P and r.seconds < 60, r.reason


@pytest.mark.slow
@pytest.mark.parametrize("n,cid,verdict", [(8, "r-2:value", P), (8, "r-02", R), (8, "r-1", P),
                                           (8, "obs-endpoint-invariant", P)])
def test_assignment_and_segment_claims_at_n8(n, cid, verdict):
    r = result(n, cid)
    assert r.verdict is verdict and r.seconds < 60, r.reason
    if verdict is R:
        recheck(cid, r.witness)
