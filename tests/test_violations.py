"""Every number a violation states is in the trace's real frame, and replay checks it.

The explorer records violations on reduced states (canonical images); a trace restates them on the
real run.  Starts with a non-trivial symmetry group are the ones where the two frames differ.
"""

import copy

import pytest

from model.algorithms.frame import Decision
from model.algorithms.registry import Algorithm, get_algorithm
from model.algorithms.table import DecisionTable, regular_polygon
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.domain.semantics import positions_of
from scheduler_explorer.sweeps.sweep import starts_for
from scheduler_explorer.codecs.trace import ReplayError, replay


def _stepper(n: int, m: int) -> Algorithm:
    """A table that steps towards the next robot clockwise in one's frame unless adjacent: it never
    stops on its own, so its runs have fair cycles."""
    from itertools import combinations

    entries = tuple(((0,) + rest, Decision(1, 1, regular_polygon(1, n, m), "table"))
                    for rest in combinations(range(1, m), n - 1) if rest[0] > 1)
    return Algorithm("table:stepper", (), DecisionTable(m, n, entries))


def _traces(alg, n, m, scheduler="async", want_symmetric=True):
    """One trace per violated property (deadlocks and cycles apart), from starts with a symmetry when there is one."""
    got = {}
    alg = _stepper(n, m) if alg == "stepper" else get_algorithm(alg)
    for s in starts_for("circle", n, m):
        e = explore_start(m, s, ExploreSettings(alg, scheduler=scheduler))
        for p, v in e.violations.items():
            key = (p, v.cycle is not None)
            if key not in got or (want_symmetric and len(e.group) > 1 and got[key][0] == 1):
                got[key] = (len(e.group), e.trace(p))
    return {key: t for key, (_, t) in got.items()}


CASES = [("paper", 4, 16, "async"), ("bug-no-free-path", 4, 16, "async"), ("bug-longer-arc", 4, 16, "async"),
         ("stepper", 3, 9, "async"), ("paper", 6, 12, "async"), ("bug-no-free-path", 4, 12, "ssync")]


@pytest.fixture(scope="module")
def traces():
    out = {}
    for case in CASES:
        for (p, _), t in _traces(*case[:3], scheduler=case[3]).items():
            out.setdefault(p, []).append(t)
    return out


def _final(t):
    return t["states"][-1]


def test_every_kind_of_violation_is_covered(traces):
    assert set(traces) == set(PROPERTY_NAMES)
    assert any(t["loop_start"] is not None for t in traces["terminates"])  # a fair cycle
    assert any(t["loop_start"] is None for t in traces["terminates"])  # a deadlock


def test_the_numbers_are_the_last_states(traces):
    for t in traces["terminates"]:
        v = t["violation"]
        if t["loop_start"] is None:
            assert v["positions"] == sorted(r["pos"] for r in _final(t))
            assert str(v["positions"]) in v["text"] and v["d_star"] == t["d_star"][-1]
        else:
            assert f"{len(t['steps']) - t['loop_start']} steps" in v["text"]
    for t in traces["collision_free"]:
        a, b = t["violation"]["robots"]
        if t["scheduler"] == "async":
            assert _final(t)[a]["pos"] == _final(t)[b]["pos"] and t["steps"][-1]["robot"] == a
            assert f"at tick {_final(t)[a]['pos']}" in t["violation"]["text"]
    for t in traces["min_sum"]:
        v = t["violation"]
        assert (v["d_star_before"], v["d_star_after"]) == (t["d_star"][-2], t["d_star"][-1]) or t["scheduler"] != "async"
        assert v["robot"] == t["steps"][-1]["robot"]
    for t in traces["reaches_optimum"]:
        v = t["violation"]
        assert v["polygon"] == sorted(r["pos"] for r in _final(t)) and v["d_star"] == t["d_star"][0]
    for t in traces["shortest_paths"]:  # bug-longer-arc: a robot heads the long way round
        v, last = t["violation"], t["steps"][-1]
        assert last["action"] == "move" and v["robot"] == last["robot"] and v["to"] == last["to"]
        assert v["target"] == t["states"][-2][v["robot"]]["target"] and v["distance_after"] >= v["distance_before"]
    for t in traces["target_invariance"]:
        v = t["violation"]
        if t["polygon"] is not None:
            looks = [s for s in t["steps"] if s["action"] == "look" and s["target"] is not None]
            assert v["target"] == looks[-1]["target"] and v["robot"] == looks[-1]["robot"]
            assert v["target"] not in t["polygon"] and v["polygon"] == t["polygon"]


def test_some_trace_differs_from_its_reduced_record():
    """The case of issue 16: a 6-robot start whose canonical deadlock image is not the real one."""
    e = explore_start(24, (0, 1, 2, 3, 4, 14), ExploreSettings(get_algorithm("paper")))
    t = e.trace("terminates")
    assert e.violations["terminates"].detail["positions"] == [1, 2, 6, 7, 14, 18]  # the reduced state
    assert t["violation"]["positions"] == [2, 3, 10, 14, 21, 22] == sorted(positions_of([(r["pos"],) for r in _final(t)]))
    replay(t)


@pytest.mark.parametrize("prop, key", [("terminates", "positions"), ("collision_free", "robots"),
                                       ("min_sum", "d_star_after"), ("target_invariance", "target"),
                                       ("reaches_optimum", "cost"), ("shortest_paths", "distance_after")])
def test_replay_refuses_a_wrong_number(traces, prop, key):
    t = next(t for t in traces[prop] if key in t["violation"])
    replay(t)
    bad = copy.deepcopy(t)
    v = bad["violation"]
    v[key] = [x + 1 for x in v[key]] if isinstance(v[key], list) else v[key] + 1
    with pytest.raises(ReplayError, match="the trace's violation says"):
        replay(bad)


@pytest.mark.parametrize("where", ["start", "d_star", "collision state"])
def test_replay_refuses_a_wrong_recorded_state(traces, where):
    t = copy.deepcopy(next(t for t in traces["collision_free"] if t["scheduler"] == "async"))
    replay(t)
    if where == "start":
        t["states"][0][0]["pos"] += 1
    elif where == "d_star":
        t["d_star"][1] += 1
    else:
        t["states"][-1][0]["target"] = 99
    with pytest.raises(ReplayError):
        replay(t)
