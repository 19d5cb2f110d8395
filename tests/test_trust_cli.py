"""Issue 28 ("Trust, round 2"): what the commands print and write can be taken at its word.

One verdict vocabulary, one exact form of a rational, no "solvable" that is not solvability,
output paths refused before the work, no silently ignored argument, ``--properties``, one
folder per explore run.  Each test names the item it pins.
"""

from __future__ import annotations

import io
import json
import os
from fractions import Fraction
from pathlib import Path

import pytest

from model.verdicts import Verdict
from verify import cmd_check, cmd_explore, cmd_synthesize
from verify.cli import main
from verify.jsonout import dumps, exact, rational


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(a) for a in argv], out, err)
    return rc, out.getvalue(), err.getvalue()


def refused(rc, out, err, *fragments):
    assert rc == 2 and out == "", (rc, out, err)
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for f in fragments:
        assert f in lines[0], (f, lines[0])
    return lines[0]


def no_floats(obj):
    if isinstance(obj, dict):
        return all(no_floats(v) for v in obj.values())
    if isinstance(obj, list):
        return all(no_floats(v) for v in obj)
    return not isinstance(obj, float)


# --- item 1: the premise is not solvability ----------------------------------------------------


def test_classify_names_the_premise_and_leaves_solvability_to_synthesis():
    rc, out, _ = run("classify", "--ticks", "16", "0,1,8,9", "--json")  # I6: UNSOLVABLE by synthesis
    d = json.loads(out)
    assert rc == 0 and "solvable" not in d and d["has_invariant_optimal_polygon"] is True
    rc, out, _ = run("classify", "--ticks", "16", "0,1,8,9")
    assert "solvable" not in out.replace("solvability", "")
    assert "invariant optimal polygon (the paper's premise, not solvability): yes" in out
    assert "solvability: not decided here; verify synthesize --n 4 --ticks 16 --starts 0,1,8,9" in out


def test_report_class_table_has_the_premise_and_no_solvable(tmp_path):
    rc, _, err = run("check", "--n", "3", "--no-proofs", "--quiet", "--out", tmp_path)
    assert rc == 1, err
    report = json.loads((tmp_path / "report.json").read_text())
    classes = report["classes"]
    assert classes and all(set(row) == {"starts", "invariant_optimal_polygon"} for row in classes.values()), classes
    assert sum(r["starts"] for r in classes.values()) == 12
    # no synthesis ran, so no solvability is shown; every verdict is a word of the one vocabulary
    words = {v for s in report["starts"] for v in s["verdicts"].values()}
    assert words <= {v.word for v in Verdict} and "HOLDS" in words


def _solvability_rows(tmp_path, n):
    rc, _, err = run("check", "--n", n, "--no-proofs", "--solvability", "--quiet", "--out", tmp_path)
    assert rc in (0, 1) and "Traceback" not in err, err
    classes = json.loads((tmp_path / "report.json").read_text())["classes"]
    for row in classes.values():  # the grid of each decision is stated, and every start is counted on each
        assert [g["ticks"] for g in row["solvability"]] == [4 * n, 8 * n]
        assert all(g["SOLVABLE"] + g["UNSOLVABLE"] + g["UNKNOWN"] == row["starts"] for g in row["solvability"])
    return classes


def test_report_shows_solvability_only_where_synthesis_decided_it(tmp_path):
    classes = _solvability_rows(tmp_path, 3)
    assert classes["I2"]["solvability"][0] == {"ticks": 12, "SOLVABLE": 4, "UNSOLVABLE": 0, "UNKNOWN": 0}


# --- item 2: one exact form of a rational ------------------------------------------------------


def test_one_json_form_of_a_rational():
    assert [rational(x) for x in (Fraction(4), Fraction(5, 2), Fraction(-7, 3), 3)] == [4, "5/2", "-7/3", 3]
    assert exact({"p": [Fraction(29, 2), (Fraction(1, 3),)], "v": Verdict.REFUTED}) == {"p": ["29/2", ["1/3"]],
                                                                                          "v": "REFUTED"}
    assert json.loads(dumps([Fraction(15, 2)])) == ["15/2"]


def test_classify_json_half_ticks_are_strings_and_the_polygon_list_says_anchored():
    rc, out, _ = run("classify", "--ticks", "16", "0,1,8,9", "--json")
    d = json.loads(out)
    assert no_floats(d) and d["invariant_optimal_polygons"] == [["5/2", "13/2", "21/2", "29/2"]]
    # the anchored polygons go through an extremal robot; the invariant one of 0,2,12,22 @ 32 lies between them
    rc, out, _ = run("classify", "--ticks", "32", "0,2,12,22", "--json")
    d = json.loads(out)
    assert "optimal_polygons" not in d
    assert d["anchored_optimal_polygons"] == [[4, 12, 20, 28], [6, 14, 22, 30]]
    assert d["invariant_optimal_polygons"] == [[5, 13, 21, 29]]
    rc, out, _ = run("classify", "--ticks", "32", "0,2,12,22")
    assert "anchored optimal polygons (through an extremal robot): [[4, 12, 20, 28], [6, 14, 22, 30]]" in out
    rc, out, _ = run("classify", "--ticks", "16", "0,1,8,9")
    assert "[[5/2, 13/2, 21/2, 29/2]]" in out


# --- item 3: one verdict vocabulary -------------------------------------------------------------


def test_explore_text_json_and_html_use_the_ledger_words(tmp_path):
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path)
    assert rc == 1
    lines = {ln.split()[0]: ln.split()[1] for ln in out.splitlines() if ln.startswith("  ") and ":" not in ln.split()[0]}
    assert lines["terminates"] == "REFUTED" and lines["min_sum"] == "HOLDS", out
    assert "holds" not in out.split("real circle")[0] and "violated" not in out
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--json")
    d = json.loads(out)
    assert {p: v["verdict"] for p, v in d["properties"].items()} == {
        "collision_free": "HOLDS", "min_sum": "HOLDS", "target_invariance": "HOLDS", "terminates": "REFUTED",
        "reaches_optimum": "HOLDS", "shortest_paths": "HOLDS"}
    page = Path(d["report"]).read_text()
    assert ">REFUTED<" in page and ">HOLDS<" in page


def test_prove_help_states_exit_codes_and_uses_the_ledger_words(capsys):
    def help_text(cmd):
        capsys.readouterr()
        assert run(cmd, "--help")[0] == 0
        return " ".join(capsys.readouterr().out.split())  # argparse prints help on sys.stdout
    text = help_text("prove")
    assert "exit codes: 0 every claim HOLDS; 1 some claim is REFUTED or UNKNOWN" in text and "PROVED" not in text
    for cmd in ("explore", "classify"):
        assert "exit codes: 0" in help_text(cmd), cmd


# --- item 10: output paths before the work ------------------------------------------------------


def _forbid(monkeypatch, module, name):
    def boom(*a, **k):
        raise AssertionError(f"{name} ran before the output path was checked")
    monkeypatch.setattr(module, name, boom)


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs a /proc that refuses new files")
def test_unwritable_out_is_refused_before_the_work(monkeypatch):
    # os.access says yes for root, and /proc refuses whatever its mode bits say: the probe really writes
    _forbid(monkeypatch, cmd_check, "run_check")
    refused(*run("check", "--n", "3", "--no-proofs", "--out", "/proc/nope"), "--out /proc/nope", "cannot write")
    _forbid(monkeypatch, cmd_explore, "explore_ladder")
    refused(*run("explore", "--ticks", "16", "0,1,5,6", "--out", "/proc/nope"), "--out /proc/nope")
    refused(*run("explore", "--ticks", "16", "0,1,5,6", "--graph", "/proc/x.graphml"), "--graph /proc/x.graphml")
    _forbid(monkeypatch, cmd_synthesize, "decide")
    refused(*run("synthesize", "--n", "3", "--out", "/proc/x"), "--out /proc/x")


def test_graph_is_confirmed(tmp_path):
    g = tmp_path / "new" / "dir" / "x.graphml"
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--graph", g)
    assert rc == 1 and g.exists()
    assert f"graph: {g} (1 states, 0 transitions)" in out
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--graph", g, "--json")
    assert json.loads(out)["graph"] == str(g)


# --- item 18: no ignored argument, no misleading message ----------------------------------------


def test_arguments_that_would_be_ignored_are_refused(tmp_path):
    refused(*run("check", "--n", "3", "--scheduler-address", "tcp://127.0.0.1:1", "--no-proofs", "--out", tmp_path),
            "--scheduler-address", "--backend dask")
    cert = tmp_path / "c.json"
    cert.write_text("{}")
    refused(*run("synthesize", "--recheck", cert, "--n", "5"), "--n", "--recheck", "ignored")
    refused(*run("synthesize", "--recheck", cert, "--timeout", "3", "--classes", "I3"), "--classes, --timeout")
    refused(*run("explore", "--ticks", "16", "0,1,5,6", "--delta", "100", "--out", tmp_path), "--delta 100", "16 ticks")
    refused(*run("check", "--n", "4", "--delta", "16", "--no-proofs", "--out", tmp_path), "--delta 16")


def test_prove_names_the_command_that_decides_a_ledger_claim():
    pytest.importorskip("z3")
    line = refused(*run("prove", "--n", "3", "--claim", "l-1"), "'l-1' has no Z3 query", "verify check decides it")
    assert "unknown claim" not in line
    refused(*run("prove", "--n", "3", "--claim", "no-such"), "unknown claim 'no-such'")


# --- item 5: --properties -----------------------------------------------------------------------


def test_explore_properties_decide_the_exit_code_and_the_traces(tmp_path):
    # 0,1,5,6 @ 16 with the paper's algorithm: only terminates is refuted
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--json",
                     "--properties", "min_sum,collision_free")
    d = json.loads(out)
    assert rc == 0 and list(d["properties"]) == ["collision_free", "min_sum"]
    assert not list(Path(d["report"]).parent.glob("*.json"))
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--properties", "terminates")
    assert rc == 1 and "terminates" in out and "min_sum" not in out
    refused(*run("explore", "--ticks", "16", "0,1,5,6", "--properties", "min_sum,nope"), "unknown property 'nope'")


# --- item 6: one folder per explore run ---------------------------------------------------------


def test_two_runs_into_one_out_do_not_mix(tmp_path):
    runs = {}
    for sched in ("async", "ssync"):
        rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--json", "--scheduler", sched,
                         "--option", "unsolvable=proceed")
        runs[sched] = json.loads(out)
    dirs = {s: Path(d["report"]).parent for s, d in runs.items()}
    assert dirs["async"] != dirs["ssync"] and all(p.parent == tmp_path for p in dirs.values())
    assert "async" in dirs["async"].name and "unsolvable=proceed" in dirs["async"].name
    for s, d in runs.items():
        traces = {Path(v["trace"]).name for v in d["properties"].values() if v["trace"]}
        assert {p.name for p in dirs[s].glob("*.json")} == traces, s
    # a rerun with fewer properties leaves none of the first run's traces behind
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", tmp_path, "--json",
                     "--option", "unsolvable=proceed", "--properties", "collision_free")
    assert Path(json.loads(out)["report"]).parent == dirs["async"] and not list(dirs["async"].glob("*.json"))


# --- item 4: a trace for every failing start and property ---------------------------------------


def test_check_writes_a_trace_per_violated_start_and_property(tmp_path):
    rc, _, err = run("check", "--n", "4", "--no-proofs", "--quiet", "--out", tmp_path)
    assert rc == 1, err
    report = json.loads((tmp_path / "report.json").read_text())
    refuted = {(tuple(s["positions"]), s["domain"], p) for s in report["starts"]
               for p, v in s["verdicts"].items() if v == "REFUTED"}
    failing = {(pos, dom) for pos, dom, _ in refuted}
    assert len([1 for pos, dom in failing if dom == "circle"]) == 37  # the count at n = 4
    traced = {(tuple(s["positions"]), s["domain"], p): f for s in report["starts"] for p, f in s["traces"].items()}
    assert set(traced) == refuted
    for (pos, _, prop), f in traced.items():
        tr = json.loads((tmp_path / f).read_text())
        assert tr["property"] == prop and tuple(tr["initial"]) == pos, f
    files = set(traced.values())
    assert len(list((tmp_path / "counterexamples").glob("*.json"))) == len(files)
    assert all(set(c["counterexamples"]) <= files for c in report["claims"])


# --- item 15: a small explore never loads the kernel --------------------------------------------


def test_a_small_explore_does_not_load_numba(tmp_path):
    import subprocess
    import sys

    code = ("import io, sys\nfrom verify.cli import main\n"
            f"rc = main(['explore', '--ticks', '16', '0,1,3,5', '--out', {str(tmp_path)!r}], io.StringIO(), io.StringIO())\n"
            "print(rc, 'numba' in sys.modules)")
    env = {k: v for k, v in os.environ.items() if k != "MINSUM_KERNEL"}
    got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300)
    assert got.stdout.split() == ["1", "False"], (got.stdout, got.stderr)


@pytest.mark.slow
def test_an_explore_that_outgrows_the_python_budget_hands_over_to_the_kernel(tmp_path, monkeypatch):
    from scheduler_explorer.sweeps import sweep
    monkeypatch.delenv("MINSUM_KERNEL", raising=False)
    monkeypatch.setattr(sweep, "PYTHON_BUDGET", 10)  # 0,1,3,5 @ 16 has 348 states
    rc, out, _ = run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path / "a", "--json")
    monkeypatch.setenv("MINSUM_KERNEL", "python")
    rc_ref, ref, _ = run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path / "b", "--json")
    a, b = json.loads(out), json.loads(ref)
    assert rc == rc_ref == 1 and (a["states"], a["transitions"]) == (b["states"], b["transitions"]) == (348, 1100)
    assert {p: v["verdict"] for p, v in a["properties"].items()} == {p: v["verdict"] for p, v in b["properties"].items()}


# --- item 14: --jobs is the total ---------------------------------------------------------------


def test_jobs_split_between_exploration_and_solver():
    from verify.check import split_jobs

    got = {(j, p): split_jobs(j, p) for j in (1, 2, 3, 4, 7) for p in (True, False)}
    assert all(sum(v) <= max(j, 2) and (j == 1 or sum(v) == j) for (j, p), v in got.items() if p), got
    assert got[(1, True)] == (1, 1) and got[(4, True)] == (2, 2) and got[(3, True)] == (2, 1)
    assert all(got[(j, False)] == (j, 0) for j in (1, 2, 3, 4, 7))


def test_jobs_1_runs_the_solver_after_the_exploration(tmp_path, monkeypatch):
    pytest.importorskip("z3")
    from verify import check

    events = []

    class Pool(check.ProcessPoolExecutor):
        def __init__(self, max_workers=None, **kw):
            events.append(("pool", max_workers))
            super().__init__(max_workers=max_workers, **kw)

        def submit(self, *a, **k):
            events.append("submit")
            return super().submit(*a, **k)

    real_sweep = check.run_sweep

    def sweep(*a, **k):
        events.append("sweep")
        return real_sweep(*a, **k)

    monkeypatch.setattr(check, "ProcessPoolExecutor", Pool)
    monkeypatch.setattr(check, "run_sweep", sweep)
    rc, _, err = run("check", "--n", "3", "--jobs", "1", "--quiet", "--out", tmp_path)
    assert rc == 0, err
    assert events[0] == ("pool", 1), events
    last_sweep = max(i for i, e in enumerate(events) if e == "sweep")
    assert "submit" in events and events.index("submit") > last_sweep, events


def test_jobs_far_above_the_cores_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    refused(*run("check", "--n", "3", "--jobs", "200", "--no-proofs", "--out", tmp_path), "--jobs 200", "at most 8")


# --- item 18: what explore's transitions count; the ledger's columns ---------------------------


def test_explore_says_what_its_transitions_count(tmp_path):
    # crosscheck reports 765 for this start: SPIN's 1 + the 764 steps to another state
    rc, out, _ = run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path)
    assert "states: 348, transitions: 1100 (764 to another state, 336 self-loops: " in out


def test_every_ledger_row_keeps_the_statement_column(tmp_path):
    rc, out, _ = run("check", "--n", "3", "--no-proofs", "--quiet", "--out", tmp_path)
    lines = out.splitlines()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("claim "))
    col = lines[head].index("statement")
    rows = lines[head + 1:lines.index("", head)]
    assert any(r.startswith("thm-main ") for r in rows)
    for r in rows:
        assert r[col - 1] == " " and r[col] != " ", r


# --- item 5: verify check --properties ---------------------------------------------------------------

def test_check_properties_decides_the_explored_claims_by_those_asked_only(tmp_path):
    import io
    import json as _json

    from verify.cli import main as _main

    out, err = io.StringIO(), io.StringIO()
    # 4 @ 16 refutes min_sum, target_invariance and terminates on some starts, never collision_free
    rc = _main(["check", "--n", "4", "--no-proofs", "--quiet", "--properties", "collision_free,reaches_optimum",
                "--out", str(tmp_path / "r")], out, err)
    rows = {c["id"]: c for c in _json.loads((tmp_path / "r" / "report.json").read_text())["claims"]}
    # obs-02 needs all but target_invariance: the two asked hold, so it is no answer, and says why
    assert rows["obs-02"]["verdict"] == "UNKNOWN"
    assert any("not asked: --properties leaves out min_sum, terminates" in m["note"]
               for m in rows["obs-02"]["methods"] if m["method"] == "exploration"), rows["obs-02"]
    # l-8 needs target_invariance only, which was not asked
    assert rows["l-8"]["verdict"] == "UNKNOWN"
    # the enumeration rows are decided as ever, and refute r-2 and the premises at n = 4: exit 1
    assert rows["r-2"]["verdict"] == "REFUTED" and rc == 1, err.getvalue()
    assert "--properties collision_free,reaches_optimum" in (tmp_path / "r" / "run.txt").read_text()


def test_check_properties_leaves_the_exit_code_to_the_claims_asked(tmp_path):
    import io

    from verify.cli import main as _main

    out, err = io.StringIO(), io.StringIO()
    # n = 3 refutes nothing; with only collision_free asked every claim that needs more is not asked
    rc = _main(["check", "--n", "3", "--no-proofs", "--quiet", "--properties", "collision_free",
                "--out", str(tmp_path / "r")], out, err)
    assert rc == 0, out.getvalue()
    assert "UNKNOWN" in out.getvalue()  # the rows left unasked are shown, not hidden
