"""Benchmark of the symbolic explorer on the real circle (docs/continuous.md): states, pieces, time, memory.

Run: python bench/bench_continuous.py [--n3] [--n4] [--seconds S]
  --n3  every start of 3 robots as one region (the simplex of gaps), decision pieces computed once
  --n4  the seven I1'' starts of 4 @ 16 whose min_sum holds on 16 ticks and fails on 32, each searched
        until its first min_sum violation, whose witness is re-executed exactly
Wall times are upper bounds on a shared machine.
"""

from __future__ import annotations

import argparse
import sys
import time
import resource

from model.algorithms.registry import get_algorithm
from scheduler_explorer.symbolic_verdicts import all_starts, decide, gaps_of, point_region

N4_STARTS = ((0, 1, 2, 4), (0, 1, 2, 5), (0, 1, 2, 6), (0, 1, 3, 12), (0, 1, 3, 13), (0, 1, 4, 12), (0, 3, 6, 10))


def line(label, res, seconds, peak) -> str:
    st = res.stats
    verdicts = " ".join(f"{k}={v}" for k, v in res.verdicts.items())
    wit = "; ".join(f"{k}: {len(w.steps)} steps, delta <= {w.delta}, replayed {w.replayed}" for k, w in res.witnesses.items())
    return (f"{label}: {'fixpoint' if res.search.complete else 'stopped'} states={st['states']} "
            f"look_pieces={st['look_pieces']} subsumed={st['subsumed']} checks={st['checks']} "
            f"time={seconds:.1f}s max_rss={peak / 2**20:.0f}MiB | {verdicts} | {wit}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n3", action="store_true")
    ap.add_argument("--n4", action="store_true")
    ap.add_argument("--seconds", type=float, default=3600)
    a = ap.parse_args(argv)
    alg = get_algorithm("paper")
    jobs = []
    if a.n3 or not a.n4:
        jobs.append(("3: every start", 3, all_starts(3), "global", ()))
    if a.n4 or not a.n3:
        for s in N4_STARTS:
            jobs.append((f"4: {','.join(map(str, s))} @ 16", 4, point_region(4, gaps_of(16, s)), None, ("min_sum",)))
    for label, n, region, table, stop_on in jobs:
        t = time.perf_counter()
        res = decide(alg, n, region, label, max_states=20_000, seconds=a.seconds, table=table, stop_on=stop_on)
        dt = time.perf_counter() - t
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # the process's peak so far
        if table == "global":
            label += f" (pieces: {res.stats.get('table_pieces')})"
        print(line(label, res, dt, peak), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
