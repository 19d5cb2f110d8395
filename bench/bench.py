"""Benchmark of the exhaustive sweeps (a script, not a test).

    python bench/bench.py                 # every sweep below: fast mode --jobs 1 and 2, naive mode, SPIN
    python bench/bench.py --only 5:30 --jobs 2 --spin 0

For each sweep it prints starts, reduced states, transitions, wall time,
states per second and peak memory, and the speed-up of fast mode over the
deliberately naive mode (no decision cache, canonical form by all 2m
isometries, one process) measured in the same invocation.  On the big
sweeps naive mode runs on a fixed sample of starts (every k-th of those with
at most NAIVE_MAX_START states: one giant start would take it hours) and its
rate is compared per state.

Every run is a fresh child process, so "peak MiB" is that run's own: the
largest resident set of the run's process or of any of its worker processes
(getrusage maxrss), decision caches and numba's compiled code included.

Summaries rows ("fast + summaries"): the same sweep with ``run_sweep(shared=True)`` -- starts in
increasing D*, each stopping where its runs reach the configuration of a start explored before
(see scheduler_explorer/loops/summaries.py).  They explore far fewer
states, so their states per second are not comparable; their speed-up column is the time naive
mode would need for the plain sweep's states (at naive mode's rate) over their wall time.

Where the plain sweep is too long for one run (PLAIN_STRIDE: 6 @ 36), the plain fast rows run on
every k-th start and the plain total is extrapolated from them (marked ~); the starts that hit
the state bound make that a lower bound.

The SPIN row (``--spin K``, default 4; 0 leaves it out, and it is left out
when spin or a C compiler is missing) runs SPIN on the exported Promela
models of the K starts with the most states (of those with at most
SPIN_MAX_STATES reduced states, so that exporting stays quick), without
symmetry reduction (SPIN has none here), and reports pan's stored states per
second of search time -- compiling pan is not counted -- and how many of
the K starts agree with the explorer state for state.

``--check N:M`` (repeatable) times instead the whole ``verify check --n N --ticks M --no-proofs --jobs 1``,
and ``--check N`` the whole ``verify check --n N --jobs 1`` (proofs included), each ``--runs`` times in a
fresh process: the CPU time (user + sys, of the command and of every process it started) and the wall
time, with their spread; the CPU time means something on a loaded machine, the wall time does not.

``--json FILE`` also writes the table, with the command, the date, the commit and the machine, as a
``minsum-verify/bench-result@1`` record (bench/results_doc.py), so that docs/results.md can be
rendered from it:

    python bench/bench.py --json bench/results/bench.json --machine "nothing else running"
    python bench/results_doc.py
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import shlex
import subprocess
import tempfile
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from model.algorithms.registry import get_algorithm  # noqa: E402
from model.errors import InputError  # noqa: E402
from model.verdicts import Verdict  # noqa: E402
from scheduler_explorer.loops.explorer import ExploreSettings  # noqa: E402
from scheduler_explorer.sweeps.parallel import make_mapper  # noqa: E402
from scheduler_explorer.domain.properties import PROPERTY_NAMES  # noqa: E402
from scheduler_explorer.sweeps.sweep import run_sweep, starts_for  # noqa: E402

# 6 @ 36 last: it takes longest
SWEEPS = ((5, 20), (5, 30), (6, 24), (7, 28), (6, 36))
NAIVE_SAMPLE_STATES = 10_000  # naive mode stops sampling once it has seen about this many states
NAIVE_MAX_START = 100_000  # and samples only starts with at most this many states
SPIN_MAX_STATES = 5_000  # larger exported tables exhaust the memory of spin's parser
COLUMNS = ("sweep", "starts", "reduced states", "transitions", "mode", "wall s", "states/s", "peak MiB",
           "speed-up vs naive")
# What --json says the table is (docs/results.md shows it above the table).
ABOUT = (
    "The fixed sweeps in fast mode with each job count, the deliberately naive mode of the same explorer "
    "(no decision cache, canonical form by all 2m isometries, one process) on a sample of the starts (its rate "
    "is compared per state), fast mode with summaries of explored starts (`run_sweep(shared=True)`: starts in "
    "increasing D*, each stopping where its runs reach a start explored before; they explore fewer states, so "
    "their states per second do not compare, and their speed-up is the time naive mode would need for the plain "
    "sweep's states over their wall time), where configured a joint graph of the starts the summaries leave "
    f"open, and SPIN on the exported models of the largest starts with at most {SPIN_MAX_STATES:,} reduced states (SPIN's "
    "parser runs out of memory on much larger tables), without reduction. Each run is a fresh process, so "
    "\"peak MiB\" is that run's largest resident set (any of its processes); \"~\" marks a total extrapolated "
    "from every k-th start.")
PLAIN_STRIDE = {(6, 36): 100}  # plain fast mode on every k-th start only: at least 3.3e9 states in all
SHARED_JOBS = {(6, 36): (2,)}  # summaries rows with these job counts only (one is about 40 minutes)
# Joint rows: summaries with this bound per start, then the starts it leaves open in one joint graph
# (scheduler_explorer/joint_graphs/joint.py) of at most this many states, each start at most this many new ones; two jobs.
JOINT = {(6, 36): (250_000, 30_000_000, 3_000_000)}


def _peak_mib() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, kids) / 1024.0


def _child(conn, n, m, settings, jobs, starts, shared, joint=None):
    t = time.perf_counter()
    with make_mapper(jobs) as mp:
        r = run_sweep(n, m, settings, mapper=mp.map, with_traces=False, starts=starts, shared=shared,
                      joint=joint and joint[0], joint_root_budget=joint and joint[1])
    secs = time.perf_counter() - t
    sizes = {s.positions: s.states for s in r.starts}
    unknown = {q: sum(1 for s in r.starts if s.verdict(q) is Verdict.UNKNOWN) for q in PROPERTY_NAMES}
    unknown["starts"] = sum(1 for s in r.starts if not s.complete)
    conn.send((len(r.starts), r.total_states, r.total_transitions, secs, _peak_mib(), sizes, unknown, r.joint))
    conn.close()


def timed(n, m, settings, jobs, starts=None, shared=False, joint=None):
    """(starts, states, transitions, wall seconds, peak MiB, {start: states}, {"starts": starts left
    incomplete by the state bound, property: starts whose verdict on it is unknown}) of one sweep,
    in a fresh process; with ``joint`` (``run_sweep``'s joint and joint_root_budget), the joint
    graph's (starts, states, transitions, complete) too."""
    ctx = multiprocessing.get_context("fork")
    here, there = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(there, n, m, settings, jobs, starts, shared, joint))
    proc.start()
    there.close()
    try:
        out = here.recv()
    except EOFError:
        raise SystemExit(f"the {n} @ {m} run died (exit code {proc.join() or proc.exitcode})") from None
    proc.join()
    return out if joint else out[:7]


def check_command(spec: str) -> list[str]:
    """``verify check``'s arguments for ``--check N:M`` (no proofs) or ``--check N`` (with proofs)."""
    n, _, m = spec.partition(":")
    return ["check", "--n", str(int(n)), "--jobs", "1", "--quiet"] + (["--ticks", str(int(m)), "--no-proofs"] if m else [])


def time_check(args: list[str]) -> tuple[float, float, int]:
    """(CPU seconds, wall seconds, exit code) of one ``verify`` command in a fresh process; the CPU time
    is user + sys of the process and of every process it waited for."""
    with tempfile.TemporaryDirectory() as out:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "verify.cli", *args, "--out", out], stdout=subprocess.DEVNULL,
                              cwd=Path(__file__).resolve().parents[1])
        wall = time.perf_counter() - t
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, done.returncode


def check_rows(specs: list[str], runs: int) -> None:
    print("| command | runs | CPU s (min / median / max) | wall s (min / median / max) | exit |")
    print("|---|---|---|---|---|")
    for spec in specs:
        args = check_command(spec)
        got = [time_check(args) for _ in range(runs)]
        cpu, wall = sorted(g[0] for g in got), sorted(g[1] for g in got)
        spread = " / ".join
        print(f"| verify {' '.join(args)} | {runs} | {spread(f'{x:.2f}' for x in (cpu[0], cpu[len(cpu) // 2], cpu[-1]))} | "
              f"{spread(f'{x:.1f}' for x in (wall[0], wall[len(wall) // 2], wall[-1]))} | "
              f"{','.join(sorted({str(g[2]) for g in got}))} |", flush=True)


def spin_row(n, m, alg, starts) -> list[str] | None:
    """The SPIN row's cells for these starts, or None when SPIN cannot run here."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import spin_bench

    from scheduler_explorer.spin.spin import SpinError

    settings = ExploreSettings(alg, "circle", "async", False, 1, "none")
    results, failed = [], []
    for p in starts:
        try:
            results += spin_bench.run(n, m, settings, jobs=1, trails=False, starts=[p])[0]
        except InputError:
            return None  # no spin or gcc here
        except SpinError as e:  # e.g. spin's parser runs out of memory on a big table
            lines = [x for x in str(e).splitlines() if "Error" in x] or str(e).splitlines()
            failed.append(f"{list(p)}: {lines[0]}")
    states = sum(c.spin.states for _, c, _ in results)
    trans = sum(c.spin.transitions for _, c, _ in results)
    search = sum(c.spin.search_seconds for _, c, _ in results)
    agree = sum(1 for _, c, _ in results if c.agree)
    note = f"; SPIN failed on {'; '.join(failed)}" if failed else ""
    return [f"{n} @ {m}", f"{len(results)}", f"{states} (no reduction)", f"{trans}",
            f"SPIN pan search, the largest starts ({agree}/{len(results)} agree with the explorer{note})",
            f"{search:.1f}", f"{states / max(search, 1e-9):,.0f}", "-", "-"]


def _row(table: list, *cells) -> None:
    """Print one row of the table (a Markdown line) and keep its cells for --json."""
    table.append([str(c) for c in cells])
    print("| " + " | ".join(table[-1]) + " |", flush=True)


def _bound_note(unknown: dict) -> str:
    """Which verdicts the starts stopped at the state bound leave unknown: a violation found before
    the bound still decides its property."""
    if not unknown["starts"]:
        return ""
    open_ = [f"{q} {unknown[q]}" for q in PROPERTY_NAMES if unknown[q]]
    if not open_:
        return f"; {unknown['starts']} starts stopped at the state bound, every verdict decided by violations found before it"
    decided = [q for q in PROPERTY_NAMES if not unknown[q]]
    return (f"; {unknown['starts']} starts stopped at the state bound, starts with the verdict unknown: "
            + ", ".join(open_) + (f"; {', '.join(decided)} decided for every start" if decided else ""))


def _ordinal(k: int) -> str:
    return f"{k}{'th' if 10 <= k % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10, 'th')}"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--only", action="append", default=[], help="N:M sweep to run (repeatable); default all")
    p.add_argument("--jobs", type=int, action="append", help="job counts for fast mode (default 1 and 2)")
    p.add_argument("--no-naive", action="store_true")
    p.add_argument("--no-shared", action="store_true", help="leave out the rows with summaries")
    p.add_argument("--no-joint", action="store_true", help="leave out the rows with a joint graph")
    p.add_argument("--spin", type=int, default=4, metavar="K", help="SPIN on the K largest starts per sweep (0: none)")
    p.add_argument("--json", metavar="FILE", type=Path,
                   help="also write the table as a result record for docs/results.md (bench/results_doc.py)")
    p.add_argument("--machine", metavar="NOTE", help="with --json: what else ran on the machine (cores and load are added)")
    p.add_argument("--check", action="append", default=[], metavar="N[:M]",
                   help="time the whole verify check --n N --ticks M --no-proofs --jobs 1 (N alone: with proofs, "
                        "default ticks) in a fresh process, instead of the sweeps (repeatable)")
    p.add_argument("--runs", type=int, default=3, help="with --check: runs of each command (default 3)")
    args = p.parse_args(argv)
    if args.check:
        try:
            [check_command(c) for c in args.check]
        except ValueError:
            p.error("--check takes N or N:M, e.g. 5:30")
        check_rows(args.check, args.runs)
        return 0
    started = time.time()
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        if not os.access(args.json.parent, os.W_OK):
            p.error(f"--json: cannot write in {args.json.parent}")
    try:
        sweeps = [tuple(map(int, s.split(":"))) for s in args.only] or list(SWEEPS)
    except ValueError:
        p.error("--only takes N:M, e.g. 5:30")
    jobs = args.jobs or [1, 2]
    alg = get_algorithm("paper")
    fast = ExploreSettings(alg)
    naive = ExploreSettings(alg, reduction="naive", cache=False)
    # numba compiles the kernel on its first use on a machine; do that in a throwaway process, so
    # that every timed run loads it from numba's cache as a user's process does
    timed(3, 9, fast, 1, shared=True)
    print("| " + " | ".join(COLUMNS) + " |")
    print("|" + "---|" * len(COLUMNS), flush=True)
    table: list[list[str]] = []

    def keep(done: int) -> None:
        """--json: the record so far, written again after every sweep (a stopped run keeps what finished)."""
        if not args.json:
            return
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        import results_doc

        command = shlex.join(["python", "bench/bench.py", *(sys.argv[1:] if argv is None else argv)])
        source = "measured by the command above" + ("" if done == len(sweeps) else
                                                     f"; stopped after {done} of its {len(sweeps)} sweeps")
        doc = results_doc.record("Explorer sweeps (`bench/bench.py`)", [command],
                                 [{"p": ABOUT}, {"table": {"columns": list(COLUMNS), "rows": table}}],
                                 machine=args.machine, source=source, started=started)
        results_doc.write_json(doc, args.json)

    for done, (n, m) in enumerate(sweeps):
        all_starts = starts_for("circle", n, m)
        stride = PLAIN_STRIDE.get((n, m), 1)
        plain = None if stride == 1 else all_starts[::stride]
        note = "" if stride == 1 else f" (every {_ordinal(stride)} start: {len(plain)} starts)"
        rows = [(f"fast, --jobs {j}{note}", timed(n, m, fast, j, plain)) for j in jobs]
        naive_rate = None
        if not args.no_naive:
            # Naive mode on every k-th start: the largest k whose sample has NAIVE_SAMPLE_STATES
            # states by the fast run's counts (the same as naive mode's).
            sizes = rows[0][1][5]
            # not the giant starts: naive mode would take hours on one of 6 @ 36's starts that stop at the state bound
            base = [p for p in (all_starts if plain is None else plain) if sizes[p] <= NAIVE_MAX_START]
            k = next(k for k in range(len(base), 0, -1)
                     if k == 1 or sum(sizes[p] for p in base[::k]) >= NAIVE_SAMPLE_STATES)
            sample = base[::k]
            ns, states, trans, secs, peak, _, _ = timed(n, m, naive, 1, sample)
            naive_rate = states / secs
            label = "naive" + ("" if len(sample) == len(all_starts) else f" ({len(sample)} starts: every {_ordinal(k)} of the {len(base)} "
                                                                      f"with at most {NAIVE_MAX_START:,} states)")
            _row(table, f"{n} @ {m}", ns, states, trans, label, f"{secs:.1f}", f"{naive_rate:,.0f}", f"{peak:.0f}", "1.0")
        for label, (ns, states, trans, secs, peak, _, unknown) in rows:
            label += _bound_note(unknown)
            rate = states / secs
            ratio = f"{rate / naive_rate:.1f}" if naive_rate else "-"
            _row(table, f"{n} @ {m}", ns, states, trans, label, f"{secs:.1f}", f"{rate:,.0f}", f"{peak:.0f}", ratio)
        if not args.no_shared:
            plain_states = rows[0][1][1] * len(all_starts) / rows[0][1][0]
            approx = "" if stride == 1 else "~"
            for j in SHARED_JOBS.get((n, m), jobs):
                ns, states, trans, secs, peak, _, unknown = timed(n, m, fast, j, shared=True)
                ratio = f"{approx}{plain_states / naive_rate / secs:.0f}" if naive_rate else "-"
                _row(table, f"{n} @ {m}", ns, states, trans, f"fast + summaries, --jobs {j} (plain: "
                     f"{approx}{plain_states:,.0f} states{_bound_note(unknown)})", f"{secs:.1f}", f"{states / secs:,.0f}",
                     f"{peak:.0f}", ratio)
        if not args.no_joint and (n, m) in JOINT:
            per_start, bound, budget = JOINT[(n, m)]
            cut = ExploreSettings(alg, max_states=per_start)
            ns, states, trans, secs, peak, _, unknown, jg = timed(n, m, cut, 2, shared=True, joint=(bound, budget))
            jnote = (f"; then {jg[0]} starts open after it in one joint graph of {jg[1]:,} states, {jg[2]:,} transitions"
                     f"{'' if jg[3] else ', stopped at its bound'}" if jg else "; no start left open")
            _row(table, f"{n} @ {m}", ns, states + (jg[1] if jg else 0), trans + (jg[2] if jg else 0), f"fast + summaries "
                 f"at {per_start:,} states per start + joint graph, --jobs 2{jnote}{_bound_note(unknown)}", f"{secs:.1f}",
                 "-", f"{peak:.0f}", "-")
        if args.spin > 0:
            sizes = rows[0][1][5]
            largest = sorted((p for p in sizes if sizes[p] <= SPIN_MAX_STATES), key=lambda p: (-sizes[p], p))
            row = spin_row(n, m, alg, largest[:args.spin])
            if row:
                _row(table, *row)
        keep(done + 1)
    if args.json:
        print(f"wrote {args.json}; python bench/results_doc.py renders docs/results.md", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
