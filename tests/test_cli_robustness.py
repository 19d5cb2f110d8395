"""The command line on bad input: one line on stderr and exit 2, checked before any long run; no
traceback, no hang.  Each test names the item of the issue it pins; the fuzz tests at the end run
thousands of generated invocations through ``verify.cli.main`` in-process.
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
import traceback
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from model.geometry import all_rings, all_segments
from verify import check as check_mod
from cli_run import one_line_exit_2, run  # tests/cli_run.py
from verify.cli import main
from verify.ledger import CLAIM_IDS




class Ran(Exception):
    """Raised by a stand-in for a long run: the command got past its input checks."""


# --- item 4: output paths are checked before the run ---------------------------------------------

def test_out_to_an_existing_file_is_refused_before_the_run(tmp_path, no_runs):
    f = tmp_path / "afile"
    f.write_text("x")
    for cmd in (["check", "--n", "3", "--no-proofs", "--quiet"], ["explore", "--ticks", "16", "0,1,4,6"]):
        line = one_line_exit_2(*run(*cmd, "--out", f), "is a file, not a folder")
        assert str(f) in line
        line = one_line_exit_2(*run(*cmd, "--out", f / "sub" / "dir"), "is a file, not a folder")
        assert f"{f / 'sub' / 'dir'}: {f} is a file" in line
    assert f.read_text() == "x"


def test_unwritable_folders_are_refused_before_the_run(tmp_path, monkeypatch, no_runs):
    locked = tmp_path / "locked"
    locked.mkdir()
    real_access = os.access
    # Tests may run as root, for whom a chmod'ed folder is still writable: ask os.access instead.
    monkeypatch.setattr(os, "access", lambda p, mode: False if Path(p) == locked else real_access(p, mode))
    for argv, option in [(["check", "--n", "3", "--no-proofs", "--quiet", "--out", locked / "r"], "--out"),
                         (["explore", "--ticks", "16", "0,1,4,6", "--out", locked], "--out"),
                         (["explore", "--ticks", "16", "0,1,4,6", "--out", tmp_path, "--graph", locked / "g.graphml"], "--graph"),
                         (["prove", "--n", "3", "--claim", "r-1", "--smt2", locked / "q"], "--smt2")]:
        line = one_line_exit_2(*run(*argv), "permission denied")
        assert line.split(": error: ")[1].startswith(option)
    assert list(locked.iterdir()) == []


def test_graph_and_smt2_inside_a_file_path(tmp_path, no_runs):
    f = tmp_path / "afile"
    f.write_text("x")
    one_line_exit_2(*run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path, "--graph", f / "g.graphml"),
                    f"--graph {f / 'g.graphml'}: {f} is a file, not a folder")
    one_line_exit_2(*run("explore", "--ticks", "16", "0,1,3,5", "--out", tmp_path, "--graph", tmp_path), "is a folder, not a file")
    one_line_exit_2(*run("prove", "--n", "3", "--claim", "r-1", "--smt2", f / "q"), f"--smt2 {f / 'q'}: {f} is a file")


def test_a_write_that_fails_after_the_checks_is_one_line(tmp_path, monkeypatch):
    def full(*a, **k):
        raise OSError(28, "No space left on device", str(tmp_path / "r" / "report.md"))
    monkeypatch.setattr("verify.cmd_check.write_report", full)
    one_line_exit_2(*run("check", "--n", "2", "--ticks", "2", "--segment-length", "4", "--no-proofs", "--quiet",
                         "--out", tmp_path / "r"), "No space left on device")


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_binary_files_are_one_line(tmp_path, suffix):
    f = tmp_path / f"binary{suffix}"
    f.write_bytes(b"\x00\xff\xfe\x98garbage\xc3(")
    if suffix == ".json":
        one_line_exit_2(*run("replay", f), "is not JSON: byte 1 is not UTF-8 text")
    one_line_exit_2(*run("check", "--n", "3", "--no-proofs", "--expect", f, "--out", tmp_path / "r"), "is not UTF-8 text")
    assert not (tmp_path / "r").exists()


# --- item 5: the work is estimated before the run --------------------------------------------------

@pytest.mark.parametrize("n", range(2, 7))
def test_start_counts_are_those_of_the_enumerations(n):
    for m in range(n, 4 * n + 9, n):
        assert check_mod.circle_start_count(n, m).exact == len(all_rings(n, m)), m
    for length in (2 * n, 4 * n):
        assert check_mod.segment_start_count(n, length).exact == len(all_segments(n, length)), length


@pytest.mark.parametrize("n", range(2, 9))
def test_the_default_sizes_up_to_n_8_are_not_refused(n):
    w = check_mod.estimate_work(n, check_mod.default_ticks(n), check_mod.default_segment_length(n), 4_000_000, True)
    assert w.over() == []


@pytest.mark.parametrize("argv, fragment", [
    (["--n", "50"], "n = 50 at 200 ticks is too big to check: about 1.1e45 circle and about 1.0e29 segment starts"),
    (["--n", "3", "--ticks", "999999999", "--no-proofs"], "about 8.3e16 circle and 19 segment starts"),
    (["--n", "9", "--no-proofs"], "1,308,742 circle and 46,252 segment starts"),
    (["--n", "9", "--ticks", "9"], "Z3 queries of 20,160 cases"),
    (["--n", "1000000000", "--ticks", "1000000000"], "too big to check"),
])
def test_huge_checks_are_refused_at_once_with_the_estimate(argv, fragment, tmp_path, no_runs):
    t0 = time.perf_counter()
    line = one_line_exit_2(*run("check", *argv, "--quiet", "--out", tmp_path / "r"), fragment)
    assert time.perf_counter() - t0 < 2
    assert "states" in line and "GiB of memory" in line and "--force" in line
    assert not (tmp_path / "r").exists()


def test_force_runs_what_the_estimate_refuses(tmp_path, monkeypatch):
    def ran(n, ticks, *a, **k):
        raise Ran((n, ticks))
    monkeypatch.setattr("verify.cmd_check.run_check", ran)
    with pytest.raises(Ran):
        run("check", "--n", "3", "--ticks", "999999999", "--no-proofs", "--force", "--quiet", "--out", tmp_path / "r")


def test_a_state_bound_beyond_the_machine_is_refused(tmp_path, monkeypatch, no_runs):
    monkeypatch.setattr(check_mod, "physical_memory", lambda: 8 * 2 ** 30)
    one_line_exit_2(*run("check", "--n", "3", "--no-proofs", "--max-states", "100000000", "--out", tmp_path),
                    "more memory than this machine's 8.0 GiB")


# --- item 6, 7, 9: values and messages ---------------------------------------------------------------

@pytest.mark.parametrize("command", [["check", "--n", "3"], ["prove", "--n", "3"]])
@pytest.mark.parametrize("value", ["-1", "0", "nan", "inf", "-inf", "abc", ""])
def test_bad_timeouts_exit_2(command, value, tmp_path, no_runs):
    one_line_exit_2(*run(*command, "--timeout", value, "--out", tmp_path) if command[0] == "check"
                    else run(*command, "--timeout", value), "argument --timeout")


def test_negative_positions_say_what_is_wrong():
    one_line_exit_2(*run("classify", "--ticks", "16", "-1,1,5,6"), "verify classify: error: position -1 is outside the ring [0, 16)")
    one_line_exit_2(*run("classify", "-1/4,0,1/2"), "position -1/4 is not a fraction of a turn in [0, 1)")
    one_line_exit_2(*run("classify", "--segment", "--ticks", "12", "-1,1,5"), "position -1 is outside the segment [0, 12]")
    one_line_exit_2(*run("classify", "--ticks", "-16", "0,1"), "argument --ticks: must be at least 1, got -16")


def test_n_0_and_n_1_say_the_same():
    for cmd in ("check", "prove"):
        lines = {v: one_line_exit_2(*run(cmd, "--n", v)) for v in ("0", "1", "-2")}
        assert {line.replace(f"got {v}", "got X") for v, line in lines.items()} == {
            f"verify {cmd}: error: argument --n: must be at least 2, got X"}


@pytest.mark.parametrize("argv", [["check", "--n", "3"], ["classify", "0,1/2"], ["replay", "t.json"],
                                  ["prove", "--n", "3"], ["explore", "0,1/2"], ["export-promela", "0,1/2"]])
def test_an_unknown_option_is_reported_by_its_command(argv):
    one_line_exit_2(*run(*argv, "--bogus"), f"verify {argv[0]}: error: unrecognized arguments: --bogus")
    one_line_exit_2(*run("--bogus", *argv), "verify: error: unrecognized arguments: --bogus")


@pytest.fixture(scope="module")
def traces(tmp_path_factory):
    """Small real traces, one per kind of violation the cheap starts show."""
    d = tmp_path_factory.mktemp("traces")
    for argv in (["--ticks", "16", "0,1,4,6"], ["--ticks", "12", "0,1,3", "--algorithm", "bug-longer-arc"],
                 ["--ticks", "16", "0,1,3,5", "--algorithm", "bug-orientation-tie"]):
        rc, _, err = run("explore", *argv, "--out", d)
        assert rc == 1, err
    found = {p.name: json.loads(p.read_text()) for p in sorted(d.glob("*/*.json"))}  # explore: a folder per run
    assert {t["property"] for t in found.values()} >= {"terminates", "collision_free", "min_sum", "target_invariance"}
    return found


def test_a_robot_that_is_not_there_names_the_field(tmp_path, traces):
    t = json.loads(json.dumps(next(iter(traces.values()))))
    t["steps"][0]["robot"] = 9
    f = tmp_path / "t.json"
    f.write_text(json.dumps(t))
    line = one_line_exit_2(*run("replay", f), "steps[0].robot is 9, but the trace has ")
    assert "not in list" not in line


def test_a_closed_output_pipe_is_no_traceback(tmp_path):
    p = subprocess.run(f"'{sys.executable}' -m verify.cli export-promela --ticks 16 0,1,3,5 | true",
                       shell=True, cwd=tmp_path, stderr=subprocess.PIPE, timeout=60)
    assert p.stderr.decode() == ""


# --- SIGINT ------------------------------------------------------------------------------------------

def _interrupt(argv, cwd, delay):
    """Runs ``verify ARGV`` as a program, sends SIGINT after ``delay`` s; (exit code, seconds to stop, stderr)."""
    p = subprocess.Popen([sys.executable, "-m", "verify.cli", *argv], cwd=cwd, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(delay)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail(f"verify {' '.join(argv)} still runs 20 s after SIGINT")
    return p.returncode, time.monotonic() - t0, err.decode()


@pytest.mark.slow
@pytest.mark.parametrize("argv, delay", [
    (["check", "--n", "50", "--force", "--no-proofs", "--quiet"], 4.0),  # in the enumeration of the starts
    (["check", "--n", "5", "--quiet"], 3.0),  # Z3 in worker processes
    (["prove", "--n", "6"], 3.0),  # Z3 in this process: it would catch Ctrl-C itself
])
def test_sigint_stops_a_run_within_2_s(argv, delay, tmp_path):
    rc, seconds, err = _interrupt(argv + (["--out", str(tmp_path / "r")] if argv[0] == "check" else []), tmp_path, delay)
    assert seconds < 2, (seconds, err)
    assert "Traceback" not in err
    assert rc in (1, 130), (rc, err)


# --- the fuzz: generated argument vectors, traces and --expect files ------------------------------------

class Counter:
    calls = 0


def invoke(argv, must_fail: bool):
    """One in-process invocation and the rules every one obeys; returns (rc, out, err)."""
    Counter.calls += 1
    out, err = io.StringIO(), io.StringIO()
    try:
        rc = main([str(a) for a in argv], out, err)
    except BaseException:  # noqa: BLE001  (SystemExit, KeyboardInterrupt included: main must return)
        pytest.fail(f"verify {argv} raised:\n{traceback.format_exc()}")
    o, e = out.getvalue(), err.getvalue()
    assert "Traceback" not in e and 'File "' not in e, (argv, e)
    assert rc in (0, 1, 2), (argv, rc, e)
    if rc == 2:
        lines = e.splitlines()
        assert len(lines) == 1 and lines[0].startswith("verify"), (argv, e)
        assert o == "", (argv, o)
    if must_fail:
        assert rc == 2, (argv, rc, o, e)
    return rc, o, e


TINY_CHECK = ["check", "--n", "2", "--ticks", "2", "--segment-length", "4", "--no-proofs", "--quiet", "--out", "report"]
BASES = {
    "classify": [["classify", "--ticks", "16", "0,1,5,6"], ["classify", "0,1/4,1/2"], ["classify", "--segment", "--ticks", "12", "0,1,5", "--json"]],
    "explore": [["explore", "--ticks", "4", "0,1", "--out", "traces"], ["explore", "--ticks", "6", "0,1,3", "--out", "traces", "--rigid"]],
    "check": [TINY_CHECK, TINY_CHECK + ["--scheduler", "ssync"]],
    "prove": [["prove", "--n", "2", "--claim", "r-1"]],
    "export-promela": [["export-promela", "--ticks", "4", "0,1"]],
    "synthesize": [["synthesize", "--n", "2", "--ticks", "4", "--no-finer", "--quiet", "--out", "syn"]],
    "view": [["view", "trace.json", "--out", "page.html"]],
    # a valid crosscheck compiles SPIN's verifier (seconds): only its faults are drawn (``ALWAYS_FAULTY``)
    "crosscheck": [["crosscheck", "--ticks", "4", "0,1"]],
}
ALWAYS_FAULTY = {"crosscheck"}
BAD_INT = st.sampled_from(["0", "-1", "x", "", "1.5", "1e3", "--"])
BAD_TIMEOUT = st.sampled_from(["-1", "0", "nan", "inf", "-0", "x", ""])
BAD_POSITIONS = st.sampled_from(["0,0", "-1,1", "0,1/0", "0,,1", "abc", "0", "1/2/3", "nan,0", "0,7", "0;1", "-"])


def _with(argv, option, value):
    """``argv`` with ``option`` set to ``value`` (replaced where it is, else appended)."""
    argv = list(argv)
    if option in argv:
        argv[argv.index(option) + 1] = value
        return argv
    return argv + [option, value]


def _positions_at(argv):
    return next(i for i, a in enumerate(argv[1:], 1) if a[:1].isdigit())


@st.composite
def corrupted_argv(draw):
    """A cheap valid invocation, or one with exactly one fault that must give exit 2."""
    cmd = draw(st.sampled_from(sorted(BASES)))
    argv = list(draw(st.sampled_from(BASES[cmd])))
    faults = ["unknown option", "missing value", "bad --algorithm", "bad --option", "bad --scheduler"]
    faults += {"check": ["bad --n", "bad --timeout", "bad --jobs", "bad --max-states", "ticks not divisible",
                         "out is a file", "bad --expect", "bad --delta"],
               "prove": ["bad --n", "bad --timeout", "smt2 is a file", "bad --claim"],
               "explore": ["bad positions", "out is a file", "graph in a file", "bad --delta", "bad --ticks"],
               "classify": ["bad positions", "bad --ticks"],
               "export-promela": ["bad positions", "bad --ticks", "output is a folder"],
               "synthesize": ["bad --n", "bad --timeout", "out is a file", "bad --ticks", "bad --delta"],
               "view": ["bad trace", "out is a file"],
               "crosscheck": ["bad positions", "bad --ticks", "bad --delta", "keep in a file"]}[cmd]
    if cmd in ("classify", "prove", "synthesize", "view"):
        faults = [f for f in faults if f not in ("bad --algorithm", "bad --option")]
    if cmd in ("classify", "prove", "view"):
        faults = [f for f in faults if f != "bad --scheduler"]
    fault = draw(st.sampled_from(faults) if cmd in ALWAYS_FAULTY else st.one_of(st.none(), st.sampled_from(faults)))
    if fault is None:
        return argv, False
    if fault == "unknown option":
        argv.insert(draw(st.integers(1, len(argv))), draw(st.sampled_from(["--bogus", "--n-robots", "--tickz", "-z"])))
    elif fault == "missing value":
        argv.append(draw(st.sampled_from({"check": ["--n", "--timeout", "--out", "--expect"], "prove": ["--claim", "--timeout"],
                                          "explore": ["--out", "--graph", "--delta"], "classify": ["--ticks"],
                                          "export-promela": ["--ticks", "-o"], "synthesize": ["--n", "--out", "--timeout"],
                                          "view": ["--out"], "crosscheck": ["--ticks", "--keep", "--delta"]}[cmd])))
    elif fault == "bad --algorithm":
        argv = _with(argv, "--algorithm", draw(st.sampled_from(["nope", "", "PAPER", "table:", "nosuch.module:f", "os:path",
                                                                "os:nope", "a b:c"])))
    elif fault == "bad --option":
        argv += ["--option", draw(st.sampled_from(["nosuch=1", "tiebreak=zzz", "noequals", "=", "tiebreak="]))]
    elif fault == "bad --scheduler":
        argv = _with(argv, "--scheduler", draw(st.sampled_from(["sync", "", "ASYNC"])))
    elif fault in ("bad --n", "bad --jobs", "bad --max-states", "bad --delta", "bad --ticks"):
        argv = _with(argv, fault.split()[1], draw(st.sampled_from(["1", "2.0"])) if fault == "bad --n" and draw(st.booleans())
                     else draw(BAD_INT))
    elif fault == "bad --timeout":
        argv = _with(argv, "--timeout", draw(BAD_TIMEOUT))
    elif fault == "ticks not divisible":
        argv = _with(argv, "--ticks", draw(st.sampled_from(["3", "5", "7"])))
    elif fault == "out is a file":
        argv = _with(argv, "--out", draw(st.sampled_from(["afile/sub"] if cmd == "view" else ["afile", "afile/sub"])))
    elif fault == "bad trace":
        argv[1] = draw(st.sampled_from(["missing.json", "afile", "binary.json", "."]))
    elif fault == "keep in a file":
        argv = _with(argv, "--keep", draw(st.sampled_from(["afile", "afile/k"])))
    elif fault == "bad --expect":
        argv = _with(argv, "--expect", draw(st.sampled_from(["missing.json", "afile", "binary.json", "bad.toml", "."])))
    elif fault == "smt2 is a file":
        argv = _with(argv, "--smt2", draw(st.sampled_from(["afile", "afile/q"])))
    elif fault == "bad --claim":
        argv = _with(argv, "--claim", draw(st.sampled_from(["no-such-claim", "", "R-1"])))
    elif fault == "graph in a file":
        argv = _with(argv, "--graph", draw(st.sampled_from(["afile/g.graphml", "."])))
    elif fault == "output is a folder":
        argv = _with(argv, "-o", draw(st.sampled_from([".", "afile/m.pml"])))
    elif fault == "bad positions":
        argv[_positions_at(argv)] = draw(BAD_POSITIONS)
    return argv, True


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A folder with the files the generated argument vectors name: a plain file, a binary one, bad TOML."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("not a folder\n")
    (tmp_path / "binary.json").write_bytes(b"\xff\xfe\x00{")
    (tmp_path / "bad.toml").write_text("[claims\n")
    (tmp_path / "trace.json").write_text(json.dumps(_a_trace()))
    return tmp_path


def _a_trace() -> dict:
    from model.algorithms.registry import get_algorithm
    from scheduler_explorer.loops.explorer import ExploreSettings, explore_start

    return explore_start(16, (0, 1, 3, 5), ExploreSettings(get_algorithm("paper"))).trace("min_sum")


FUZZ = settings(max_examples=800, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def test_fuzz_argument_vectors(workdir):
    start = Counter.calls

    @FUZZ
    @given(case=corrupted_argv(), noise=st.lists(st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
                                                           max_size=6), max_size=2))
    def one(case, noise):
        argv, bad = case
        invoke(argv, bad)
        if noise and not bad:  # arbitrary extra words: any outcome, but by the rules
            invoke(argv[:1] + noise + argv[1:], False)

    one()
    assert Counter.calls - start >= 800


def _corrupt_trace(draw, t):
    """(trace text, must_fail): one fault that makes it unreadable, or a change replay may or may not accept."""
    t = json.loads(json.dumps(t))
    kind = draw(st.sampled_from(["robot out of range", "wrong type", "missing key", "states length", "initial length",
                                 "loop_start", "bytes", "not an object", "format", "renumber", "retarget", "reorder"]))
    n = t["n"]
    if kind == "robot out of range":
        t["steps"][draw(st.integers(0, len(t["steps"]) - 1))]["robot"] = draw(st.one_of(st.integers(n, 10 ** 6), st.integers(-10 ** 6, -1)))
    elif kind == "wrong type":
        key = draw(st.sampled_from(["ticks", "n", "steps", "states", "initial", "domain", "scheduler", "property", "algorithm", "violation"]))
        t[key] = draw(st.sampled_from(["x", None, 1.5, [], {}, True] if key not in ("n", "ticks") else ["x", None, [], {}, 1.5]))
        if t[key] == [] and key in ("steps", "states", "initial"):
            t[key] = "x"
    elif kind == "missing key":
        del t[draw(st.sampled_from(["domain", "ticks", "n", "scheduler", "algorithm", "property", "initial", "steps", "states", "violation"]))]
    elif kind == "states length":
        t["states"].append(t["states"][-1]) if draw(st.booleans()) else t["states"].pop()
    elif kind == "initial length":
        t["initial"] = t["initial"][:-1] if draw(st.booleans()) else t["initial"] + [t["ticks"] - 1]
        t["n"] = n  # kept: now n and initial disagree
    elif kind == "loop_start":
        t["loop_start"] = draw(st.one_of(st.integers(len(t["states"]), 10 ** 6), st.integers(-10 ** 6, -1)))
    elif kind == "bytes":
        text = json.dumps(t).encode()
        cut = draw(st.integers(0, len(text) - 1))
        return draw(st.sampled_from([text[:cut], text[:cut] + b"\xff" + text[cut:], b"\x00" * cut, b"[" * 100_000])), True
    elif kind == "not an object":
        t = draw(st.sampled_from([[], 3, "trace", None]))
    elif kind == "format":
        t["format"] = draw(st.sampled_from(["minsum-verify/trace@2", "", None]))
    else:  # well-formed but altered: replay decides, any exit code by the rules
        steps = t["steps"]
        k = draw(st.integers(0, len(steps) - 1))
        if kind == "renumber":
            steps[k]["robot"] = draw(st.integers(0, n - 1))
        elif kind == "retarget":
            field = "target" if steps[k].get("action") == "look" else "to"
            steps[k][field] = draw(st.integers(-3, t["ticks"] + 3))
        else:
            steps.insert(draw(st.integers(0, len(steps))), steps.pop(k))
        return json.dumps(t).encode(), False
    return json.dumps(t).encode(), True


def test_fuzz_corrupted_traces(workdir, traces):
    start = Counter.calls
    names = sorted(traces)

    @FUZZ
    @given(data=st.data())
    def one(data):
        text, bad = _corrupt_trace(data.draw, traces[data.draw(st.sampled_from(names))])
        (workdir / "t.json").write_bytes(text)
        invoke(["replay", "t.json"], bad)

    one()
    for t in traces.values():  # the originals replay
        (workdir / "t.json").write_text(json.dumps(t))
        assert invoke(["replay", "t.json"], False)[0] == 0
    assert Counter.calls - start >= 800


def _words():
    from model.verdicts import WORDS
    return list(WORDS)


@st.composite
def expect_file(draw):
    """(file name, bytes, must_fail)."""
    words = _words()
    ids = sorted(CLAIM_IDS)
    good = draw(st.dictionaries(st.sampled_from(ids), st.sampled_from(words), max_size=4))
    kind = draw(st.sampled_from(["good", "good in claims", "good toml", "unknown id", "bad verdict", "not a map", "bad json",
                                 "bad toml", "binary", "empty", "deep"]))
    if kind == "good":
        return "e.json", json.dumps(good).encode(), False
    if kind == "good in claims":
        return "e.json", json.dumps({"claims": good, "n": 2}).encode(), False
    if kind == "good toml":
        return "e.toml", "".join(f'"{k}" = "{v}"\n' for k, v in good.items()).encode(), False
    if kind == "unknown id":
        bad = dict(good, **{draw(st.text(min_size=1, max_size=8).filter(lambda s: s not in CLAIM_IDS and s != "claims")): words[0]})
        return "e.json", json.dumps(bad).encode(), True
    if kind == "bad verdict":
        v = draw(st.one_of(st.sampled_from(["holds", "PROVED", "", "ok"]), st.integers(), st.none(), st.lists(st.integers(), max_size=2)))
        return "e.json", json.dumps(dict(good, **{draw(st.sampled_from(ids)): v})).encode(), True
    if kind == "not a map":
        return "e.json", json.dumps(draw(st.sampled_from([[], 3, "HOLDS", None, [["r-1", "HOLDS"]]]))).encode(), True
    if kind == "bad json":
        text = json.dumps(good) + draw(st.sampled_from(["}", ",", "x", "{"]))
        return "e.json", text.encode(), True
    if kind == "bad toml":
        return "e.toml", draw(st.sampled_from([b"[claims", b"x = ", b"= 1", b'"r-1" = HOLDS'])), True
    if kind == "binary":
        return draw(st.sampled_from(["e.json", "e.toml"])), b"\xff" + draw(st.binary(max_size=20)), True
    if kind == "empty":  # an empty TOML file is an empty table (nothing expected); an empty JSON file is not JSON
        name = draw(st.sampled_from(["e.json", "e.toml"]))
        return name, b"", name == "e.json"
    return "e.json", b"[" * 100_000 + b"]" * 100_000, True


def test_fuzz_expect_files(workdir):
    start = Counter.calls

    @settings(FUZZ, max_examples=450)
    @given(case=expect_file())
    def one(case):
        name, data, bad = case
        (workdir / name).write_bytes(data)
        invoke(TINY_CHECK + ["--expect", name], bad)

    one()
    assert Counter.calls - start >= 450
