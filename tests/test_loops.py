"""Every loop runs every algorithm: random decision tables through the generic, compact and compiled
loops, which must agree on successors, states, transitions, verdicts and traces; tables from files."""

import json
import random

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from model.algorithms.frame import Decision
from model.algorithms.registry import Algorithm, get_algorithm
from model.algorithms.table import DecisionTable, regular_polygon, table_from_json, tabulate
from model.errors import InputError
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start, explore_with
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.domain.semantics import AsyncCodec, Semantics, successors
from scheduler_explorer.loops.settings import numba_available
from scheduler_explorer.sweeps.sweep import run_sweep, starts_for
from verify.cli import main

LOOPS = ["generic", "python"] + (["numba"] if numba_available() else [])


def _table_alg(seed: int, n: int, m: int, p_move: float) -> Algorithm:
    """A random decision table: each view moves (to a random tick, either way) with probability p_move."""
    rng = random.Random(seed)
    entries = []
    from itertools import combinations

    for rest in combinations(range(1, m), n - 1):
        if rng.random() < p_move:
            t = rng.randrange(1, m)
            entries.append(((0,) + rest, Decision(t, rng.choice((1, -1)), regular_polygon(t, n, m), "table")))
    return Algorithm(f"table:random-{seed}", (), DecisionTable(m, n, tuple(entries)))


def _snapshot(e):
    return (list(e.states), list(e.parent), list(e.edges), {k: set(v) for k, v in e.self_loops.items()},
            {k: (v.prop, v.src, v.dst, v.detail, v.cycle) for k, v in e.violations.items()},
            e.violation_counts, e.complete, e.goal_states, e.deadlocks, e.collision_states,
            e.n_states, e.n_transitions, e.verdicts())


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10**6), n=st.sampled_from([3, 4]), k=st.integers(2, 3),
       p_move=st.sampled_from([0.3, 0.7, 1.0]), rigid=st.booleans(), pick=st.integers(0, 10**6))
def test_random_tables_give_the_same_exploration_on_every_loop(seed, n, k, p_move, rigid, pick):
    m = n * k
    alg = _table_alg(seed, n, m, p_move)
    spec = DomainSpec("circle", m)
    sem = Semantics(spec, "async", rigid, 1)
    # a small bound: random tables wander, and a run cut at the bound must agree too
    s = ExploreSettings(alg, rigid=rigid, max_states=3000)
    starts = starts_for("circle", n, m)
    start = starts[pick % len(starts)]
    got = {loop: explore_with(start, s, sem, CachedOracle(alg, spec), loop=loop) for loop in LOOPS}
    want = _snapshot(got["generic"])
    for loop, e in got.items():
        assert _snapshot(e) == want, loop
    # traces are rebuilt from the reduced graph in the real frame, whatever loop recorded it
    traces = {p: got["generic"].trace(p) for p in got["generic"].violations}
    for loop, e in got.items():
        assert {p: e.trace(p) for p in e.violations} == traces, loop


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), delta=st.integers(1, 2), rigid=st.booleans(), pick=st.integers(0, 10**6))
def test_random_tables_give_the_semantics_successors_in_the_codec(seed, delta, rigid, pick):
    """The compact loop's expansion of random states is the generic semantics', in order."""
    n, m = 4, 12
    alg = _table_alg(seed, n, m, 0.8)
    spec = DomainSpec("circle", m)
    sem = Semantics(spec, "async", rigid, delta)
    oracle = CachedOracle(alg, spec)
    codec = AsyncCodec.get(sem, n)
    rng = random.Random(pick)
    pos = sorted(rng.sample(range(m), n))
    state = []
    for x in pos:  # random robots: idle, or committed with some progress
        if rng.random() < 0.5:
            state.append((x, -1, 0, 0))
        else:
            state.append((x, rng.choice([t for t in range(m) if t != x]), rng.choice((1, -1)), rng.randint(0, delta)))
    state = tuple(state)
    s = codec.pack(state)
    mask = sum(1 << r[0] for r in state)
    got = [(t[0], t[1], None if len(t) < 3 else codec.unpack(t[2]))
           for t in codec.expand(s, codec.codes(s), mask, oracle.choices_mask(mask))]
    kinds = {0: "self", 1: "look", 2: "move", 3: "stop"}
    want = [("self" if t.self_loop else t.steps[0].action, t.actors[0],
             None if t.self_loop else tuple(sorted(t.next))) for t in successors(sem, oracle, state)]
    assert [(kinds[k], i, nxt) for k, i, nxt in got] == want


@pytest.mark.parametrize("alg, m, start", [("bug-longer-arc", 16, (0, 1, 3, 5)), ("bug-longer-arc", 20, (0, 1, 2, 4, 13)),
                                           ("bug-longer-arc", 12, (0, 2, 4))])
def test_the_newest_property_is_checked_by_every_loop(alg, m, start):
    """shortest_paths, added to the registry and the judge alone (tests/test_judge.py): every loop records the
    same first violation and count, and its trace replays."""
    from scheduler_explorer.codecs.trace import replay

    s = ExploreSettings(get_algorithm(alg))
    got = {loop: explore_start(m, start, s, loop=loop) for loop in LOOPS}
    want = _snapshot(got["generic"])
    assert got["generic"].verdict("shortest_paths") == "violated"
    for loop, e in got.items():
        assert _snapshot(e) == want, loop
        v = e.violations["shortest_paths"]
        assert v.detail["distance_after"] >= v.detail["distance_before"]
    replay(got["generic"].trace("shortest_paths"))


def test_the_loops_judge_every_property_on_other_schedulers_and_reductions():
    """The generic loop's events (``judge.transition_events``) for rounds and unreduced states: one judge there too."""
    for scheduler, reduction in (("ssync", "fast"), ("fsync", "fast"), ("async", "none"), ("async", "naive")):
        s = ExploreSettings(get_algorithm("bug-longer-arc"), scheduler=scheduler, reduction=reduction, max_states=20000)
        e = explore_start(16, (0, 1, 3, 5), s)
        assert set(e.verdicts()) == set(PROPERTY_NAMES)
        for p in e.violations:
            t = e.trace(p)
            if t is not None:
                from scheduler_explorer.codecs.trace import replay

                replay(t)


def test_the_paper_as_a_table_is_the_paper():
    """The paper's algorithm tabulated over every view explores exactly as the paper's algorithm."""
    paper = get_algorithm("paper")
    table = tabulate(paper.decide_circle, 4, 16)
    as_table = Algorithm("table:paper-4-16", (), table)
    for loop in LOOPS:
        a = run_sweep(4, 16, ExploreSettings(paper), with_traces=False, loop=loop)
        b = run_sweep(4, 16, ExploreSettings(as_table), with_traces=False, loop=loop)
        # pinned in tests/test_parallel.py: 72 starts, 2,026 states, 5,636 transitions
        assert (len(b.starts), b.total_states, b.total_transitions) == (72, 2026, 5636)
        assert [(s.positions, s.verdicts) for s in a.starts] == [(s.positions, s.verdicts) for s in b.starts]


def test_a_non_default_option_runs_on_the_compact_loops():
    """unsolvable=proceed (an I3 start it solves, README) on every loop, with the same verdicts."""
    alg = get_algorithm("paper", {"unsolvable": "proceed"})
    got = {loop: explore_start(16, (0, 1, 5, 6), ExploreSettings(alg), loop=loop) for loop in LOOPS}
    assert {loop: e.verdicts() for loop, e in got.items()} == {loop: dict.fromkeys(e.verdicts(), "holds")
                                                                for loop, e in got.items()}
    assert len({e.n_states for e in got.values()}) == 1


def test_a_table_file_runs_from_the_command_line(tmp_path):
    import io

    table = tabulate(get_algorithm("paper").decide_circle, 4, 16)
    path = tmp_path / "paper.json"
    path.write_text(json.dumps(table.to_json()))
    out, err = io.StringIO(), io.StringIO()
    code = main(["explore", "--ticks", "16", "0,1,3,5", "--algorithm", f"table:{path}", "--out", str(tmp_path / "t")],
                out, err)
    ref_out = io.StringIO()
    ref = main(["explore", "--ticks", "16", "0,1,3,5", "--out", str(tmp_path / "r")], ref_out, io.StringIO())
    assert code == ref == 1 and err.getvalue() == ""

    def verdicts(text):  # the property lines without the trace paths, which differ
        return [ln.split("  [")[0] for ln in text.splitlines() if ln.split()[:1] and ln.split()[0] in PROPERTY_NAMES]

    assert len(verdicts(out.getvalue())) == len(PROPERTY_NAMES) and verdicts(out.getvalue()) == verdicts(ref_out.getvalue())
    # the same runs, but what they cover differs: a table belongs to its grid
    assert "this grid only" in out.getvalue() and "this grid only" not in ref_out.getvalue()


@pytest.mark.parametrize("data, words", [
    ({"format": "nope"}, "is not a minsum-verify/algorithm-table@1 file"),
    ({"format": "minsum-verify/algorithm-table@1", "ticks": 16, "n": 4, "entries": [{"view": [1, 2, 3, 4], "target": 5, "direction": 1}]},
     "the view must be 4 distinct sorted ticks"),
    ({"format": "minsum-verify/algorithm-table@1", "ticks": 16, "n": 4, "entries": [{"view": [0, 2, 3, 4], "target": 0, "direction": 1}]},
     "target must be in 1..15"),
    ({"format": "minsum-verify/algorithm-table@1", "ticks": 16, "n": 4, "entries": [{"view": [0, 2, 3, 4]}]},
     "entry 0 needs 'view'"),
])
def test_bad_tables_are_named(data, words):
    with pytest.raises(InputError, match=words):
        table_from_json(data, "t.json")


def test_a_table_for_another_grid_is_refused():
    table = tabulate(get_algorithm("paper").decide_circle, 4, 16)
    alg = Algorithm("table:x", (), table)
    with pytest.raises(InputError, match="for 4 robots on 16 ticks, not 4 on 20"):
        explore_start(20, (0, 1, 3, 5), ExploreSettings(alg))
