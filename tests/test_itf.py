"""ITF output (verify/itf.py): ``verify explore --itf`` and ``verify replay --itf``, read back by itf-py.

The reader here is the ecosystem's (itf-py), not ours: each ITF file is parsed with it, turned back
into the trace's states, steps and D* by the mapping of verify/itf.py's docstring, and compared
with the trace JSON written beside it; the trace rebuilt from the ITF file alone must replay.
"""

from __future__ import annotations

import copy
import io
import json
from pathlib import Path

import itf_py  # the test extra's reader; a missing one fails here rather than skipping the file
import pytest

from scheduler_explorer.codecs.trace import replay
from verify.cli import main
from verify.itf import itf_trace

# Starts chosen for what their traces hold: the paper's algorithm on its README example (three
# properties, incl. a deadlock), a collision (D* undefined in the last state), a fair cycle (a lasso,
# ITF's loop) and a synchronous round.
CASES = {
    "paper": ["--ticks", "16", "0,1,3,5"],
    "collision": ["--ticks", "20", "0,1,2,3,4", "--algorithm", "bug-no-free-path"],
    "lasso": ["--ticks", "16", "0,1,2,3", "--option", "unsolvable=proceed"],
    "ssync": ["--ticks", "16", "0,1,3,5", "--algorithm", "bug-no-free-path", "--scheduler", "ssync"],
}


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(a) for a in argv], out, err)
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def pairs(tmp_path_factory):
    """(trace JSON path, ITF path, parsed JSON result) of every counterexample of every case."""
    root = tmp_path_factory.mktemp("itf")
    out = []
    for name, argv in CASES.items():
        rc, stdout, err = run("explore", *argv, "--out", root / name / "traces", "--itf", root / name / "itf", "--json")
        assert rc == 1 and err == "", (name, rc, err)
        for prop, info in json.loads(stdout)["properties"].items():
            if info["trace"] is not None:
                assert info["itf"] is not None, (name, prop)
                out.append((name, Path(info["trace"]), Path(info["itf"])))
    return out


def states_from_itf(t) -> list[list[dict]]:
    return [[{"pos": p, "target": s.values["target"].get(i)} for i, p in enumerate(s.values["pos"])] for s in t.states]


def steps_from_itf(t) -> list[dict]:
    steps = []
    for s in t.states[1:]:
        v = s.values["step"]
        tag, fields = type(v).__name__, v._asdict()
        if tag == "null_look":
            steps.append({"action": "look", "target": None, **fields})
        else:
            steps.append({"action": tag, **fields})
    return steps


def trace_from_itf(t) -> dict:
    """The whole trace again, from the ITF file alone: its per-state variables and #meta's copy of the rest."""
    d_star = [v[0] if v else None for v in (s.values["d_star"] for s in t.states)]
    return {**t.meta["trace"], "states": states_from_itf(t), "steps": steps_from_itf(t), "d_star": d_star}


def parse(path: Path):
    return itf_py.trace_from_json(json.loads(path.read_text(encoding="utf-8")))


def test_every_case_gives_counterexamples_of_every_kind(pairs):
    """The cases below cover what the mapping has to carry; without this the round trip could pass vacuously."""
    assert {name for name, _, _ in pairs} == set(CASES)
    traces = [json.loads(p.read_text()) for _, p, _ in pairs]
    assert any(t["loop_start"] is not None for t in traces)
    assert any(None in t["d_star"] for t in traces)
    assert any(t["scheduler"] == "ssync" for t in traces)
    assert any(r["target"] is not None for t in traces for s in t["states"] for r in s)
    assert {st["action"] for t in traces for st in t["steps"]} == {"look", "move", "stop"}


def test_a_null_look_goes_through_itf_py(pairs):
    """No case above has a Look that decides not to move (fair cycles of some tables do): its mapping alone."""
    _, trace_path, _ = pairs[0]
    trace = json.loads(trace_path.read_text())
    look = next(k for k, st in enumerate(trace["steps"]) if st["action"] == "look")
    trace["steps"][look] = {"action": "look", "robot": trace["steps"][look]["robot"], "target": None, "direction": -1}
    t = itf_py.trace_from_json(json.loads(json.dumps(itf_trace(trace))))
    assert type(t.states[look + 1].values["step"]).__name__ == "null_look"
    assert steps_from_itf(t) == trace["steps"]


def test_itf_py_reads_back_the_trace_states(pairs):
    for name, trace_path, itf_path in pairs:
        trace = json.loads(trace_path.read_text())
        t = parse(itf_path)
        assert t.vars == ["pos", "target", "step", "d_star"]
        assert [s.meta["index"] for s in t.states] == list(range(len(trace["states"])))
        assert all(set(s.values) == set(t.vars) for s in t.states), name
        assert states_from_itf(t) == trace["states"], (name, itf_path.name)
        assert steps_from_itf(t) == trace["steps"], (name, itf_path.name)
        assert t.loop == trace["loop_start"], (name, itf_path.name)
        assert type(t.states[0].values["step"]).__name__ == "start"


def test_the_trace_rebuilt_from_itf_alone_replays(pairs):
    for name, trace_path, itf_path in pairs:
        trace = json.loads(trace_path.read_text())
        rebuilt = trace_from_itf(parse(itf_path))
        assert rebuilt == trace, (name, itf_path.name)
        replay(trace)
        replay(rebuilt)


def test_a_changed_itf_file_no_longer_gives_the_trace(pairs):
    """The comparison above can fail: one robot's tick changed in the ITF file shows."""
    _, trace_path, itf_path = pairs[0]
    trace = json.loads(trace_path.read_text())
    raw = json.loads(itf_path.read_text())
    bad = copy.deepcopy(raw)
    bad["states"][-1]["pos"][0] = {"#bigint": str(int(raw["states"][-1]["pos"][0]["#bigint"]) + 1)}
    assert states_from_itf(itf_py.trace_from_json(bad)) != trace["states"]


def _integers_outside_meta(x, path="") -> list[str]:
    if isinstance(x, bool):
        return []
    if isinstance(x, (int, float)):
        return [path]
    if isinstance(x, list):
        return [p for i, v in enumerate(x) for p in _integers_outside_meta(v, f"{path}/{i}")]
    if isinstance(x, dict):
        return [p for k, v in x.items() if k != "#meta" for p in _integers_outside_meta(v, f"{path}/{k}")]
    return []


def test_integers_in_states_are_bigints_and_meta_says_itf(pairs):
    for _, trace_path, itf_path in pairs:
        raw = json.loads(itf_path.read_text())
        assert _integers_outside_meta(raw["states"]) == [], itf_path.name
        assert raw["#meta"]["format"] == "ITF" and raw["#meta"]["source"] == trace_path.name
        assert ("loop" in raw) == (raw["#meta"]["trace"]["loop_start"] is not None)
        assert itf_path.name.endswith(".itf.json") and itf_path.name.removesuffix(".itf.json") == trace_path.stem


def test_replay_writes_the_same_itf_as_explore(pairs, tmp_path):
    for name, trace_path, itf_path in pairs:
        out = tmp_path / name / itf_path.name
        rc, stdout, err = run("replay", trace_path, "--quiet", "--itf", out)
        assert rc == 0 and err == "", (rc, stdout, err)
        assert json.loads(out.read_text()) == json.loads(itf_path.read_text()), (name, itf_path.name)


def test_replay_writes_no_itf_when_the_trace_does_not_reproduce(pairs, tmp_path):
    _, trace_path, _ = pairs[0]
    trace = json.loads(trace_path.read_text())
    trace["states"][-1][0]["pos"] += 1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(trace))
    rc, stdout, err = run("replay", bad, "--itf", tmp_path / "bad.itf.json")
    assert rc == 1 and "does not reproduce" in stdout and "no ITF written" in stdout
    assert not (tmp_path / "bad.itf.json").exists()


def _one_line_exit_2(rc, out, err, fragment):
    assert rc == 2 and out == "", (rc, out, err)
    assert len(err.splitlines()) == 1 and fragment in err, err


def test_bad_itf_paths_are_refused_before_the_run(tmp_path, monkeypatch, pairs):
    def ran(*a, **k):
        raise AssertionError("the run started before the bad path was reported")

    monkeypatch.setattr("verify.cmd_explore.explore_start", ran)
    monkeypatch.setattr("verify.cmd_replay.replay", ran)
    a_file = tmp_path / "f"
    a_file.write_text("")
    _one_line_exit_2(*run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path / "t", "--itf", a_file),
                     "--itf")
    _one_line_exit_2(*run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path / "t", "--itf", ""), "--itf")
    _one_line_exit_2(*run("replay", pairs[0][1], "--itf", tmp_path), "--itf")
    _one_line_exit_2(*run("replay", pairs[0][1], "--itf", a_file / "x.itf.json"), "--itf")
