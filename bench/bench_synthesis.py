"""Benchmark of ``verify synthesize``: iterations, clauses, table entries and seconds per problem.

Usage: python bench/bench_synthesis.py [--grid N:M ...] [--joint N:M ...] [--timeout S] [--finer]
                                      [--scheduler async|ssync]

For each ``--grid``, each class is decided jointly, then start by start where no
joint table exists (``synthesis.plan.decide``); for each ``--joint`` grid only the
joint problem of each class (n = 6 has thousands of starts: one problem per
start does not fit a benchmark).  One row per problem, then one summary row per
grid.  Default: --grid 3:12 --grid 4:16 --grid 5:20 --joint 6:24.
"""

from __future__ import annotations

import argparse
import time

from scheduler_explorer.sweeps.sweep import starts_for
from synthesis.cegar import Budget, Problem, synthesize
from synthesis.plan import Scope, classes_of, decide, verified


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grid", action="append", metavar="N:M", help="n robots on M ticks (repeatable)")
    p.add_argument("--joint", action="append", metavar="N:M", help="only each class jointly, n robots on M ticks")
    p.add_argument("--timeout", type=float, default=300.0, help="seconds per problem (default 300)")
    p.add_argument("--finer", action="store_true", help="also decide every start on twice the ticks")
    p.add_argument("--scheduler", default="async")
    args = p.parse_args()
    if not args.grid and not args.joint:
        args.grid, args.joint = ["3:12", "4:16", "5:20"], ["6:24"]
    grids = [tuple(int(x) for x in g.split(":")) for g in args.grid or []]
    print("| n | ticks | scope | starts | verdict | iterations | clauses | table entries | explorations | states | seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    summary = []
    for n, m in grids:
        t0 = time.perf_counter()
        d = decide(Scope(n, m, tuple(starts_for("circle", n, m)), args.scheduler, finer=args.finer),
                   Budget(seconds=args.timeout))
        for r in d.results:
            clauses = len(r.clauses) if r.verdict == "UNSOLVABLE" else r.new_clauses
            print(f"| {n} | {r.problem.ticks} | {r.problem.scope} | {len(r.problem.starts)} | {r.verdict} | "
                  f"{r.iterations} | {clauses} | {len(r.choices)} | {r.explorations} | {r.states:,} | "
                  f"{r.seconds:.2f} |", flush=True)
        counts: dict[str, int] = {}
        for v in d.starts:
            counts[str(v.verdict)] = counts.get(str(v.verdict), 0) + 1
        summary.append((n, m, len(d.starts), counts, time.perf_counter() - t0))
    for n, m in (tuple(int(x) for x in g.split(":")) for g in args.joint or []):
        t0 = time.perf_counter()
        counts = {}
        for cls, starts in classes_of(starts_for("circle", n, m), m).items():
            r = synthesize(Problem(n, m, tuple(starts), f"class {cls}", args.scheduler), Budget(seconds=args.timeout))
            r = verified(r)
            clauses = len(r.clauses) if r.verdict == "UNSOLVABLE" else r.new_clauses
            print(f"| {n} | {m} | {r.problem.scope} | {len(starts)} | {r.verdict} | {r.iterations} | {clauses} | "
                  f"{len(r.choices)} | {r.explorations} | {r.states:,} | {r.seconds:.2f} |", flush=True)
            counts[f"{cls} {r.verdict}"] = len(starts)
        summary.append((n, m, sum(counts.values()), counts, time.perf_counter() - t0))
    print()
    print("| n | ticks | starts | verdicts | seconds |")
    print("|---|---|---|---|---|")
    for n, m, k, counts, secs in summary:
        print(f"| {n} | {m} | {k} | {', '.join(f'{w} {c}' for w, c in sorted(counts.items()))} | {secs:.1f} |")


if __name__ == "__main__":
    main()
