"""Replay checks every field of a trace, and lassos carry their null Looks (issue 28, items 7 and 8)."""

import copy
import io
import json

import pytest

from model.algorithms.registry import get_algorithm
from model.algorithms.table import tabulate
from model.errors import InputError
from scheduler_explorer.domain import violations as V
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.domain.oracle import DomainSpec, NaiveOracle
from scheduler_explorer.domain.semantics import Semantics, Step, apply_step, initial_state
from scheduler_explorer.codecs.trace import ReplayError, replay, state_dicts, trace_schema
from verify.cli import main

PROCEED = {"unsolvable": "proceed", "i5": "proceed"}


@pytest.fixture(scope="module")
def issue_traces():
    """The traces of the issue's command: explore --ticks 16 0,1,2,3 --option unsolvable=proceed --option i5=proceed."""
    e = explore_start(16, (0, 1, 2, 3), ExploreSettings(get_algorithm("paper", PROCEED)))
    return {p: e.trace(p) for p in ("min_sum", "terminates", "target_invariance")}


@pytest.fixture(scope="module")
def ssync_lasso():
    e = explore_start(16, (0, 1, 2, 3), ExploreSettings(get_algorithm("paper", PROCEED), scheduler="ssync"))
    return e.trace("terminates")


def _cycle(t):
    return t["steps"][t["loop_start"]:]


# --- item 8: every field is recomputed and compared, or refused -------------------------------------


def test_the_docstring_lists_every_field_of_the_schema():
    doc = replay.__doc__
    fields = set(trace_schema()["properties"])
    assert fields == {"format", "domain", "ticks", "n", "scheduler", "rigid", "delta", "algorithm", "options", "table",
                      "property", "initial", "steps", "states", "loop_start", "polygon", "d_star", "violation"}
    assert {f for f in fields if f"``{f}``" not in doc} == set()


def test_the_issue_polygon_edit_does_not_reproduce(issue_traces):
    t = copy.deepcopy(issue_traces["min_sum"])
    replay(t)
    assert t["polygon"] is None  # the start's Looks name two polygons
    t["polygon"] = [1, 5, 9, 13]
    with pytest.raises(ReplayError, match=r"the trace's polygon is \[1, 5, 9, 13\], but .* name 2 polygons"):
        replay(t)


@pytest.fixture(scope="module")
def paper_trace():
    """The README's example: the paper's algorithm fixes one polygon at 0,1,3,5 and deadlocks."""
    return explore_start(16, (0, 1, 3, 5), ExploreSettings(get_algorithm("paper"))).trace("terminates")


def test_a_fixed_polygon_is_recomputed(paper_trace):
    t = paper_trace
    assert t["polygon"] is not None
    replay(t)
    for edit in (None, [(x + 1) % 16 for x in t["polygon"]]):
        bad = dict(t, polygon=edit)
        with pytest.raises(ReplayError, match="the trace's polygon is"):
            replay(bad)


@pytest.mark.parametrize("edit, error, words", [
    (lambda t: t.update(extra=1), InputError, "'extra' was unexpected"),
    (lambda t: t["states"][1][0].update(moved=1), InputError, "'moved' was unexpected"),
    (lambda t: t["violation"].update(zzz=1), InputError, r"violation\.zzz: not a number of a min_sum violation"),
    (lambda t: t["violation"].update(text="something else"), ReplayError, "the trace's violation says"),
    (lambda t: t.update(loop_start=2), InputError, "only a terminates trace ends in a cycle"),
    (lambda t: t.update(n=5), InputError, "initial has 4 position"),
    (lambda t: t["options"].update(nope="x"), InputError, "unknown option 'nope'"),
    (lambda t: t.update(algorithm="table:x.json"), InputError, "must carry 'table'"),
    (lambda t: t.update(table=tabulate(get_algorithm("paper").decide_circle, 4, 16).to_json()), InputError,
     "must carry 'table'"),
    (lambda t: t.update(d_star=[x if k != 2 else 99 for k, x in enumerate(t["d_star"])]), ReplayError, r"d_star\[2\]"),
])
def test_an_edited_field_is_refused(issue_traces, edit, error, words):
    t = copy.deepcopy(issue_traces["min_sum"])
    edit(t)
    with pytest.raises(error, match=words):
        replay(t)


def test_a_note_is_kept_and_any_number_is_checked(issue_traces):
    t = copy.deepcopy(issue_traces["min_sum"])
    t["violation"]["found_by"] = "spin"
    replay(t)


def test_view_warns_when_the_trace_does_not_replay(issue_traces, tmp_path):
    good, bad = tmp_path / "good.json", tmp_path / "bad.json"
    good.write_text(json.dumps(issue_traces["min_sum"]))
    bad.write_text(json.dumps(dict(issue_traces["min_sum"], polygon=[1, 5, 9, 13])))
    for path, warned in ((good, False), (bad, True)):
        out, err = io.StringIO(), io.StringIO()
        assert main(["view", str(path)], out, err) == 0
        assert ("warning: the trace does not replay" in err.getvalue()) == warned, err.getvalue()
        assert path.with_suffix(".html").exists()


# --- item 7: the null Looks of a fair cycle are steps -----------------------------------------------


@pytest.mark.parametrize("which", ["async", "ssync"])
def test_every_robot_has_a_step_in_the_cycle(issue_traces, ssync_lasso, which):
    t = issue_traces["terminates"] if which == "async" else ssync_lasso
    assert t["loop_start"] is not None
    cycle = _cycle(t)
    assert {st["robot"] for st in cycle} == set(range(t["n"]))
    nulls = [st for st in cycle if st["action"] == "look" and st["target"] is None]
    assert nulls and {st["robot"] for st in nulls}.isdisjoint(st["robot"] for st in cycle if st not in nulls)
    replay(t)
    assert f"a fair cycle of {len(cycle)} steps" in t["violation"]["text"]
    distinct = {json.dumps(s) for s in t["states"][t["loop_start"]:]}
    assert f"through {len(distinct)} distinct states" in t["violation"]["text"]
    assert t["violation"]["cycle_distinct_states"] == len(distinct)
    bad = copy.deepcopy(t)
    bad["violation"]["cycle_distinct_states"] += 1
    with pytest.raises(ReplayError, match="the trace's violation says"):
        replay(bad)


def test_a_null_look_is_checked_like_any_look(paper_trace):
    """A null Look where the algorithm moves the robot in both frames does not reproduce."""
    t = copy.deepcopy(paper_trace)
    oracle = NaiveOracle(get_algorithm("paper"), DomainSpec("circle", 16))

    def moved_in_both_frames(k, robot):
        pos = [r["pos"] for r in t["states"][k]]
        return None not in oracle.choices(tuple(sorted(pos)))[sorted(pos).index(pos[robot])]

    k, st = next((k, st) for k, st in enumerate(t["steps"]) if st["action"] == "look"
                 and st["target"] is not None and moved_in_both_frames(k, st["robot"]))
    t["steps"].insert(k, {"action": "look", "robot": st["robot"], "target": None, "direction": 1})
    t["states"].insert(k + 1, copy.deepcopy(t["states"][k]))
    t["d_star"].insert(k + 1, t["d_star"][k])
    with pytest.raises(ReplayError, match=f"step {k}: robot {st['robot']} looks and does nothing, but the algorithm moves it"):
        replay(t)


def test_a_trace_without_its_null_looks_still_replays(issue_traces):
    """Traces written before the null Looks were written out: replay still counts a possible null Look."""
    t = copy.deepcopy(issue_traces["terminates"])
    loop = t["loop_start"]
    keep = [k for k, st in enumerate(t["steps"]) if k < loop or st["action"] != "look" or st["target"] is not None]
    old = dict(t, steps=[t["steps"][k] for k in keep], states=[t["states"][0]] + [t["states"][k + 1] for k in keep],
               d_star=[t["d_star"][0]] + [t["d_star"][k + 1] for k in keep])
    n = len(old["steps"]) - loop
    # as the explorer stated it then: its component's states, which the trace does not show (here 7)
    old["violation"] = V.fair_cycle([0], n, 7).detail
    assert old["violation"]["cycle_states"] == 7 and f"of {n} steps through 7 states" in old["violation"]["text"]
    replay(old)
    wrong = dict(old, violation=V.fair_cycle([0], n + 1, 7).detail)  # the steps are still recounted
    with pytest.raises(ReplayError, match="the trace's violation says"):
        replay(wrong)


def test_an_ssync_robot_looks_once_per_round(ssync_lasso):
    t = copy.deepcopy(ssync_lasso)
    k = next(k for k, st in enumerate(t["steps"]) if st["action"] == "look" and st["target"] is None)
    t["steps"].insert(k + 1, dict(t["steps"][k]))
    t["states"].insert(k + 1, copy.deepcopy(t["states"][k]))
    t["d_star"].insert(k + 1, t["d_star"][k])
    with pytest.raises(ReplayError, match="looks twice in one round"):
        replay(t)


def test_an_fsync_round_moves_every_robot_the_algorithm_moves():
    e = explore_start(16, (0, 1, 4, 5), ExploreSettings(get_algorithm("paper", PROCEED), scheduler="fsync"))
    t = e.trace("terminates")
    replay(t)
    end = next(k for k, st in enumerate(t["steps"]) if k > 0 and st["action"] == "look" and t["steps"][k - 1]["action"] != "look")
    first = t["steps"][:end]  # the first round
    movers = sorted({st["robot"] for st in first if st["action"] == "look" and st["target"] is not None})
    assert len(movers) >= 2
    # The first round without its last mover, the states recomputed: every step is legal, the round is not FSYNC.
    sem = Semantics(DomainSpec("circle", 16), "fsync", False, 1)
    steps = [st for st in first if st["robot"] != movers[-1]]
    states = [initial_state(tuple(t["initial"]))]
    for st in steps:
        states.append(apply_step(sem, states[-1], Step(st["action"], st["robot"], st.get("target"), st.get("direction"),
                                                       st.get("to"))))
    bad = dict(t, steps=steps, states=[state_dicts(x) for x in states], d_star=t["d_star"][:1] * len(states), loop_start=None)
    with pytest.raises(ReplayError, match=rf"an FSYNC round ends, but robots \[{movers[-1]}\] that the algorithm moves did not move"):
        replay(bad)
