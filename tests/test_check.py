"""``verify check``: the ledger against the pinned expectations, a golden ledger, exit codes, bad input, progress.

Set MINSUM_UPDATE_GOLDEN=1 to rewrite tests/golden/check_n3.txt instead of comparing with it.
"""

from __future__ import annotations

import io
import json
import os
import re
import shlex
from pathlib import Path

import pytest

from verify import cmd_check
from verify.cli import main

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = Path(__file__).parent / "golden" / "check_n3.txt"


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main(list(argv), out, err)
    return rc, out.getvalue(), err.getvalue()


def expected(n):
    return json.loads((ROOT / "verify" / "expectations" / f"n{n}.json").read_text())["claims"]


@pytest.fixture(scope="module")
def n3(tmp_path_factory):
    d = tmp_path_factory.mktemp("n3")
    return (d, *run("check", "--n", "3", "--out", str(d), "--quiet"))


def test_n3_every_claim_holds_as_pinned(n3):
    d, rc, out, err = n3
    assert rc == 0 and err == ""
    report = json.loads((d / "report.json").read_text())
    assert {c["id"]: c["verdict"] for c in report["claims"]} == expected(3)
    assert (d / "report.md").exists() and (d / "run.txt").exists()


def test_n3_ledger_is_the_golden_one(n3):
    _, _, out, _ = n3
    text = "\n".join(line for line in out.splitlines() if not line.startswith("report: ")) + "\n"
    if os.environ.get("MINSUM_UPDATE_GOLDEN") == "1":
        GOLDEN.write_text(text)
    assert GOLDEN.exists(), f"{GOLDEN} is missing: run with MINSUM_UPDATE_GOLDEN=1 to create it"
    assert text == GOLDEN.read_text(), "the ledger changed; if that is intended, rerun with MINSUM_UPDATE_GOLDEN=1"


def test_n4_matches_its_expectations_and_every_counterexample_replays(tmp_path, monkeypatch):
    exp = ROOT / "verify" / "expectations" / "n4.json"
    monkeypatch.chdir(tmp_path)  # the replay commands of report.md work from here, where check runs
    rc, out, err = run("check", "--n", "4", "--out", "runs/n4", "--quiet", "--expect", str(exp))
    assert rc == 0, err
    traces = sorted((tmp_path / "runs" / "n4" / "counterexamples").glob("*.json"))
    assert len(traces) == 45  # one per (start, property) violated: 37 failing starts (issue 28, item 4)
    for t in traces:
        rc, rout, rerr = run("replay", str(t))
        assert rc == 0, (t.name, rerr)
        assert "reproduces:" in rout
    commands = re.findall(r"`verify (replay [^`]+)`", (tmp_path / "runs" / "n4" / "report.md").read_text())
    assert commands and all(c.startswith("replay runs/n4/counterexamples/") for c in commands), commands
    for c in commands:
        rc, rout, rerr = run(*shlex.split(c))
        assert rc == 0 and "reproduces:" in rout, (c, rerr)


def test_a_differing_expectation_exits_1_and_names_the_claim(tmp_path):
    # Without Z3 these rest on the exploration alone, which checks less than they claim (target_invariance,
    # proofs.registry's ``narrower``): its "holds" does not count, so they are UNKNOWN.
    exploration_only = {cid: "UNKNOWN" for cid in ("l-3", "lem:n-robots", "l-8", "lem:rot-invariance")}
    want = dict(expected(3), **exploration_only, **{"r-2": "REFUTED"})
    f = tmp_path / "want.json"
    f.write_text(json.dumps({"claims": want}))
    rc, _, err = run("check", "--n", "3", "--no-proofs", "--out", str(tmp_path / "r"), "--quiet", "--expect", str(f))
    assert rc == 1
    assert err.strip() == "expectation differs: r-2: expected REFUTED, got HOLDS"


@pytest.mark.parametrize("argv, message", [
    (["--n", "1"], "argument --n: must be at least 2, got 1"),
    (["--n", "3", "--ticks", "13"], "n = 3 does not divide the tick count 13"),
    (["--n", "3", "--segment-length", "7"], "the segment length 7 is not a multiple of 2n = 6"),
    (["--n", "3", "--jobs", "0"], "--jobs"),
])
def test_bad_input_exits_2_with_one_line(argv, message, tmp_path):
    rc, out, err = run("check", *argv, "--out", str(tmp_path), "--quiet")
    assert rc == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err and "Traceback" not in err


def test_progress_rates_count_from_the_start_of_each_sweep(monkeypatch):
    clock = iter([100.0, 102.0, 104.0])
    monkeypatch.setattr(cmd_check.time, "perf_counter", lambda: next(clock))

    class R:
        def __init__(self, states):
            self.states = states

    err = io.StringIO()
    p = cmd_check.Progress(err, True)  # t0 = 100
    p("circle", 1, 1, R(20))  # 2 s after the start: 10 states/s
    p("segment", 1, 1, R(6))  # 2 s after the circle ended: 3 states/s
    lines = err.getvalue().splitlines()
    assert "20 states, 10 states/s" in lines[0] and "6 states, 3 states/s" in lines[1]


# --- several algorithms side by side ----------------------------------------------------------------


def test_paper_and_repaired_side_by_side_at_n4(tmp_path):
    rc, out, err = run("check", "--n", "4", "--no-proofs", "--algorithm", "paper,repaired", "--out", str(tmp_path), "--quiet")
    assert rc == 1 and err == ""
    lines = out.splitlines()
    assert lines[0].endswith("; algorithms paper, repaired")
    obs02 = next(line for line in lines if line.startswith("obs-02 "))
    assert obs02.split()[1:4] == ["REFUTED", "(13)", "HOLDS"]
    table = {line.split()[0]: line.split()[1:] for line in lines[lines.index(next(x for x in lines if x.startswith("class  "))) + 1:]
             if line.split() and line.split()[0] in ("I1''", "I2", "I3", "I5", "I6", "all")}
    # starts, solvable, on ticks, paper, repaired
    assert table == {"I1''": ["44", "44", "44", "31", "44"], "I2": ["3", "3", "3", "3", "3"],
                     "I3": ["21", "21", "9", "0", "9"], "I5": ["1", "1", "1", "1", "1"], "I6": ["3", "3", "1", "0", "0"],
                     "all": ["72", "72", "58", "35", "57"]}
    assert "14 start(s) with no invariant optimal polygon on ticks" in out and "paper 0, repaired 0" in out
    md = (tmp_path / "report.md").read_text()
    assert "## Starts solved, per class (paper vs repaired)" in md and "[repaired](repaired/report.md)" in md
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["algorithms"] == ["paper", "repaired"]
    assert [0, 1, 5, 6] in report["differences"]["repaired not paper"] and [0, 1, 3, 4] in report["differences"]["repaired not paper"]
    assert report["differences"]["paper not repaired"] == []
    for name in ("paper", "repaired"):  # each algorithm's own full report
        assert json.loads((tmp_path / name / "report.json").read_text())["algorithm"] == name


def test_one_algorithm_keeps_its_ledger_when_named_alone(tmp_path):
    # without Z3 a few rows are UNKNOWN (exit 1); the ledger is the one-algorithm ledger, with no options
    rc, out, _ = run("check", "--n", "3", "--no-proofs", "--algorithm", "repaired", "--out", str(tmp_path), "--quiet")
    assert rc == 1 and "; algorithm repaired\noptions: \n" in out and "algorithms" not in out


@pytest.mark.parametrize("extra, message", [
    (["--expect", "x.json"], "--expect takes the ledger of one algorithm"),
    (["--junit", "x.xml"], "--junit takes the ledger of one algorithm"),
    (["--option", "unsolvable=proceed"], "the repaired algorithm has no interpretation options"),
])
def test_side_by_side_refuses_what_belongs_to_one_algorithm(extra, message, tmp_path):
    rc, out, err = run("check", "--n", "3", "--algorithm", "paper,repaired", *extra, "--out", str(tmp_path), "--quiet")
    assert rc == 2 and out == "" and message in err


@pytest.mark.parametrize("n", [3, pytest.param(4, marks=pytest.mark.slow)])  # n = 3..6 run in CI as well
def test_the_repaired_algorithm_matches_its_pinned_verdicts(n, tmp_path):
    exp = ROOT / "verify" / "expectations" / f"repaired-n{n}.json"
    rc, _, err = run("check", "--n", str(n), "--algorithm", "repaired", "--out", str(tmp_path), "--quiet", "--expect", str(exp))
    assert rc == 0, err
