"""``verify simulate``: continuous runs, their traces (replayed by ``verify replay``), and witnesses
re-checked on the real circle."""

from __future__ import annotations

import io
import json
from fractions import Fraction

import pytest

from model.algorithms.real import RealDecisions, is_symmetric, real_anchored_costs
from model.algorithms.registry import get_algorithm
from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.simulation.adversary import STRATEGIES, solved
from scheduler_explorer.simulation.continuous import RealStep, apply, initial_state, make_context
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.simulation.sim_trace import RecheckError, recheck_witness, run_grid, trace_of
from scheduler_explorer.simulation.simulator import SimSettings, simulate
from scheduler_explorer.codecs.trace import ReplayError, replay
from verify.cli import main

PAPER = get_algorithm("paper")


def _cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    return main(list(argv), out, err), out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def run_0124():
    """500 runs from 0,1,2,4 on 16 ticks, seed 1: the start whose min_sum holds on 16 ticks but not on 32."""
    return simulate(PAPER, (0, 1, 2, 4), 16, SimSettings(runs=500, seed=1))


def test_finds_the_min_sum_violation_the_grid_of_16_misses(run_0124):
    rep = run_0124
    assert (rep.runs, rep.steps) == (500, 7703)
    assert rep.counts == {"terminates": 69, "target_invariance": 29, "min_sum": 10}
    assert rep.ends == {"goal": 431, "deadlock": 69, "collision": 0, "violation": 0, "unfinished": 0}
    assert {s: rep.runs_by_strategy[s] for s in STRATEGIES} == dict.fromkeys(STRATEGIES, 100)
    # on 16 ticks the explorer proves min_sum and target_invariance: the runs leave that grid
    e = explore_start(16, (0, 1, 2, 4), ExploreSettings(PAPER))
    assert e.verdict("min_sum") == Verdict.HOLDS and e.verdict("target_invariance") == Verdict.HOLDS
    v = next(v for v in rep.violations if v.prop == "min_sum")
    assert run_grid(rep.ctx, v.steps) > 16


def test_every_trace_replays_and_rechecks(run_0124):
    """``verify replay``'s re-execution, end to end, on the least common grid of each run."""
    rep = run_0124
    props = set()
    for v in rep.violations:
        tr = trace_of(PAPER, rep.ctx, v, {"found_by": f"verify simulate, strategy {v.strategy}"})
        assert tr["ticks"] == run_grid(rep.ctx, v.steps) and tr["ticks"] % 16 == 0
        assert tr["delta"] == tr["ticks"] // 64  # δ = 1/(4m) of a turn, in the trace's ticks
        records = replay(tr)
        assert len(records) == len(tr["steps"]) + 1
        assert recheck_witness(tr).text == tr["violation"]["text"]
        props.add(v.prop)
    assert props == {"terminates", "target_invariance", "min_sum"}


def test_a_tampered_trace_does_not_replay(run_0124):
    v = next(v for v in run_0124.violations if v.prop == "min_sum")
    tr = trace_of(PAPER, run_0124.ctx, v)
    last = tr["steps"][-1]
    tr["steps"][-1] = {"action": "stop", "robot": last["robot"]}
    with pytest.raises(ReplayError):
        replay(tr)


def test_runs_are_deterministic_for_a_seed():
    a = simulate(PAPER, (0, 3, 6, 10), 16, SimSettings(runs=60, seed=7))
    b = simulate(PAPER, (0, 3, 6, 10), 16, SimSettings(runs=60, seed=7))
    c = simulate(PAPER, (0, 3, 6, 10), 16, SimSettings(runs=60, seed=8))
    assert a.counts == b.counts and a.steps == b.steps
    assert [(v.prop, v.strategy, v.run, v.steps) for v in a.violations] == \
           [(v.prop, v.strategy, v.run, v.steps) for v in b.violations]
    assert [v.steps for v in a.violations] != [v.steps for v in c.violations]


def test_the_cli_writes_traces_that_verify_replay_reproduces(tmp_path):
    out = tmp_path / "t.json"
    code, text, _ = _cli("simulate", "--ticks", "16", "0,3,6,10", "--runs", "20", "--seed", "3", "--out", str(out),
                         "--json")
    assert code == 1
    got = json.loads(text)
    assert (got["runs"], set(got)) == (20, set(got) | {"runs", "steps", "violations"})
    assert {v["property"] for v in got["violations"]} == {"target_invariance", "min_sum", "terminates"}
    assert got["violations"][0]["trace"] == str(out)
    for v in got["violations"]:
        assert set(v) >= {"property", "trace", "strategy"}
        code, text, _ = _cli("replay", "--quiet", v["trace"])
        assert code == 0 and text.startswith(f"reproduces: {v['property']} violated")


def test_fractions_of_a_turn_and_a_clean_start(tmp_path):
    # the regular square: every run ends at once, on the goal
    code, text, _ = _cli("simulate", "0,1/4,1/2,3/4", "--runs", "5", "--out", str(tmp_path / "t.json"))
    assert code == 0 and "no violation found" in text and "goal 5" in text
    assert not (tmp_path / "t.json").exists()


@pytest.mark.parametrize("argv,msg", [
    (("--algorithm", "repaired"), "grid-dependent"),
    (("--delta", "3/2"), "--delta takes one fraction of a turn"),
])
def test_bad_input_is_one_line(argv, msg):
    code, _, err = _cli("simulate", "--ticks", "16", "0,1,2,4", *argv)
    assert code == 2 and msg in err and err.count("\n") == 1


def test_a_stop_before_delta_and_a_move_past_the_target_are_illegal():
    ctx = make_context(RealDecisions(PAPER), [Fraction(x, 16) for x in (0, 1, 2, 4)], Fraction(1, 64))
    s = initial_state(ctx.start)
    c = next(c for cs in ctx.decisions.choices(ctx.start) for c in cs if c is not None)
    i = ctx.start.index(next(x for x, cs in zip(ctx.start, ctx.decisions.choices(ctx.start)) if c in cs))
    s = apply(ctx, s, RealStep("look", i, c[0], c[1]))[0]
    with pytest.raises(ValueError, match="less than delta"):
        apply(ctx, s, RealStep("stop", i))
    with pytest.raises(ValueError, match="not a point on its way"):
        apply(ctx, s, RealStep("move", i, to=(c[0] + c[1] * Fraction(1, 128)) % 1))


def test_solved_points_make_the_configuration_symmetric_or_tie_d_star():
    """From 0,1,3,5 (16 ticks) the robot at 0 moves to 13 counter-clockwise; at 15 the configuration
    {1, 3, 5, 15} mirrors about the axis through 2 and 10.  Every solved point is checked afresh."""
    ctx = make_context(RealDecisions(PAPER), [Fraction(x, 16) for x in (0, 1, 3, 5)], Fraction(1, 64))
    assert ctx.decisions.choices(ctx.start)[0][0][:2] == (Fraction(13, 16), -1)
    s = apply(ctx, initial_state(ctx.start), RealStep("look", 0, Fraction(13, 16), -1))[0]
    pts = solved(ctx, s, 0)
    assert Fraction(1, 16) in pts
    for p in pts:
        assert 0 < p <= Fraction(3, 16)
        pos = sorted([Fraction(1, 16), Fraction(3, 16), Fraction(5, 16), (-p) % 1])
        costs = real_anchored_costs(pos)
        assert is_symmetric(pos) or sorted(costs)[0] == sorted(costs)[1]


def test_recheck_an_explorer_witness_on_the_real_circle():
    """The explorer's min_sum witness of 0,2,4,8 on 32 ticks is an execution of the real circle."""
    e = explore_start(32, (0, 2, 4, 8), ExploreSettings(PAPER))
    for prop in ("min_sum", "target_invariance", "terminates"):
        tr = e.trace(prop)
        got = recheck_witness(tr)
        assert (got.prop, got.verdict, got.text) == (prop, Verdict.REFUTED, tr["violation"]["text"])
    tr = e.trace("min_sum")
    tr["violation"] = dict(tr["violation"], d_star_after=99)
    with pytest.raises(RecheckError, match="real circle shows"):
        recheck_witness(tr)
    tr = e.trace("min_sum")
    tr["steps"], tr["states"], tr["d_star"] = tr["steps"][:-1], tr["states"][:-1], tr["d_star"][:-1]
    with pytest.raises(RecheckError, match="does not violate min_sum"):
        recheck_witness(tr)


def test_recheck_a_collision_witness():
    e = explore_start(16, (0, 1, 2, 4), ExploreSettings(get_algorithm("bug-no-free-path")))
    tr = e.trace("collision_free")
    assert recheck_witness(tr).text == tr["violation"]["text"]


def test_recheck_refuses_what_has_no_real_decision():
    e = explore_start(16, (0, 1, 2, 4), ExploreSettings(PAPER))
    tr = e.trace("terminates")
    with pytest.raises(InputError, match="grid-dependent"):
        recheck_witness(dict(tr, algorithm="repaired", options={}))


def test_a_start_that_names_two_polygons_is_one_violation_before_any_run():
    alg = get_algorithm("bug-orientation-tie")
    rep = simulate(alg, (0, 1, 2, 4), 16, SimSettings(runs=2, seed=0))
    v = next(v for v in rep.violations if v.strategy == "start")
    assert v.prop == "target_invariance" and [s.action for s in v.steps] == ["look", "look"]
    tr = trace_of(alg, rep.ctx, v)
    assert tr["polygon"] is None and tr["violation"]["text"].startswith("at the start the robots' Looks name 2")
    replay(tr)
    assert recheck_witness(tr).verdict == Verdict.REFUTED


@pytest.mark.parametrize("name", ["bug-longer-arc", "bug-no-free-path"])
def test_planted_collisions_are_found_and_replay(name):
    alg = get_algorithm(name)
    rep = simulate(alg, (0, 1, 2, 4), 16, SimSettings(runs=40, seed=0))
    assert rep.ends["collision"] == rep.counts["collision_free"] > 0
    v = next(v for v in rep.violations if v.prop == "collision_free")
    tr = trace_of(alg, rep.ctx, v)
    assert replay(tr)[-1].get("collision")
    assert recheck_witness(tr).text == tr["violation"]["text"]
