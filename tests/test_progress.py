"""Progress of ``verify check`` (issue 16, item 12): an estimate of the time left only once it can be
honest, a line while the solver's queries run, and a line when the compiled kernel compiles."""

from __future__ import annotations

import io
import os
import re


from model.algorithms.registry import get_algorithm
from scheduler_explorer.sweeps import sweep
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import KernelNote, run_sweep
from verify import check as check_mod
from verify import cmd_check
from verify.check import Z3Progress, run_check

PAPER = ExploreSettings(get_algorithm("paper"))


class R:
    def __init__(self, states):
        self.states = states


def _clocked(monkeypatch, times):
    it = iter(times)
    monkeypatch.setattr(cmd_check.time, "perf_counter", lambda: next(it))


def test_no_estimate_until_a_tenth_of_the_starts_is_done_then_a_fair_one(monkeypatch):
    # The first start pays for filling the decision cache (5 s), the 199 others take 0.05 s each: 14.95 s in all.
    total = 200
    finish = [5.0 + 0.05 * k for k in range(total)]
    _clocked(monkeypatch, [0.0] + finish)
    err = io.StringIO()
    p = cmd_check.Progress(err, True)
    estimates = []
    for done, t in enumerate(finish, 1):
        p.last = -100.0  # print every call
        p("circle", done, total, R(10))
        line = err.getvalue().splitlines()[-1]
        m = re.search(r"about (\d+) s left", line)
        estimates.append((done, t, None if m is None else int(m[1])))
    first = next(e for e in estimates if e[2] is not None)
    assert first[0] >= cmd_check.ETA_MIN_STARTS and first[0] >= 0.1 * total, first
    for done, t, left in estimates:
        if left is not None:
            true_left = finish[-1] - t
            assert abs(left - true_left) <= max(1.0, 0.25 * true_left), (done, left, true_left)
    assert "about" not in err.getvalue().splitlines()[-1] and "200/200 starts" in err.getvalue()


def test_the_solver_phase_has_a_line_naming_what_it_waits_for(monkeypatch):
    err = io.StringIO()
    p = cmd_check.Progress(err, True)
    p("z3", 2, 9, Z3Progress(("r-2", "r-02", "l-8", "l-3", "l-4", "l-5", "l-6"), 12.4))
    p("z3", 9, 9, Z3Progress((), 30.0))
    lines = err.getvalue().splitlines()
    assert lines[0].startswith("z3 ") and "2/9 queries done, 12 s; waiting for r-2, r-02, l-8 and 4 more" in lines[0]
    assert "9/9 queries done, 30 s" in lines[1] and "waiting" not in lines[1]


def test_run_check_reports_the_solver_queries_until_the_last(monkeypatch):
    monkeypatch.setattr(check_mod, "_z3_tasks", lambda: ["r-1", "obs-endpoint-invariant"])
    seen = []
    run_check(3, 12, 6, PAPER, proofs=True, timeout=30, progress=lambda *a: seen.append(a))
    z3 = [a for a in seen if a[0] == "z3"]
    assert z3 and all(isinstance(a[3], Z3Progress) and a[2] == 2 for a in z3)
    assert z3[-1][1] == 2 and z3[-1][3].pending == ()
    assert [a[1] for a in z3] == sorted(a[1] for a in z3)


def _compiling(monkeypatch, compiles: bool):
    """``warm_up`` as when numba compiles (it calls ``on_compile``) or loads from its cache (it does not)."""
    from scheduler_explorer.sweeps import warm_up as module

    def warm_up(on_compile=None):
        if compiles:
            on_compile()
        return compiles

    monkeypatch.setattr(module, "warm_up", warm_up)
    return module.COMPILE_NOTICE


def test_a_terminal_line_is_ended_before_what_follows(monkeypatch):
    class Tty(io.StringIO):
        def isatty(self):
            return True

    notice = _compiling(monkeypatch, True)
    err = Tty()
    p = cmd_check.Progress(err, True)
    p("circle", 1, 3, R(5))
    assert not err.getvalue().endswith("\n")  # a terminal's line is redrawn in place
    p("circle", 1, 3, KernelNote())
    assert err.getvalue().endswith(notice + "\n")  # a line of its own, kept
    p("circle", 2, 3, R(5))  # within 0.2 s of the note: not drawn
    p("circle", 3, 3, R(5))
    text = err.getvalue()
    assert text.count("\n") == 3 and "2/3" not in text
    assert text.endswith("\n") and "3/3 starts, 15 states" in text.rsplit("\r", 1)[1]


def test_end_finishes_a_terminal_line_only_when_one_is_open():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    err = Tty()
    p = cmd_check.Progress(err, True)
    p.end()
    assert err.getvalue() == ""
    p("circle", 1, 3, R(5))
    p.end()
    p.end()
    assert err.getvalue().endswith(" states/s\n") and err.getvalue().count("\n") == 1


# --- the kernel's first compile ------------------------------------------------------------------

def test_a_sweep_in_python_says_nothing_of_the_kernel():
    seen = []
    run_sweep(3, 12, PAPER, with_traces=False, loop="python", progress=lambda *a: seen.append(a[2]))
    assert seen and not any(isinstance(r, KernelNote) for r in seen)


def test_the_kernel_note_is_for_this_process_only(monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "kernel_compiled", lambda: False)
    before = sweep._swap_kernel_hook((os.getpid() + 1, lambda: calls.append("other")))
    try:
        sweep._before_kernel()  # a forked worker sees its parent's hook: not its to call
        sweep._swap_kernel_hook((os.getpid(), lambda: calls.append("mine")))
        sweep._before_kernel()
    finally:
        sweep._swap_kernel_hook(before)
    assert calls == ["mine"]


def test_a_kernel_loaded_from_the_cache_gets_no_line(monkeypatch):
    _compiling(monkeypatch, False)
    err = io.StringIO()
    p = cmd_check.Progress(err, True)
    p("circle", 1, 3, KernelNote())
    assert err.getvalue() == ""  # the line is for a compile (tests/test_compile_notice.py runs both for real)
