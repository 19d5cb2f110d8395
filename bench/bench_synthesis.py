"""Benchmark of ``verify synthesize``: iterations, clauses, table entries and seconds per problem.

Usage: python bench/bench_synthesis.py [--grid N:M ...] [--joint N:M ...] [--timeout S] [--finer]
                                      [--scheduler async|ssync]
       python bench/bench_synthesis.py --ladder-table FILE [FILE ...] [--algorithms paper,repaired]
       python bench/bench_synthesis.py --share START [START ...] [--factor Q] [--timeout S]

For each ``--grid``, each class is decided jointly, then start by start where no
joint table exists (``synthesis.plan.decide``); for each ``--joint`` grid only the
joint problem of each class (n = 6 has thousands of starts: one problem per
start does not fit a benchmark).  One row per problem, then one summary row per
grid.  Default: --grid 3:12 --grid 4:16 --grid 5:20 --joint 6:24.

``--ladder-table``: the ``synthesis.json`` of one or more runs of ``verify synthesize --ladder K --json`` (of one
grid, e.g. its starts split over two processes) as the table of docs/synthesis.md: the seconds per rung, per
start its synthesis verdict on every rung, its group, and whether each algorithm of ``--algorithms`` solves it
on every rung (every property holds, ``verify.compare.solved``; explored here, one sweep per rung), then the
same per class.

``--share``: for each start of 4 @ 16 (given as ``0,1,7,8``), decided on 16 ticks and then scaled by Q (default
2) onto 16·Q ticks three times: alone, given the coarse run's clauses refined (``synthesis.transfer``), and with
the coarse table as the first one tried (``hint``): what sharing between rungs costs or saves.
"""

from __future__ import annotations

import argparse
import json
import time

from scheduler_explorer.sweeps.sweep import starts_for
from synthesis.cegar import Budget, Problem, synthesize
from synthesis.plan import Scope, classes_of, decide, verified


_SHORT = {"SOLVABLE": "S", "UNSOLVABLE": "U", "UNKNOWN": "?"}


def ladder_table(files: list[str], algorithms: list[str]) -> None:
    from scheduler_explorer.loops.settings import ExploreSettings
    from scheduler_explorer.sweeps.ladder import run_ladder
    from model.algorithms.registry import get_algorithm
    from verify.compare import solved

    docs = [json.load(open(f)) for f in files]
    n, m, K = docs[0]["n"], docs[0]["ticks"], docs[0]["ladder"]
    assert all((d["n"], d["ticks"], d["ladder"]) == (n, m, K) for d in docs), "one grid and one K"
    starts = sorted((s for d in docs for s in d["starts"]), key=lambda s: (s["class"], s["start"]))
    ticks = [k * m for k in range(1, K + 1)]
    print(f"n = {n}, {m} ticks, rungs {', '.join(map(str, ticks))}; chains: "
          + "; ".join(" -> ".join(map(str, c)) for c in docs[0]["chains"]))
    print()
    print("| rung (ticks) | problems | seconds | clauses shared from coarser rungs |")
    print("|---|---|---|---|")
    for k, t in enumerate(ticks):
        rs = [d["rungs"][k] for d in docs]
        print(f"| {t} | {sum(r['problems'] for r in rs)} | {sum(r['seconds'] for r in rs):.0f} | "
              f"{sum(r.get('shared_clauses', 0) for r in rs)} |")
    solved_by = {}
    for name in algorithms:
        lad = run_ladder(n, m, ExploreSettings(get_algorithm(name), "circle"), K, [tuple(s["start"]) for s in starts],
                         with_traces=False)
        solved_by[name] = {s.positions: "".join("S" if solved(r) else "-" for r in s.results) for s in lad.starts}
    print()
    head = " | ".join(f"synthesis {'/'.join(map(str, ticks))}" if a is None else f"{a} solves"
                      for a in [None] + algorithms)
    print(f"| class | start | {head} | group |")
    print("|---|---|" + "---|" * (len(algorithms) + 2))
    for s in starts:
        verdicts = "".join(_SHORT[r["verdict"]] for r in s["rungs"])
        since = f" from {s['since']}" if s["since"] is not None else ""
        cells = " | ".join([verdicts] + [solved_by[a][tuple(s["start"])] for a in algorithms])
        print(f"| {s['class']} | {','.join(map(str, s['start']))} | {cells} | {s['group']}{since} |")
    print()
    print(f"| class | starts | groups | synthesis S per rung | " + " | ".join(f"{a} solves per rung" for a in algorithms)
          + " |")
    print("|---|---|---|---|" + "---|" * len(algorithms))
    for cls in sorted({s["class"] for s in starts}):
        ss = [s for s in starts if s["class"] == cls]
        groups: dict[str, int] = {}
        for s in ss:
            groups[s["group"]] = groups.get(s["group"], 0) + 1
        syn = "/".join(str(sum(s["rungs"][k]["verdict"] == "SOLVABLE" for s in ss)) for k in range(K))
        algs = ["/".join(str(sum(solved_by[a][tuple(s["start"])][k] == "S" for s in ss)) for k in range(K))
                for a in algorithms]
        print(f"| {cls} | {len(ss)} | {', '.join(f'{g} {c}' for g, c in sorted(groups.items()))} | {syn} | "
              + " | ".join(algs) + " |")


def share(starts: list[str], q: int, timeout: float) -> None:
    from synthesis.ladder import scaled_choices
    from synthesis.transfer import refined

    print("| start | on 16 | on 16·Q ticks | with | verdict | iterations | clauses | explorations | states | seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for text in starts:
        s = tuple(int(x) for x in text.split(","))
        coarse = synthesize(Problem(len(s), 16, (s,), "coarse"), Budget(seconds=timeout))
        fine = tuple(q * x for x in s)
        for name, kw in (("nothing", {}), ("refined clauses", {"prior": refined(coarse.learned, q, len(s))}),
                         ("coarse table first", {"hint": scaled_choices(coarse.choices, q)})):
            t0 = time.perf_counter()
            r = synthesize(Problem(len(s), 16 * q, (fine,), "fine"), Budget(seconds=timeout), **kw)
            print(f"| {text} | {coarse.verdict} | {16 * q} | {name} | {r.verdict} | {r.iterations} | {r.new_clauses} | "
                  f"{r.explorations} | {r.states:,} | {time.perf_counter() - t0:.1f} |", flush=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grid", action="append", metavar="N:M", help="n robots on M ticks (repeatable)")
    p.add_argument("--joint", action="append", metavar="N:M", help="only each class jointly, n robots on M ticks")
    p.add_argument("--timeout", type=float, default=300.0, help="seconds per problem (default 300)")
    p.add_argument("--finer", action="store_true", help="also decide every start on twice the ticks")
    p.add_argument("--scheduler", default="async")
    p.add_argument("--ladder-table", nargs="+", metavar="FILE", help="synthesis.json of verify synthesize --ladder K")
    p.add_argument("--algorithms", default="paper,repaired", help="with --ladder-table: the algorithms explored")
    p.add_argument("--share", nargs="+", metavar="START", help="starts of 4 @ 16: what sharing between rungs does")
    p.add_argument("--factor", type=int, default=2, help="with --share: the rung's factor")
    args = p.parse_args()
    if args.share:
        share(args.share, args.factor, args.timeout)
        return
    if args.ladder_table:
        ladder_table(args.ladder_table, [a for a in args.algorithms.split(",") if a])
        return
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
