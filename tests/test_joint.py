"""Joint graphs (``scheduler_explorer.joint_graphs.joint``): one state graph for all starts, up to every isometry,
against the plain explorer start by start, SPIN on small starts, and the full canonical form."""

import shutil

import numpy as np
import pytest
from hypothesis import given, settings as hsettings, strategies as st

from model.algorithms.registry import get_algorithm
from model.errors import InputError
from model.geometry import Ring
from model.verdicts import Verdict
from scheduler_explorer.loops import kernel as K
from scheduler_explorer.loops import kernel_structs as KS
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.joint_graphs.joint import JOINT_PROPERTIES, explore_joint, stops_anytime
from scheduler_explorer.joint_graphs.joint_compact import explore_joint_compact
from scheduler_explorer.codecs.kernel_codes import BitCodes
from scheduler_explorer.spin.promela import build_model
from scheduler_explorer.spin.spin import check_model
from scheduler_explorer.loops.settings import numba_available
from scheduler_explorer.sweeps.sweep import decide_jointly, run_sweep, starts_for

pytestmark = pytest.mark.skipif(not numba_available(), reason="joint graphs need the compiled kernel (numba)")


# the joint graph (one store: a second one, which built the same graph, was removed, issue 27)
EXPLORERS = pytest.mark.parametrize("explore", [explore_joint], ids=["joint"])


def _anytime(m, starts, settings, **kw):
    """The compact joint graph in which a robot may be stopped before it moved (``joint.stops_anytime``)."""
    return explore_joint_compact(m, starts, stops_anytime(settings), **kw)


# where only the positions matter (polygons, collisions, min_sum, deadlocks) the δ = 0 graph must agree too
SAFETY_EXPLORERS = pytest.mark.parametrize("explore", [explore_joint, _anytime], ids=["joint", "anytime"])


def _compare(alg, n, m, explore=explore_joint, **options):
    """(joint result, plain sweep) with every start's joint verdicts checked against the plain ones."""
    settings = ExploreSettings(get_algorithm(alg, options) if options else get_algorithm(alg))
    plain = run_sweep(n, m, settings, with_traces=False)
    joint = explore(m, [s.positions for s in plain.starts], settings)
    assert joint.complete and all(s.complete for s in plain.starts)
    for s in plain.starts:
        got = dict(joint.verdicts[s.positions])
        assert tuple(got) == JOINT_PROPERTIES
        for p, v in got.items():
            # terminates with a min_sum break needs the fair-cycle search, which the joint graph leaves out
            if p == "terminates" and v == Verdict.UNKNOWN:
                assert got["min_sum"] == Verdict.REFUTED, s.positions
            else:
                assert v == s.verdict(p), (s.positions, p)
    return joint, plain


def _refuted(plain, prop):
    return sum(1 for s in plain.starts if s.verdict(prop) == Verdict.REFUTED)


# every start of n <= 5 at the default ticks (4n), the planted bugs (which collide and stop off the
# optimum), and the other tick counts of the benchmark and of tests/test_summaries.py
CASES = [("paper", 3, 12), ("paper", 4, 16), ("paper", 5, 20), ("bug-no-free-path", 5, 20), ("bug-longer-arc", 4, 16)]
SLOW_CASES = [("paper", 3, 18), ("paper", 4, 24), ("bug-no-free-path", 3, 12), ("bug-no-free-path", 4, 16),
              ("bug-longer-arc", 3, 12), ("bug-longer-arc", 5, 20), ("bug-orientation-tie", 4, 16),
              ("bug-orientation-tie", 5, 20), ("paper", 5, 30), ("paper", 6, 24), ("bug-no-free-path", 4, 24),
              ("bug-longer-arc", 4, 24)]


@EXPLORERS
@pytest.mark.parametrize("case", CASES + [pytest.param(c, marks=pytest.mark.slow) for c in SLOW_CASES],
                         ids=lambda c: "-".join(map(str, c)))
def test_joint_verdicts_are_the_plain_ones(case, explore):
    joint, plain = _compare(*case, explore=explore)
    assert joint.states < plain.total_states or plain.total_states < 100
    if case[0] in ("bug-no-free-path", "bug-longer-arc") and case[1] > 3:  # not all HOLDS: these bugs collide
        assert _refuted(plain, "collision_free") > 0
    if case[0] == "bug-longer-arc":  # and this one heads the long way round: the registry's newest property
        assert _refuted(plain, "shortest_paths") > 0
        assert sum(dict(v)["shortest_paths"] == Verdict.REFUTED for v in joint.verdicts.values()) == _refuted(plain, "shortest_paths")


def _plain_polygons(m, start, settings):
    """The goal polygons a start's runs stop on, from its own exploration (stored states are
    representatives under its group: their images are reached too)."""
    e = explore_start(m, start, settings)
    got = set()
    for state in e.states:
        pos = tuple(r[0] for r in state)
        if all(r[1] < 0 for r in state) and len(set(pos)) == len(pos) and Ring(m, tuple(sorted(pos))).is_uniform():
            for g in e.group:
                got.add(tuple(sorted(g.apply(x, m) for x in pos)))
    return got


@pytest.mark.parametrize("alg,n,m", [("paper", 4, 16), ("bug-longer-arc", 4, 16), ("paper", 3, 18),
                                     pytest.param("paper", 5, 20, marks=pytest.mark.slow),
                                     pytest.param("bug-no-free-path", 5, 20, marks=pytest.mark.slow)])
@SAFETY_EXPLORERS
def test_joint_polygons_are_the_ones_each_start_stops_on(alg, n, m, explore):
    # reaches_optimum at every n <= 5 holds for every algorithm here, so this checks the part of the
    # joint graph it rests on: each start's polygons, mapped back through the isometries on its edges
    settings = ExploreSettings(get_algorithm(alg))
    starts = starts_for("circle", n, m)
    joint = explore(m, starts, settings)
    for p in starts:
        assert set(joint.polygons[p]) == _plain_polygons(m, p, settings), p
    if (alg, n, m) == ("paper", 4, 16):  # starts whose runs can stop on either of two polygons
        assert sum(len(v) > 1 for v in joint.polygons.values()) > 0


@pytest.mark.slow
@EXPLORERS
def test_joint_options_that_move_unsolvable_starts(explore):
    # I3 and I6 starts moving: runs that break min_sum and wander, as the open starts of 6 @ 36 do
    joint, plain = _compare("paper", 4, 16, explore=explore, unsolvable="proceed", i5="proceed")
    assert plain.counts()["min_sum"] > 0


@EXPLORERS
def test_pinned_joint_state_counts(explore):
    # every start of 5 @ 20 in one graph: 4,954 states (21,243 transitions) against the plain sweep's 32,009
    s = ExploreSettings(get_algorithm("paper"))
    got = explore(20, starts_for("circle", 5, 20), s)
    assert (got.states, got.transitions) == (4954, 21243)


@EXPLORERS
def test_bound_leaves_later_roots_unknown_and_keeps_what_it_decides(explore):
    # roots are explored one after the other: the bound leaves the later ones (and those reaching a
    # state it left unexpanded) unknown; whatever the cut graph decides, the whole one decides alike
    starts = starts_for("circle", 5, 20)
    r = explore(20, starts, ExploreSettings(get_algorithm("bug-no-free-path"), max_states=1000))
    assert not r.complete and r.states == 1000
    full = explore(20, starts, ExploreSettings(get_algorithm("bug-no-free-path")))
    assert full.complete
    got = [v for vs in r.verdicts.values() for _, v in vs]
    assert Verdict.UNKNOWN in got and Verdict.HOLDS in got and Verdict.REFUTED in got
    for p, vs in r.verdicts.items():
        for (prop, v), (_, w) in zip(vs, full.verdicts[p]):
            assert v == Verdict.UNKNOWN or v == w, (p, prop)


@EXPLORERS
def test_joint_rejects_what_it_cannot_run(explore):
    with pytest.raises(InputError):
        explore(12, [(0, 4, 8)], ExploreSettings(get_algorithm("paper"), domain="segment"))
    with pytest.raises(InputError):
        explore(12, [(0, 4, 8), (0, 1, 2, 3)], ExploreSettings(get_algorithm("paper")))


@hsettings(max_examples=200, deadline=None)
@given(st.data())
def test_full_canonical_form_is_one_per_class(data):
    m = data.draw(st.sampled_from([12, 20, 36]))
    n = data.draw(st.integers(3, 6))
    pos = data.draw(st.lists(st.integers(0, m - 1), min_size=n, max_size=n, unique=True))
    if data.draw(st.booleans()):  # a collision state: two robots on one tick
        pos[1] = pos[0]
    robots = []
    for x in pos:
        if data.draw(st.booleans()):
            robots.append((x, -1, 0, 0))
        else:
            robots.append((x, data.draw(st.integers(0, m - 1)), data.draw(st.sampled_from([-1, 1])),
                           data.draw(st.integers(0, 1))))
    sg, sh = data.draw(st.sampled_from([-1, 1])), data.draw(st.integers(0, m - 1))
    bits = BitCodes.get(m, True, 1)

    def canon(state):
        row = np.array(sorted(bits.code(r) for r in state), np.int64)
        tr = K.k_canon_full(row, KS.grid_of(bits, n), *(np.empty(k * n, np.int64) for k in (1, 4, 1, 1, 1)))
        return tuple(int(c) for c in row), int(tr)

    def moved(state, a, b):
        return tuple(sorted(((a * x + b) % m, -1 if t < 0 else (a * t + b) % m, d * a, v) for x, t, d, v in state))

    state = tuple(sorted(robots))
    rep, tr = canon(state)
    assert canon(moved(state, sg, sh))[0] == rep  # one representative per class
    a, b = (-1, tr - m) if tr >= m else (1, tr)
    assert tuple(sorted(bits.code(r) for r in moved(state, a, b))) == rep  # the isometry it reports


@pytest.mark.parametrize("alg,shared,store,anytime", [
    ("bug-no-free-path", False, "graph", False), ("paper", True, "graph", False),
    ("bug-no-free-path", False, "compact", True), ("paper", True, "compact", True)])
def test_sweep_decides_the_starts_cut_by_the_bound_jointly(alg, shared, store, anytime):
    # 5 @ 20 with a bound of 40 states per start: starts stop at it, and the joint graph of those
    # gives them the verdicts of the unbounded sweep; the other verdicts and starts are untouched
    n, m = 5, 20
    full = run_sweep(n, m, ExploreSettings(get_algorithm(alg)), with_traces=False)
    cut = run_sweep(n, m, ExploreSettings(get_algorithm(alg), max_states=40), with_traces=False, shared=shared)
    got = run_sweep(n, m, ExploreSettings(get_algorithm(alg), max_states=40), with_traces=False, shared=shared,
                    joint=1_000_000, joint_store=store, joint_stops_anytime=anytime)
    opened = [s for s in cut.starts if any(s.verdict(p) == Verdict.UNKNOWN for p in JOINT_PROPERTIES)]
    assert opened and got.joint[0] == len(opened) and got.joint[3]
    assert all(c.verdict(p) != Verdict.UNKNOWN for c in got.starts for p in ("collision_free", "min_sum", "reaches_optimum"))
    for a, b, c in zip(full.starts, cut.starts, got.starts):
        assert a.positions == b.positions == c.positions
        assert c.joint == (b in opened)
        for p in JOINT_PROPERTIES:
            assert c.verdict(p) == a.verdict(p) or (p == "terminates" and c.verdict(p) == Verdict.UNKNOWN)
        assert [v for p, v in c.verdicts if p not in JOINT_PROPERTIES] == [v for p, v in b.verdicts if p not in JOINT_PROPERTIES]


@pytest.mark.skipif(shutil.which("spin") is None or shutil.which("gcc") is None, reason="spin and gcc are needed")
@pytest.mark.parametrize("alg,n,m,starts", [
    ("bug-no-free-path", 4, 16, [(0, 1, 3, 5), (0, 1, 2, 7), (0, 2, 5, 9)]),
    ("bug-longer-arc", 4, 16, [(0, 1, 3, 5), (0, 1, 4, 6)]),
    ("paper", 5, 20, [(0, 1, 3, 6, 10), (0, 2, 3, 7, 12)]),
])
@SAFETY_EXPLORERS
def test_joint_verdicts_are_spins(alg, n, m, starts, explore):
    # SPIN searches each start's whole unreduced state space; the joint graph has them all at once
    settings = ExploreSettings(get_algorithm(alg))
    joint = explore(m, starts, settings)
    for p in starts:
        spin = check_model(build_model(m, p, ExploreSettings(get_algorithm(alg), reduction="none"))).verdicts()
        got = dict(joint.verdicts[p])
        assert {q: str(got[q]) for q in ("collision_free", "min_sum", "reaches_optimum")} == \
            {q: spin[q] for q in ("collision_free", "min_sum", "reaches_optimum")}, p
        if got["terminates"] != Verdict.UNKNOWN:  # pan's invalid end states are the deadlocks
            assert (got["terminates"] == Verdict.REFUTED) == (spin["deadlock"] == "violated"), p


def test_root_budget_drops_the_roots_that_outgrow_it():
    starts = starts_for("circle", 5, 20)
    s = ExploreSettings(get_algorithm("bug-no-free-path"))
    full = explore_joint(20, starts, s)
    some = explore_joint(20, starts, s, root_budget=30)
    assert not some.complete and some.states < full.states
    got = [v for vs in some.verdicts.values() for _, v in vs]
    assert Verdict.UNKNOWN in got and Verdict.HOLDS in got
    for p, vs in some.verdicts.items():
        for (prop, v), (_, w) in zip(vs, full.verdicts[p]):
            assert v == Verdict.UNKNOWN or v == w, (p, prop)


@pytest.mark.parametrize("alg,n,m,bound,budget,want", [
    ("paper", 4, 24, None, None, (17030, 80695, True)), ("bug-no-free-path", 5, 20, None, None, (1184, 2735, True)),
    ("paper", 5, 20, 3000, None, (3000, 11767, False)), ("paper", 5, 30, 60_000, 2000, (9493, 51177, False))])
def test_the_store_builds_the_graph_it_built_before(alg, n, m, bound, budget, want):
    # the sizes of the compact store before its expansion became the kernel's (issue 27): the same graph, also
    # where the bound cuts it and where roots that outgrow their budget are dropped again; ``graph`` and
    # ``compact`` name this one store now
    assert explore_joint_compact is explore_joint
    settings = ExploreSettings(get_algorithm(alg), **({} if bound is None else {"max_states": bound}))
    stats = {}
    b = explore_joint(m, starts_for("circle", n, m), settings, root_budget=budget, stats=stats)
    assert (b.states, b.transitions, b.complete) == want
    assert stats["bytes"] < 100 * b.states + 8 * 4096


def test_spilled_edges_and_the_growth_log(tmp_path):
    # the forward edges read back from disk for the reversal give the same graph; the log has one row per
    # root explored, its graph's states growing, the last one the graph's size
    settings = ExploreSettings(get_algorithm("paper"), max_states=60_000)
    starts = starts_for("circle", 5, 30)
    plain, spilled = {}, {}
    a = explore_joint_compact(30, starts, settings, root_budget=2000, stats=plain)
    b = explore_joint_compact(30, starts, settings, root_budget=2000, stats=spilled, spill=str(tmp_path))
    assert (a.states, a.transitions, a.complete, a.verdicts, a.polygons) == \
        (b.states, b.transitions, b.complete, b.verdicts, b.polygons)
    assert plain["roots"] == spilled["roots"] and list(tmp_path.iterdir()) == []  # the files were unlinked
    sizes = [k for _, k, _ in plain["roots"]]
    assert len(sizes) > 1 and sizes == sorted(sizes)
    assert {p for p, _, _ in plain["roots"]} <= set(starts)


def test_edges_start_small_where_the_whole_room_is_refused(monkeypatch):
    # a system that will not map 12 edges per state of the bound at once: the store starts small and grows
    # by half, to the same graph
    import scheduler_explorer.joint_graphs.joint_compact as JC

    settings = ExploreSettings(get_algorithm("paper"), max_states=2_000_000)
    starts = starts_for("circle", 5, 20)
    want = explore_joint_compact(20, starts, settings)
    real = JC._np.empty

    def empty(shape, dtype=float):
        if not isinstance(shape, tuple) and shape >= JC.EDGES_PER_STATE * settings.max_states:
            raise MemoryError
        return real(shape, dtype)

    monkeypatch.setattr(JC._np, "empty", empty)
    monkeypatch.setattr(JC, "FIRST_EDGES", 1024)  # 5 @ 20 has about 20,000 edges: it grows several times
    store = JC.CompactStore(5, settings.max_states)
    assert len(store.edst) == 1024
    got = explore_joint_compact(20, starts, settings)
    assert (got.states, got.transitions, got.verdicts) == (want.states, want.transitions, want.verdicts)


def test_the_joint_stage_after_the_sweep_is_run_sweeps():
    # decide_jointly on a finished sweep (its workers gone) changes it as run_sweep(joint=...) would
    settings = ExploreSettings(get_algorithm("paper"), max_states=40)
    inline = run_sweep(5, 20, settings, with_traces=False, shared=True, joint=1_000_000, joint_store="compact",
                       joint_stops_anytime=True)
    later = run_sweep(5, 20, settings, with_traces=False, shared=True)
    stats = {}
    decide_jointly(later, settings, 1_000_000, store="compact", stops_anytime=True, stats=stats)
    assert later.joint == inline.joint and later.starts == inline.starts
    assert stats["roots"][-1][1] == later.joint[1]
    with pytest.raises(InputError):
        decide_jointly(later, settings, 1000, store="disk")


def test_sweep_refuses_an_unknown_joint_store():
    with pytest.raises(InputError):
        run_sweep(3, 12, ExploreSettings(get_algorithm("paper")), joint=1000, joint_store="disk")


@pytest.mark.parametrize("case", CASES + [("paper", 5, 30)] + [pytest.param(c, marks=pytest.mark.slow) for c in SLOW_CASES],
                         ids=lambda c: "-".join(map(str, c)))
def test_stopping_before_the_first_tick_keeps_the_safety_verdicts(case):
    # joint.stops_anytime: at δ = 0 every start has the plain δ = 1 verdicts of collision_free, min_sum
    # and reaches_optimum, stops on the same polygons and reaches a deadlock iff it does at δ = 1
    alg, n, m = case
    settings = ExploreSettings(get_algorithm(alg))
    plain = run_sweep(n, m, settings, with_traces=False)
    starts = [s.positions for s in plain.starts]
    exact = explore_joint_compact(m, starts, settings)
    anytime = _anytime(m, starts, settings)
    assert anytime.complete and anytime.states < exact.states
    assert anytime.polygons == exact.polygons
    for s in plain.starts:
        got, ref = dict(anytime.verdicts[s.positions]), dict(exact.verdicts[s.positions])
        for p in ("collision_free", "min_sum", "reaches_optimum"):
            assert got[p] == s.verdict(p), (s.positions, p)
        assert got["terminates"] in (Verdict.UNKNOWN, Verdict.REFUTED)
        assert (got["terminates"] == Verdict.REFUTED) == (ref["terminates"] == Verdict.REFUTED), s.positions


def test_stops_anytime_only_changes_delta_one():
    s = ExploreSettings(get_algorithm("paper"))
    assert stops_anytime(s).delta == 0 and stops_anytime(stops_anytime(s)) == stops_anytime(s)
    assert stops_anytime(ExploreSettings(get_algorithm("paper"), delta=2)).delta == 2
