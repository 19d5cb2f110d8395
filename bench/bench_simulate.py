"""Benchmark of ``verify simulate``: complete runs per minute on one core, per strategy.

Usage: python bench/bench_simulate.py [--grid N:M ...] [--runs R] [--seed S] [--algorithm NAME]
                                      [--findings FILE.json]

For each grid, R runs of every strategy from every start of n robots on M ticks (one start class
each, ``all_rings``), in this one process; a fresh decision cache per grid, so the figures include
computing every decision the runs meet.  One row per strategy, then one for all.  Default:
--grid 4:16 --runs 20 (72 starts, 7,200 runs).  ``--findings`` also writes, per grid and start, the
runs that violate each property (docs/simulator.md reports such a sweep).
"""

from __future__ import annotations

import argparse
import json
import time

from model.algorithms.real import RealDecisions
from model.algorithms.registry import get_algorithm
from model.geometry import all_rings
from scheduler_explorer.simulation import simulator
from scheduler_explorer.simulation.adversary import STRATEGIES


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grid", action="append", metavar="N:M", help="n robots on M ticks (repeatable)")
    p.add_argument("--runs", type=int, default=20, help="runs per start and strategy (default 20)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--algorithm", default="paper")
    p.add_argument("--findings", metavar="FILE.json", help="write the violations found per start")
    args = p.parse_args()
    findings: dict = {}
    alg = get_algorithm(args.algorithm)
    print("| n | ticks | strategy | starts | runs | steps | seconds | runs per minute | steps per second |")
    print("|---|---|---|---|---|---|---|---|---|")
    for g in args.grid or ["4:16"]:
        n, m = (int(x) for x in g.split(":"))
        starts = all_rings(n, m)
        shared = RealDecisions(alg)
        total = [0, 0, 0.0]
        for strategy in STRATEGIES:
            settings = simulator.SimSettings((strategy,), args.runs, args.seed)
            runs = steps = 0
            t0 = time.process_time()
            for ring in starts:
                rep = simulator.simulate(alg, ring.positions, m, settings, decisions=shared)
                mine = findings.setdefault(f"{n}:{m}", {}).setdefault(",".join(map(str, ring.positions)), {})
                for prop, k in rep.counts.items():
                    mine.setdefault(prop, {})[strategy] = k
                runs += rep.runs
                steps += rep.steps
            dt = time.process_time() - t0
            total = [total[0] + runs, total[1] + steps, total[2] + dt]
            print(f"| {n} | {m} | {strategy} | {len(starts)} | {runs} | {steps} | {dt:.1f} | {60 * runs / dt:,.0f} | "
                  f"{steps / dt:,.0f} |")
        runs, steps, dt = total
        print(f"| {n} | {m} | all | {len(starts)} | {runs} | {steps} | {dt:.1f} | {60 * runs / dt:,.0f} | "
              f"{steps / dt:,.0f} |")
    if args.findings:
        with open(args.findings, "w", encoding="utf-8") as f:
            json.dump({"runs_per_start_and_strategy": args.runs, "seed": args.seed, "algorithm": alg.name,
                       "violations": findings}, f, indent=1)


if __name__ == "__main__":
    main()
