"""Benchmark of the exhaustive sweeps (a script, not a test).

    python bench/bench.py                 # every sweep below, fast mode with --jobs 1 and 2, plus naive mode
    python bench/bench.py --only 5:30 --jobs 2

For each sweep it prints starts, reduced states, transitions, wall time,
states per second and peak memory (max resident set size of the process
tree, from getrusage), and the speed-up of fast mode over the deliberately
naive mode (no decision cache, canonical form by all 2m isometries, one
process) measured in the same invocation.  On the big sweeps naive mode runs
on a fixed sample of starts (every k-th) and its rate is compared per state.
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from model.algorithms.registry import get_algorithm  # noqa: E402
from scheduler_explorer.explorer import ExploreSettings  # noqa: E402
from scheduler_explorer.parallel import make_mapper  # noqa: E402
from scheduler_explorer.sweep import run_sweep, starts_for  # noqa: E402

SWEEPS = ((5, 20), (5, 30), (6, 24), (6, 36), (7, 28))
NAIVE_SAMPLE_STATES = 10_000  # naive mode stops sampling once it has seen about this many states


def peak_mib() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, kids) / 1024.0


def timed(n, m, settings, jobs, starts=None):
    t = time.perf_counter()
    with make_mapper(jobs) as mp:
        r = run_sweep(n, m, settings, mapper=mp.map, with_traces=False, starts=starts)
    return r, time.perf_counter() - t


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--only", action="append", default=[], help="N:M sweep to run (repeatable); default all")
    p.add_argument("--jobs", type=int, action="append", help="job counts for fast mode (default 1 and 2)")
    p.add_argument("--no-naive", action="store_true")
    args = p.parse_args(argv)
    sweeps = [tuple(map(int, s.split(":"))) for s in args.only] or list(SWEEPS)
    jobs = args.jobs or [1, 2]
    alg = get_algorithm("paper")
    fast = ExploreSettings(alg)
    naive = ExploreSettings(alg, reduction="naive", cache=False)
    print("| sweep | starts | reduced states | transitions | mode | wall s | states/s | peak MiB | speed-up vs naive |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n, m in sweeps:
        all_starts = starts_for("circle", n, m)
        rows = []
        for j in jobs:
            r, secs = timed(n, m, fast, j)
            rows.append((f"fast, --jobs {j}", r, secs))
        naive_rate = None
        if not args.no_naive:
            # Naive mode on every k-th start, k chosen from the fast run's states per start.
            per_start = max(1.0, rows[0][1].total_states / len(all_starts))
            k = max(1, int(len(all_starts) * per_start / NAIVE_SAMPLE_STATES))
            sample = all_starts[::k]
            r, secs = timed(n, m, naive, 1, sample)
            naive_rate = r.total_states / secs
            label = "naive" + ("" if k == 1 else f" (every {k}th start: {len(sample)} starts)")
            print(f"| {n} @ {m} | {len(sample)} | {r.total_states} | {r.total_transitions} | {label} | {secs:.1f} | "
                  f"{naive_rate:,.0f} | {peak_mib():.0f} | 1.0 |")
        for label, r, secs in rows:
            rate = r.total_states / secs
            ratio = f"{rate / naive_rate:.1f}" if naive_rate else "-"
            print(f"| {n} @ {m} | {len(r.starts)} | {r.total_states} | {r.total_transitions} | {label} | {secs:.1f} | "
                  f"{rate:,.0f} | {peak_mib():.0f} | {ratio} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
