"""Ctrl-C during ``verify check`` (issue 16, item 8): exit 130 with one "interrupted" line, and the report
left behind is consistent -- complete, or none at all; the claims the run did not reach are "not reached",
never vacuous; the header counts the starts there are and the starts done.

The in-process tests interrupt at chosen points (a progress callback that raises KeyboardInterrupt, as
SIGINT would); the slow test sends SIGINT to ``verify check`` as a program at random moments.
"""

from __future__ import annotations

import io
import json
import random
import re
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from model.algorithms.registry import get_algorithm
from model.geometry import all_rings, all_segments
from proofs import enumeration
from proofs.registry import BY_ID
from scheduler_explorer.loops.explorer import ExploreSettings
from verify import check as check_mod
from verify.check import Z3Progress, run_check
from verify.cli import main
from verify.report import header, ledger_text, write_report

ROOT = Path(__file__).resolve().parents[1]
PAPER = ExploreSettings(get_algorithm("paper"))

HEADER = re.compile(r"circle of (\d+) ticks \((\d+) starts(?:: (?:(\d+) classified, )?(none|\d+) explored)?\), "
                    r"segment \[0,(\d+)\] \((\d+) starts(?:: (none|\d+) explored)?\)")


def pinned(n: int) -> dict[str, str]:
    return json.loads((ROOT / "verify" / "expectations" / f"n{n}.json").read_text())["claims"]


def _explored(word):
    return None if word is None else 0 if word == "none" else int(word)


def assert_consistent(out: Path, n: int, ticks: int, length: int):
    """The report in ``out`` is none (no report.md) or complete and consistent; returns report.json's object or None.

    Whatever is there names only files that are there (report.json may be there without report.md)."""
    if (out / "report.json").exists():
        report = json.loads((out / "report.json").read_text())
        for c in report["claims"]:
            for f in c["counterexamples"]:
                assert (out / f).is_file(), f
    if not (out / "report.md").exists():
        return None
    text = (out / "report.md").read_text()
    for name in re.findall(r"\]\((figures/[^)]+)\)", text):
        assert (out / name).is_file(), name
    report = json.loads((out / "report.json").read_text())
    assert ("INCOMPLETE" in text) is (not report["complete"])

    h = HEADER.search(text)
    assert h, text[:500]
    circle_total, seg_total = len(all_rings(n, ticks)), len(all_segments(n, length))
    assert (int(h[1]), int(h[2]), int(h[5]), int(h[6])) == (ticks, circle_total, length, seg_total), h[0]
    explored = Counter(s["domain"] for s in report["starts"])
    classified = circle_total if h[3] is None else int(h[3])
    if report["complete"]:
        assert h[3] is None and h[4] is None and h[7] is None, h[0]
        assert explored == {"circle": circle_total, "segment": seg_total}
    else:
        assert _explored(h[4]) == explored["circle"] and (_explored(h[7]) or 0) == explored["segment"], h[0]
    assert sum(row["starts"] for row in report["classes"].values()) == classified
    counts = report["start_counts"]
    assert (counts["circle"]["total"], counts["circle"]["classified"], counts["segment"]["total"]) == (
        circle_total, classified, seg_total)

    complete = {"circle": explored["circle"] == circle_total, "segment": explored["segment"] == seg_total}
    want = pinned(n)
    for c in report["claims"]:
        assert c["verdict"] in (want[c["id"]], "UNKNOWN"), (c["id"], c["verdict"])
        spec = BY_ID[c["id"]]
        for m in c["methods"]:
            if not m["reached"]:
                assert not report["complete"] and m["verdict"] == "UNKNOWN", (c["id"], m)
                assert "vacuous" not in m["note"], (c["id"], m)
            if "vacuous" in m["note"] and m["method"] == "enumeration":
                assert classified == circle_total, (c["id"], m)
            if "vacuous" in m["note"] and m["method"] == "exploration":
                assert complete["segment" if spec.classes == ("segment",) else "circle"], (c["id"], m)
    return report


class Stop:
    """A progress callback that raises KeyboardInterrupt (as SIGINT would) at its k-th call for ``label``."""

    def __init__(self, label: str, k: int):
        self.label, self.k, self.calls = label, k, 0

    def __call__(self, label, done, total, r):
        if label == self.label:
            self.calls += 1
            if self.calls == self.k:
                raise KeyboardInterrupt


def _report(res, tmp_path) -> Path:
    out = tmp_path / "r"
    write_report(res, str(out), ["check", "--n", str(res.n)])
    return out


@pytest.mark.parametrize("label, k", [("circle", 1), ("circle", 7), ("circle", 12), ("segment", 1), ("segment", 19)])
def test_an_interrupted_sweep_leaves_a_consistent_report(label, k, tmp_path):
    res = run_check(3, 12, 6, PAPER, proofs=False, progress=Stop(label, k))
    assert res.interrupted and res.classified_all
    report = assert_consistent(_report(res, tmp_path), 3, 12, 6)
    assert report is not None and not report["complete"]
    if label == "circle":
        # nothing of the segment was reached: its claims say so, whatever the enumeration could list
        assert "segment [0,6] (19 starts: none explored)" in header(res)
        for cid in ("r-1", "obs-endpoint-invariant", "l-1", "l-2"):
            (row,) = [c for c in res.claims if c.spec.id == cid]
            assert all(not enumeration.reached(m) and m.vacuous is None for m in row.methods), cid
    # l-9 is about I4, which has no start at n = 3: vacuous once every circle start is explored, and
    # "not reached" before that
    (l9,) = [c for c in res.claims if c.spec.id == "l-9"]
    l9_line = ledger_text(res).split("\nl-9 ")[1].split("\n")[0]
    if label == "circle" and k < 12:
        assert "(v)" not in l9_line and "(not reached)" in l9_line
        assert not enumeration.reached(l9.methods[0]) and l9.methods[0].vacuous is None
    else:
        assert "explore:ok(v)" in l9_line and l9.methods[0].vacuous is True


def test_an_interrupted_classification_decides_only_by_counterexamples(tmp_path, monkeypatch):
    real, calls = check_mod.classify, []

    def classify(ring):
        calls.append(ring)
        if len(calls) == 5:
            raise KeyboardInterrupt
        return real(ring)

    monkeypatch.setattr(check_mod, "classify", classify)
    res = run_check(3, 12, 6, PAPER, proofs=False)
    assert res.interrupted and not res.classified_all and len(res.classifications) == 4
    assert "circle of 12 ticks (12 starts: 4 classified, none explored)" in header(res)
    for row in res.claims:
        assert row.verdict.word == "UNKNOWN", row.spec.id  # n = 3 refutes nothing: nothing may hold either
    assert_consistent(_report(res, tmp_path), 3, 12, 6)


def test_the_segment_enumeration_of_an_interrupted_run_lists_no_starts(monkeypatch):
    # At n = 50 listing every segment start never ends; after Ctrl-C it must not start.
    def listed(*a):
        raise AssertionError("an interrupted run enumerated every segment start")

    monkeypatch.setattr(enumeration, "all_segments", listed)
    r = enumeration.decide_segment(BY_ID["r-1"], [], 100, 50, interrupted=True)
    assert r.verdict.word == "UNKNOWN" and not enumeration.reached(r) and r.vacuous is None


def test_the_solver_results_finished_before_the_interrupt_are_kept(tmp_path, monkeypatch):
    monkeypatch.setattr(check_mod, "_z3_tasks", lambda: ["r-1", "l-5"])
    stop = Stop("z3", 1)
    res = run_check(3, 12, 6, PAPER, proofs=True, timeout=30, progress=stop)
    assert res.interrupted and res.circle is not None and res.segment is not None
    done = {r.id for r in res.z3}
    for row in res.claims:
        z3 = [m for m in row.methods if m.method == "z3"]
        if not z3:
            continue
        if row.spec.z3_query in done:
            assert enumeration.reached(z3[0]) and z3[0].verdict.word == "HOLDS", row.spec.id
        else:
            assert not enumeration.reached(z3[0]) and z3[0].vacuous is None, row.spec.id
    assert_consistent(_report(res, tmp_path), 3, 12, 6)


def test_check_exits_130_with_one_line_and_a_report(tmp_path, monkeypatch):
    real = check_mod.run_check

    def interrupted_run(*a, progress=None, **k):
        stop = Stop("circle", 3)

        def both(*args):
            progress(*args)
            stop(*args)
        return real(*a, progress=both, **k)

    monkeypatch.setattr("verify.cmd_check.run_check", interrupted_run)
    out, err = io.StringIO(), io.StringIO()
    rc = main(["check", "--n", "3", "--no-proofs", "--quiet", "--out", str(tmp_path / "r")], out, err)
    assert rc == 130
    assert err.getvalue() == "verify check: interrupted\n"
    assert "INCOMPLETE" in out.getvalue()
    assert assert_consistent(tmp_path / "r", 3, 12, 6) is not None


def test_a_report_written_again_keeps_nothing_of_the_one_before(tmp_path):
    out = tmp_path / "r"
    (out / "counterexamples").mkdir(parents=True)
    (out / "figures").mkdir()
    (out / "counterexamples" / "circle-m12-0_1_2-min_sum.json").write_text("{}")
    (out / "figures" / "l-8-step003.svg").write_text("<svg/>")
    (out / "figures" / "mine.svg").write_text("<svg/>")  # not a name a report gives: the user's, and kept
    (out / "report.md").write_text("an older report")
    res = run_check(3, 12, 6, PAPER, proofs=False, progress=Stop("segment", 2))
    write_report(res, str(out), ["check"])
    assert list((out / "counterexamples").iterdir()) == []
    assert [p.name for p in (out / "figures").iterdir()] == ["mine.svg"]
    assert assert_consistent(out, 3, 12, 6) is not None


# --- SIGINT at random moments, to verify check as a program -----------------------------------------------

def _check_and_interrupt(cwd: Path, out: str, delay: float):
    # Not in the first second: until verify.cli.main has built its parser (importing every command),
    # SIGINT is Python's own KeyboardInterrupt, with a traceback.
    p = subprocess.Popen([sys.executable, "-m", "verify.cli", "check", "--n", "4", "--quiet", "--out", out], cwd=cwd,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(delay)
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail(f"verify check still runs 30 s after SIGINT at {delay:.2f} s")
    return p.returncode, err.decode()


@pytest.mark.slow
def test_sigint_at_random_moments_leaves_a_consistent_report(tmp_path):
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-m", "verify.cli", "check", "--n", "4", "--quiet", "--out", "full"],
                       cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=600)
    length = time.monotonic() - t0
    assert p.returncode == 1, p.stderr.decode()  # n = 4 refutes claims of the paper
    assert assert_consistent(tmp_path / "full", 4, 16, 8)["complete"]
    rng = random.Random(16)
    seen = Counter()
    for k in range(10):
        delay = rng.uniform(1.0, length)  # from 1 s: see the note at _check_and_interrupt
        rc, err = _check_and_interrupt(tmp_path, f"r{k}", delay)
        assert "Traceback" not in err, (delay, err)
        if rc == 1:  # it finished before the signal
            assert err == ""
        else:
            assert rc == 130, (delay, rc, err)
            assert err == "verify check: interrupted\n", (delay, err)
        report = assert_consistent(tmp_path / f"r{k}", 4, 16, 8)
        seen["none" if report is None else "complete" if report["complete"] else "partial"] += 1
    assert seen["partial"], seen  # the moments were not all before or after the work


@pytest.mark.slow
def test_sigint_while_the_kernel_runs_at_n6_keeps_the_finished_starts(tmp_path):
    """Issue 28, item 9: at n = 6 the compiled kernel runs for seconds on one start, and Python hears a
    signal only between calls; the kernel now hands back control every ``kernel.PAUSE_STATES`` states,
    so the finished starts are written, marked INCOMPLETE, before the hard deadline."""
    p = subprocess.Popen([sys.executable, "-m", "verify.cli", "check", "--n", "6", "--jobs", "1", "--no-proofs",
                          "--out", "r"], cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen = b""
    deadline = time.monotonic() + 300
    # past the first 50,000 states of the pure-Python loop (sweep.PYTHON_BUDGET): the kernel is running
    while not re.search(rb"(\d{6,}) states", seen.replace(b",", b"")) and time.monotonic() < deadline:
        chunk = p.stderr.read1(4096)
        if not chunk:
            break
        seen += chunk
    assert p.poll() is None, seen[-500:]
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    _, rest = p.communicate(timeout=60)
    took = time.monotonic() - t0
    err = (seen + rest).decode()
    assert p.returncode == 130 and "Traceback" not in err, err[-2000:]
    assert err.rstrip().endswith("verify check: interrupted")
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert report["complete"] is False and report["starts"], took
    assert "INCOMPLETE" in (tmp_path / "r" / "report.md").read_text()
