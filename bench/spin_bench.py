"""Benchmark: SPIN on the exported model of every start of a sweep (or a sample).

For each start: explore without symmetry reduction (the tables and the
reference counts), export, compile and search with SPIN (the trails of
violated properties are translated and replayed unless --no-trails), and
compare with the explorer.  Prints one row per sweep:

    n  m  scheduler  starts  agree  SPIN states  explorer states  wall s  export s  compile s  search s

``export`` is the Python side (exploration, tables, expected counts, trails),
``compile`` is spin -a plus gcc, ``search`` is pan.  Starts are checked by
--jobs threads (each start's compile and search are subprocesses).

    python bench/spin_bench.py --n 4 --ticks 16
    python bench/spin_bench.py --n 5 --ticks 20 --sample 40 --jobs 2
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import time
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from model.algorithms.options import parse_option_args  # noqa: E402
from model.algorithms.registry import get_algorithm  # noqa: E402
from scheduler_explorer.loops.explorer import ExploreSettings  # noqa: E402
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec  # noqa: E402
from scheduler_explorer.spin.promela import build_model  # noqa: E402
from scheduler_explorer.spin.spin import crosscheck, require_tools  # noqa: E402
from scheduler_explorer.sweeps.sweep import starts_for  # noqa: E402


def sample_starts(starts, k: int | None, seed: int):
    if k is None or k >= len(starts):
        return list(starts)
    return sorted(random.Random(seed).sample(list(starts), k))


def check_start(ticks, pos, settings, oracle, trails):
    t0 = time.perf_counter()
    model = build_model(ticks, pos, settings, oracle=oracle)
    c = crosscheck(model, trails=trails)
    wall = time.perf_counter() - t0
    return pos, c, wall


def run(n, ticks, settings, sample=None, seed=0, jobs=1, trails=True, domain="circle", progress=None, starts=None):
    """Check the starts (``starts``, or a sample of all); returns (results, wall seconds), results [(positions, CrossCheck, seconds)]."""
    require_tools()
    starts = sample_starts(starts_for(domain, n, ticks), sample, seed) if starts is None else list(starts)
    oracle = CachedOracle(settings.algorithm, DomainSpec(domain, ticks))  # shared: decisions per configuration
    t0 = time.perf_counter()
    results = []
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for k, r in enumerate(pool.map(lambda p: check_start(ticks, p, settings, oracle, trails), starts)):
            results.append(r)
            if progress:
                progress(k + 1, len(starts), r)
    return results, time.perf_counter() - t0


HEADER = (f"{'n':>2} {'m':>3} {'scheduler':<9} {'starts':>6} {'agree':>6} {'SPIN states':>11} {'explorer':>9} "
          f"{'wall s':>7} {'export s':>8} {'compile s':>9} {'search s':>8}")


def row(n, ticks, settings, results, wall) -> str:
    spin_states = sum(c.spin.states for _, c, _ in results)
    expl_states = sum(c.model.exploration.n_states for _, c, _ in results)
    agree = sum(1 for _, c, _ in results if c.agree)
    comp = sum(c.spin.compile_seconds for _, c, _ in results)
    search = sum(c.spin.search_seconds for _, c, _ in results)
    export = sum(w for _, _, w in results) - comp - search
    return (f"{n:>2} {ticks:>3} {settings.scheduler:<9} {len(results):>6} {agree:>6} {spin_states:>11} {expl_states:>9} "
            f"{wall:>7.1f} {export:>8.1f} {comp:>9.1f} {search:>8.2f}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, action="append", help="robots (repeatable; default 3 and 4 with --ticks 4n)")
    p.add_argument("--ticks", type=int, action="append", help="ticks, one per --n (default 4n)")
    p.add_argument("--scheduler", default="async", choices=("async", "ssync", "fsync"))
    p.add_argument("--rigid", action="store_true")
    p.add_argument("--delta", type=int, default=1)
    p.add_argument("--algorithm", default="paper")
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE")
    p.add_argument("--sample", type=int, help="check this many starts, drawn with --seed (default: every start)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--no-trails", action="store_true", help="skip translating and replaying SPIN's trails")
    args = p.parse_args(argv)
    ns = args.n or [3, 4]
    ms = args.ticks or [4 * n for n in ns]
    if len(ms) != len(ns):
        p.error("give one --ticks per --n")
    alg = get_algorithm(args.algorithm, parse_option_args(args.option))
    settings = ExploreSettings(alg, "circle", args.scheduler, args.rigid, args.delta, "none")
    print(HEADER)
    status = 0
    for n, m in zip(ns, ms):
        results, wall = run(n, m, settings, args.sample, args.seed, args.jobs, not args.no_trails)
        print(row(n, m, settings, results, wall), flush=True)
        for pos, c, _ in results:
            if not c.agree:
                status = 1
                print(f"   {pos}: " + "; ".join(c.mismatches), flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
