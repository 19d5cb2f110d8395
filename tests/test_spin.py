"""SPIN against the explorer: exported Promela models, exact state counts, verdicts, replayed trails.

Tests that run SPIN skip cleanly when ``spin`` or ``gcc`` is not installed
(``apt-get install spin``); the sweeps over every start of n = 4 and the
n = 5 sample are marked slow.
"""

import io
import os
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor

import pytest

from model.algorithms.registry import get_algorithm
from model.verdicts import Verdict
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.spin.promela import build_model, export_promela
from scheduler_explorer.spin.spin import check_model, crosscheck, parse_pan
from scheduler_explorer.sweeps.sweep import starts_for
from scheduler_explorer.codecs.trace import replay
from verify.cli import main

PAPER = get_algorithm("paper")
HAVE_SPIN = shutil.which("spin") is not None and shutil.which("gcc") is not None
needs_spin = pytest.mark.skipif(not HAVE_SPIN, reason="spin and gcc are needed (apt-get install spin)")
JOBS = max(1, os.cpu_count() or 1)


def _settings(**kw):
    return ExploreSettings(kw.pop("algorithm", PAPER), reduction="none", **kw)


def _sweep(n, m, starts=None, **kw):
    """Cross-check every start (threads: compile and search are subprocesses); the disagreeing ones."""
    settings = _settings(**kw)
    oracle = CachedOracle(settings.algorithm, DomainSpec("circle", m))
    starts = starts_for("circle", n, m) if starts is None else starts

    def one(pos):
        c = crosscheck(build_model(m, pos, settings, oracle=oracle))
        return pos, c

    with ThreadPoolExecutor(max_workers=JOBS) as pool:
        results = list(pool.map(one, starts))
    assert len(results) == len(starts)
    return {pos: c.mismatches for pos, c in results if not c.agree}, results


# --- no SPIN needed ------------------------------------------------------------


def test_export_header_says_how_it_was_made_and_how_to_run_it():
    text = export_promela(16, (0, 1, 3, 5), _settings())
    head = text.split("*/")[0]
    assert text.startswith("/*")
    assert "minsum-verify" in head and "verify export-promela --ticks 16 0,1,3,5 --scheduler async" in head
    assert "spin -a model.pml && gcc -O2 -DSAFETY -o pan pan.c && ./pan -m100000" in head
    assert "Expected with -c0: 348 states stored, 765 transitions" in head
    assert "byte pos[N] = {0, 1, 3, 5};" in text and "short tgt[N] = -1;" in text
    assert "end_goal:" in text and "end_collision:" in text


def test_rigid_model_has_no_stop():
    assert "stops robot" in export_promela(16, (0, 1, 3, 5), _settings())
    assert "stops robot" not in export_promela(16, (0, 1, 3, 5), _settings(rigid=True))


def test_bad_start_is_input_error():
    out, err = io.StringIO(), io.StringIO()
    assert main(["export-promela", "--ticks", "16", "0,1,3"], out, err) == 2
    assert "does not divide" in err.getvalue()


def test_export_command_writes_file(tmp_path):
    path = tmp_path / "m" / "model.pml"
    out = io.StringIO()
    assert main(["export-promela", "--ticks", "16", "0,1,3,5", "--rigid", "-o", str(path)], out, io.StringIO()) == 0
    text = path.read_text()
    assert "--rigid --algorithm paper" in text and f"-o {path}" in text.split("*/")[0]
    assert "SPIN should store 174 states" in out.getvalue()
    out = io.StringIO()
    assert main(["export-promela", "--ticks", "12", "0,1,5"], out, io.StringIO()) == 0
    assert out.getvalue().startswith("/*")


def test_parse_pan_reads_counts_and_first_error_of_each_kind():
    rep = parse_pan(
        "pan:1: invalid end state (at depth -1)\n"
        "pan:2: assertion violated min_sum (at depth 7)\n"
        "pan:4: assertion violated collision_free (at depth 9)\n"
        "State-vector 36 byte, depth reached 65, errors: 5\n"
        "      348 states, stored\n      417 states, matched\n"
        "      765 transitions (= stored+matched)\n     1288 atomic steps\n")
    assert (rep.stored, rep.matched, rep.transitions, rep.errors, rep.depth) == (348, 417, 765, 5, 65)
    assert rep.first_error == {"deadlock": 1, "min_sum": 2, "collision_free": 4}
    assert rep.complete


def test_missing_tools_exit_2(monkeypatch):
    import scheduler_explorer.spin.spin as spin

    monkeypatch.setattr(spin.shutil, "which", lambda name: None)
    err = io.StringIO()
    assert main(["crosscheck", "--ticks", "12", "0,1,5"], io.StringIO(), err) == 2
    assert "spin and gcc not found" in err.getvalue()


# --- SPIN --------------------------------------------------------------------------


@needs_spin
def test_every_start_n3_m12_agrees():
    bad, results = _sweep(3, 12)
    assert bad == {}
    assert sum(c.spin.states for _, c in results) == 195


@needs_spin
@pytest.mark.parametrize("kw", [dict(rigid=True), dict(delta=2), dict(scheduler="ssync"), dict(scheduler="fsync"),
                                dict(scheduler="ssync", rigid=True)])
def test_semantics_variants_agree(kw):
    bad, _ = _sweep(4, 16, starts=[(0, 1, 3, 5)], **kw)
    assert bad == {}


@needs_spin
@pytest.mark.parametrize("scheduler", ["async", "ssync"])
def test_segment_agrees(scheduler):
    c = crosscheck(build_model(12, (0, 1, 5), ExploreSettings(PAPER, domain="segment", scheduler=scheduler,
                                                               reduction="none")))
    assert c.agree, c.mismatches
    assert "reaches_optimum" not in c.model.checks  # the explorer checks it on the circle only


@needs_spin
@pytest.mark.slow
def test_every_start_n4_m16_agrees():
    bad, results = _sweep(4, 16)
    assert bad == {}
    assert len(results) == 72
    assert sum(c.spin.states for _, c in results) == 2080


@needs_spin
@pytest.mark.slow
@pytest.mark.parametrize("scheduler", ["ssync", "fsync"])
def test_every_start_n4_m16_agrees_sync(scheduler):
    bad, _ = _sweep(4, 16, scheduler=scheduler)
    assert bad == {}


@needs_spin
@pytest.mark.slow
def test_sample_n5_m20_agrees():
    starts = starts_for("circle", 5, 20)
    sample = starts[::17] + [(0, 2, 3, 7, 11)]  # 24 starts spread over the sorted list, plus a pinned one
    bad, results = _sweep(5, 20, starts=sample)
    assert bad == {}
    assert len(results) == len(sample)


@needs_spin
def test_min_sum_counterexample_of_the_paper_replays():
    model = build_model(16, (0, 1, 3, 5), _settings())
    res = check_model(model, traces=True)
    assert res.states == 348 and res.deadlocks == 10
    H, R = Verdict.HOLDS, Verdict.REFUTED
    assert res.verdicts() == {"collision_free": H, "min_sum": R, "target_invariance": R, "reaches_optimum": H,
                              "deadlock": R}
    assert set(res.traces) == {"min_sum", "target_invariance", "terminates"}
    for prop, tr in res.traces.items():
        assert tr["property"] == prop and tr["violation"]["found_by"] == "spin"
        records = replay(tr)  # raises ReplayError unless the violation is reproduced
        assert len(records) == len(tr["steps"]) + 1
    tr = res.traces["min_sum"]
    assert tr["steps"][-1]["action"] == "move"
    assert tr["violation"]["d_star_before"] - tr["violation"]["d_star_after"] != 1


@needs_spin
def test_planted_collision_replays(tmp_path):
    model = build_model(20, (0, 1, 2, 3, 4), _settings(algorithm=get_algorithm("bug-no-free-path")))
    res = check_model(model, traces=True)
    assert res.verdicts()["collision_free"] is Verdict.REFUTED
    tr = res.traces["collision_free"]
    records = replay(tr)
    assert records[-1].get("collision")
    out = io.StringIO()
    code = main(["crosscheck", "--ticks", "20", "0,1,2,3,4", "--algorithm", "bug-no-free-path", "--out", str(tmp_path)],
                out, io.StringIO())
    assert code == 0, out.getvalue()
    files = os.listdir(tmp_path)
    assert files == ["spin-circle-m20-0_1_2_3_4-collision_free.json"]
    assert main(["replay", "--quiet", str(tmp_path / files[0])], io.StringIO(), io.StringIO()) == 0


@needs_spin
def test_start_that_is_already_a_deadlock():
    c = crosscheck(build_model(16, (0, 2, 4, 6), _settings()))
    assert c.agree, c.mismatches
    assert c.spin.states == 1 and c.spin.deadlocks == 1
    assert c.spin.traces["terminates"]["steps"] == []


@needs_spin
def test_crosscheck_command_agrees_and_json(tmp_path):
    out = io.StringIO()
    assert main(["crosscheck", "--ticks", "16", "0,1,3,5"], out, io.StringIO()) == 0
    text = out.getvalue()
    assert "SPIN 348 stored, explorer 348" in text and "SPIN and the explorer agree" in text
    import json

    out = io.StringIO()
    assert main(["crosscheck", "--ticks", "16", "0,1,3,5", "--scheduler", "ssync", "--json",
                 "--keep", str(tmp_path)], out, io.StringIO()) == 0
    d = json.loads(out.getvalue())
    assert d["agree"] and d["spin"]["states"] == d["explorer"]["states"] == 18
    # both columns in the one vocabulary of every JSON output (verify.jsonout)
    assert {v for row in d["verdicts"].values() for v in row.values()} <= {"HOLDS", "REFUTED", "UNKNOWN"}
    assert (tmp_path / "model.pml").exists() and (tmp_path / "pan").exists()


@needs_spin
def test_a_wrong_model_is_caught():
    """The comparison can fail: a model whose adversary may not stop robots disagrees."""
    model = build_model(16, (0, 1, 3, 5), _settings())
    model.text = model.text.replace("moved[0] >= DELTA ->", "moved[0] >= DELTA + 1 ->")
    c = crosscheck(model, trails=False)
    assert not c.agree
    assert any(m.startswith("states:") for m in c.mismatches)


@needs_spin
@pytest.mark.slow
def test_model_runs_as_its_header_says(tmp_path):
    (tmp_path / "model.pml").write_text(export_promela(16, (0, 1, 3, 5), _settings()))
    subprocess.run(["spin", "-a", "model.pml"], cwd=tmp_path, check=True, capture_output=True)
    subprocess.run(["gcc", "-O2", "-DSAFETY", "-o", "pan", "pan.c"], cwd=tmp_path, check=True, capture_output=True)
    out = subprocess.run(["./pan", "-m100000"], cwd=tmp_path, capture_output=True, text=True).stdout
    rep = parse_pan(out)
    assert rep.stored <= 348 and rep.errors == 1  # stops at the first violation
    out = subprocess.run(["./pan", "-m100000", "-c0"], cwd=tmp_path, capture_output=True, text=True).stdout
    assert parse_pan(out).stored == 348


@needs_spin
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux's /proc, a folder no one can create files in")
@pytest.mark.parametrize("keep", ["/proc/k", "/proc"])
def test_a_keep_folder_that_cannot_be_written_is_bad_input(keep):
    """Exit 1 means "SPIN disagrees": a --keep folder that cannot hold files is exit 2 and one line."""
    out, err = io.StringIO(), io.StringIO()
    code = main(["crosscheck", "--ticks", "16", "0,1,3,5", "--keep", keep], out, err)
    assert code == 2 and out.getvalue() == ""
    assert len(err.getvalue().splitlines()) == 1 and "Traceback" not in err.getvalue()
    assert err.getvalue().startswith("verify crosscheck: ") and keep in err.getvalue()


@needs_spin
def test_one_table_piece_is_within_what_spin_parses(tmp_path):
    """TABLE_PIECE values in one initialiser parse; SPIN's parser fails well below 10 x that (issue 28, item 12)."""
    from scheduler_explorer.spin.promela import TABLE_PIECE, _array

    def parses(count):
        (tmp_path / "m.pml").write_text(_array("a", [k % 200 for k in range(count)]) + "\nactive proctype p() { byte x; x = a[1] }\n")
        return subprocess.run(["spin", "-a", "m.pml"], cwd=tmp_path, capture_output=True).returncode == 0

    assert parses(TABLE_PIECE)
    assert not parses(10 * TABLE_PIECE)  # the limit this guards against is real


@needs_spin
@pytest.mark.parametrize("scheduler", ["async", "ssync", "fsync"])
def test_tables_split_into_pieces_give_the_same_search(monkeypatch, scheduler):
    """Every table read through its pieces: the same states, transitions, verdicts and replayed trails."""
    import scheduler_explorer.spin.promela as promela

    whole = build_model(16, (0, 1, 3, 5), _settings(scheduler=scheduler))
    monkeypatch.setattr(promela, "TABLE_PIECE", 7)
    split = build_model(16, (0, 1, 3, 5), _settings(scheduler=scheduler))
    for name in ("binom", "ranks", "chT", "chD", "dstar", "goal", "optimal", "allowed"):
        assert f"{name}_1[" in split.text and f"#define {name}_at(x)" in split.text
    assert "chT[idx]" not in split.text and "ranks[mid]" not in split.text and "chT[idx]" in whole.text
    a, b = crosscheck(whole), crosscheck(split)
    assert a.agree and b.agree, (a.mismatches, b.mismatches)
    assert (a.spin.states, a.spin.transitions, a.rows, a.replays) == (b.spin.states, b.spin.transitions, b.rows, b.replays)
    assert b.replays and set(b.replays.values()) == {"ok"}


@needs_spin
@pytest.mark.slow
def test_the_issue_model_too_big_for_one_initialiser_agrees():
    """verify crosscheck --ticks 30 0,1,2,3,4: 16,820 decisions, once "spin -a failed: memory exhausted"."""
    out, err = io.StringIO(), io.StringIO()
    assert main(["crosscheck", "--ticks", "30", "0,1,2,3,4"], out, err) == 0, out.getvalue() + err.getvalue()
    assert "SPIN 57600 stored, explorer 57600" in out.getvalue() and "SPIN and the explorer agree" in out.getvalue()


@needs_spin
def test_spin_failing_on_a_model_is_no_disagreement(monkeypatch):
    """A model SPIN cannot check is exit 2 (no comparison made), never exit 1 ("SPIN disagrees")."""
    import scheduler_explorer.spin.promela as promela

    real = promela.build_model
    monkeypatch.setattr("verify.cmd_crosscheck.build_model", lambda *a, **k: _broken(real(*a, **k)))
    out, err = io.StringIO(), io.StringIO()
    assert main(["crosscheck", "--ticks", "16", "0,1,3,5"], out, err) == 2
    assert "SPIN failed on the exported model (no comparison made)" in err.getvalue() and out.getvalue() == ""


def _broken(model):
    model.text = model.text.replace("active proctype adversary()", "active proctype adversary(")
    return model
