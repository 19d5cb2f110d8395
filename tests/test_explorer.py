"""The explorer: pinned state counts, reduction consistency, replayed counterexamples, planted bugs."""

import io
import json

import pytest

from model.algorithms.registry import get_algorithm
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.domain.reduction import FastCanonicalizer, NaiveCanonicalizer
from scheduler_explorer.sweeps.sweep import run_sweep
from scheduler_explorer.codecs.trace import ReplayError, replay
from verify.cli import main

PAPER = get_algorithm("paper")

# (ticks, start) -> [(states, transitions)] for async fast/none, ssync fast/none, fsync fast/none.
# Where from: this explorer; SPIN agrees with its unreduced ("none") graphs state for state on whole small
# sweeps (tests/test_spin.py), and the reduced states are the classes of the unreduced ones
# (test_reduced_states_are_the_classes_of_the_unreduced below).
PINNED = {
    (12, (0, 1, 5)): [(9, 18), (9, 18), (4, 9), (4, 9), (4, 6), (4, 6)],
    (12, (0, 1, 3)): [(14, 29), (14, 29), (6, 14), (6, 14), (6, 9), (6, 9)],
    (16, (0, 1, 3, 5)): [(348, 1100), (348, 1100), (18, 39), (18, 39), (18, 25), (18, 25)],
    (16, (0, 3, 8, 13)): [(6, 13), (9, 20), (3, 6), (4, 8), (2, 1), (2, 1)],
    (16, (0, 2, 5, 11)): [(10, 19), (10, 19), (5, 9), (5, 9), (5, 5), (5, 5)],
    (20, (0, 2, 3, 7, 11)): [(87, 256), (87, 256), (14, 43), (14, 43), (14, 30), (14, 30)],
    (20, (0, 1, 5, 10, 15)): [(12, 23), (12, 23), (6, 11), (6, 11), (6, 6), (6, 6)],
    (20, (0, 3, 7, 10, 14)): [(7, 12), (7, 12), (4, 6), (4, 6), (4, 3), (4, 3)],
}


@pytest.mark.parametrize("key", sorted(PINNED))
def test_pinned_counts(key):
    m, pos = key
    got = []
    for sch in ("async", "ssync", "fsync"):
        for red in ("fast", "none"):
            e = explore_start(m, pos, ExploreSettings(PAPER, scheduler=sch, reduction=red))
            assert e.complete
            got.append((e.n_states, e.n_transitions))
    assert got == PINNED[key]


@pytest.mark.parametrize("key", sorted(PINNED))
@pytest.mark.parametrize("sch", ["async", "ssync"])
def test_reduced_states_are_the_classes_of_the_unreduced(key, sch):
    m, pos = key
    red = explore_start(m, pos, ExploreSettings(PAPER, scheduler=sch, reduction="fast"))
    full = explore_start(m, pos, ExploreSettings(PAPER, scheduler=sch, reduction="none"))
    canon = FastCanonicalizer(red.group, m, True)
    assert {canon.canon(s) for s in full.states} == set(red.states)
    assert red.verdicts() == full.verdicts()


@pytest.mark.parametrize("key", sorted(PINNED))
def test_naive_mode_is_identical(key):
    m, pos = key
    fast = explore_start(m, pos, ExploreSettings(PAPER))
    naive = explore_start(m, pos, ExploreSettings(PAPER, reduction="naive", cache=False))
    assert naive.states == fast.states
    assert naive.edges == fast.edges
    assert naive.verdicts() == fast.verdicts()
    assert isinstance(naive.canonicalizer, NaiveCanonicalizer)


def test_known_counterexamples_of_the_paper_algorithm():
    e = explore_start(16, (0, 1, 3, 5), ExploreSettings(PAPER))
    assert e.verdicts() == {"collision_free": "holds", "min_sum": "violated", "target_invariance": "violated",
                            "terminates": "violated", "reaches_optimum": "holds",
                            "shortest_paths": "holds"}
    tr = e.trace("terminates")
    # r0 leaves for 13, is stopped after one tick, and {1, 3, 5, 15} is in I3: everyone stops.
    assert [s["action"] for s in tr["steps"]] == ["look", "move", "stop"]
    assert tr["violation"]["class"] == "I3"
    assert tr["states"][-1] == [{"pos": 15, "target": None}, {"pos": 1, "target": None},
                                {"pos": 3, "target": None}, {"pos": 5, "target": None}]
    tr = e.trace("min_sum")
    assert len(tr["steps"]) == 11
    assert tr["violation"]["d_star_before"] == 3 and tr["violation"]["d_star_after"] == 4


def _all_traces(e):
    return [e.trace(p) for p in e.violations]


@pytest.mark.parametrize("sch", ["async", "ssync", "fsync"])
def test_every_counterexample_replays(sch, tmp_path):
    r = run_sweep(4, 16, ExploreSettings(PAPER, scheduler=sch), with_traces=True)
    traces = [t for s in r.starts for _, t in s.traces]
    assert traces
    for t in traces:
        replay(t)
        check_format(t)
    # And through the command line, from a file.
    p = tmp_path / "t.json"
    p.write_text(json.dumps(traces[0]))
    out = io.StringIO()
    assert main(["replay", str(p)], out=out, err=io.StringIO()) == 0
    assert "reproduces" in out.getvalue()


def check_format(t):
    """An independent reading of the trace format (what another program would rely on)."""
    assert t["format"] == "minsum-verify/trace@1"
    for k in ("domain", "ticks", "n", "scheduler", "algorithm", "options", "property", "initial", "steps",
              "states", "loop_start", "violation"):
        assert k in t
    assert len(t["states"]) == len(t["steps"]) + 1
    assert [r["pos"] for r in t["states"][0]] == t["initial"]
    for st in t["steps"]:
        assert st["action"] in ("look", "move", "stop")
        assert 0 <= st["robot"] < t["n"]
        if st["action"] == "look":
            assert st["direction"] in (1, -1) and (st["target"] is None or 0 <= st["target"] < t["ticks"])
        if st["action"] == "move":
            assert 0 <= st["to"] < t["ticks"] + (1 if t["domain"] == "segment" else 0)
    assert isinstance(t["violation"]["text"], str)


def test_tampered_traces_do_not_replay():
    e = explore_start(16, (0, 1, 3, 5), ExploreSettings(PAPER))
    t = e.trace("min_sum")
    bad = json.loads(json.dumps(t))
    bad["steps"][0]["target"] = 12  # the algorithm sends r0 to 13
    with pytest.raises(ReplayError):
        replay(bad)
    bad = json.loads(json.dumps(t))
    bad["steps"] = bad["steps"][:-1]
    bad["states"] = bad["states"][:-1]
    with pytest.raises(ReplayError):
        replay(bad)


def test_replay_exit_codes(tmp_path):
    p = tmp_path / "x.json"
    p.write_text("{not json")
    err = io.StringIO()
    assert main(["replay", str(p)], out=io.StringIO(), err=err) == 2
    assert len(err.getvalue().strip().splitlines()) == 1
    e = explore_start(16, (0, 1, 3, 5), ExploreSettings(PAPER))
    t = e.trace("terminates")
    t["steps"][0]["target"] = 12
    p.write_text(json.dumps(t))
    assert main(["replay", str(p)], out=io.StringIO(), err=io.StringIO()) == 1


@pytest.mark.parametrize("bug, prop, start", [
    ("bug-no-free-path", "collision_free", (20, (0, 1, 2, 3, 4))),
    ("bug-longer-arc", "min_sum", (16, (0, 1, 3, 12))),
    ("bug-orientation-tie", "target_invariance", (16, (0, 1, 2, 5))),
])
def test_planted_bugs_are_caught(bug, prop, start):
    m, pos = start
    paper = explore_start(m, pos, ExploreSettings(PAPER))
    buggy = explore_start(m, pos, ExploreSettings(get_algorithm(bug)))
    assert paper.verdict(prop) == "holds"
    assert buggy.verdict(prop) == "violated"
    replay(buggy.trace(prop))


def test_planted_bug_sweep_counts():
    counts = {}
    for bug in ("bug-no-free-path", "bug-longer-arc", "bug-orientation-tie"):
        counts[bug] = run_sweep(4, 16, ExploreSettings(get_algorithm(bug)), with_traces=False).counts()
    assert counts["bug-no-free-path"]["collision_free"] == 9
    assert counts["bug-longer-arc"]["min_sum"] == 20
    assert counts["bug-orientation-tie"]["target_invariance"] == 17


def test_sweep_n4_m16_pinned():
    r = run_sweep(4, 16, ExploreSettings(PAPER), with_traces=False)
    assert len(r.starts) == 72
    assert (r.total_states, r.total_transitions) == (2026, 5636)
    assert r.counts() == {"collision_free": 0, "min_sum": 4, "target_invariance": 4, "terminates": 37, "reaches_optimum": 0,
                          "shortest_paths": 0}
    by = r.counts_by_class()
    assert by["I3"]["terminates"] == 21 == by["I3"]["starts"]
    assert by["I1"] == {"starts": 44, "collision_free": 0, "min_sum": 4, "target_invariance": 4, "terminates": 13, "reaches_optimum": 0,
                       "shortest_paths": 0}


def test_sweep_n5_m20_pinned():
    r = run_sweep(5, 20, ExploreSettings(PAPER), with_traces=False)
    assert len(r.starts) == 406
    assert (r.total_states, r.total_transitions) == (32009, 113388)
    assert r.counts() == {"collision_free": 0, "min_sum": 0, "target_invariance": 0, "terminates": 0, "reaches_optimum": 0,
                          "shortest_paths": 0}


@pytest.mark.slow
def test_largest_start_of_6_at_24_is_decided_within_the_default_bound():
    # 6 @ 24 is verify check --n 6's circle; with a 2,000,000 bound this start (and two others) stayed unknown
    e = explore_start(24, (0, 1, 2, 4, 5, 7), ExploreSettings(PAPER))
    assert e.complete and (e.n_states, e.n_transitions) == (3357973, 21031792)
    assert e.verdicts() == {"collision_free": "holds", "min_sum": "violated", "target_invariance": "violated",
                            "terminates": "violated", "reaches_optimum": "holds",
                            "shortest_paths": "holds"}


def test_explore_cli(tmp_path):
    out = io.StringIO()
    rc = main(["explore", "--ticks", "16", "0,1,3,5", "--out", str(tmp_path), "--json",
               "--graph", str(tmp_path / "g.graphml")], out=out, err=io.StringIO())
    assert rc == 1
    d = json.loads(out.getvalue())
    assert d["states"] == 348 and d["properties"]["min_sum"]["verdict"] == "REFUTED"
    assert (tmp_path / "g.graphml").exists()
    for prop, info in d["properties"].items():
        if info["trace"]:
            replay(json.loads(open(info["trace"]).read()))
    out = io.StringIO()
    assert main(["explore", "--ticks", "20", "0,2,3,7,11", "--out", str(tmp_path)], out=out, err=io.StringIO()) == 0
    assert "states: 87, transitions: 256 (" in out.getvalue()


def test_explore_bad_input():
    for argv in (["explore", "--ticks", "16", "0,1,1,5"], ["explore", "--ticks", "16", "0,1,3,5", "--option", "tiebreak=zzz"],
                 ["explore", "--ticks", "16", "0,1,3,5", "--scheduler", "bogus"], ["explore", "--ticks", "16", "0,1,3,5", "--delta", "0"]):
        err = io.StringIO()
        assert main(argv, out=io.StringIO(), err=err) == 2
        assert len(err.getvalue().strip().splitlines()) == 1 and "Traceback" not in err.getvalue()


def test_segment_exploration():
    e = explore_start(16, (0, 3, 5, 9), ExploreSettings(PAPER, domain="segment"))
    assert e.complete and e.verdicts()["collision_free"] == "holds"
    r = run_sweep(3, 12, ExploreSettings(PAPER, domain="segment"), with_traces=True)
    for s in r.starts:
        for _, t in s.traces:
            replay(t)
