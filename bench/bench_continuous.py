"""Benchmark of the symbolic explorer on the real circle (docs/continuous.md): states, pieces, time, memory.

Run: python bench/bench_continuous.py [--n3] [--n4] [--hold START ...] [--seconds S]
  --n3    every start of 3 robots, region by region (``symbolic_regions``: the simplex of gaps up to rotation
          and reflection, cut by the start decisions' pieces), each region searched to its fixpoint; one line
          per region and a total (states and Look pieces summed, the split's own time included)
  --n4    the seven I1'' starts of 4 @ 16 whose min_sum holds on 16 ticks and fails on 32, each searched
          until it has both a min_sum violation and a deadlock (or the bound); every witness re-executed
  --hold  4 @ 16 starts (comma-separated ticks) searched towards their fixpoint, bounded by --seconds
With no option: --n3 and --n4.  Each job runs in a fresh process, so its peak memory is its own.
Wall times are upper bounds on a shared machine.
"""

from __future__ import annotations

import argparse
import multiprocessing
import resource
import sys
import time

N4_STARTS = ((0, 1, 2, 4), (0, 1, 2, 5), (0, 1, 2, 6), (0, 1, 3, 12), (0, 1, 3, 13), (0, 1, 4, 12), (0, 3, 6, 10))


def line(label, res, seconds, peak) -> str:
    st = res.stats
    verdicts = " ".join(f"{k}={v}" for k, v in res.verdicts.items())
    wit = "; ".join(f"{k}: {len(w.steps)} steps, delta <= {w.delta}, replayed {w.replayed}"
                    for k, w in res.witnesses.items())
    return (f"{label}: {'fixpoint' if res.search.complete else 'stopped'} states={st['states']} "
            f"look_pieces={st['look_pieces']} subsumed={st['subsumed']} checks={st['checks']} "
            f"time={seconds:.1f}s max_rss={peak / 2**20:.0f}MiB look_cycle={res.search.look_cycle()} "
            f"| {verdicts} | {wit}")


def job(spec) -> str:
    """One measurement, in its own process (peak memory is the process's)."""
    from model.algorithms.registry import get_algorithm
    from scheduler_explorer.symbolic.symbolic_verdicts import decide, gaps_of, point_region

    label, n, start, seconds, stop_all = spec
    if start is None:
        return regions_job(label, n, seconds)
    region = point_region(n, gaps_of(16, start))
    t = time.perf_counter()
    try:
        res = decide(get_algorithm("paper"), n, region, label, max_states=20_000, seconds=seconds, stop_all=stop_all)
    except AssertionError as e:  # a witness that does not replay: a defect of the search, reported as such
        return f"{label}: DEFECT after {time.perf_counter() - t:.1f}s: {e}"
    dt = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return line(label, res, dt, peak)


def regions_job(label, n, seconds) -> str:
    from model.algorithms.registry import get_algorithm
    from scheduler_explorer.symbolic.symbolic_regions import combine, decide_regions, region_text, split
    from scheduler_explorer.symbolic.symbolic_verdicts import PROPS

    t = time.perf_counter()
    regions = split(n)
    t_split = time.perf_counter() - t
    lines = [f"{label}: {len(regions)} regions up to rotation and reflection, split in {t_split:.1f}s"]
    rvs = decide_regions(get_algorithm("paper"), n, seconds, 20_000, regions=regions)
    for k, rv in enumerate(rvs, 1):
        lines.append("  " + line(f"region {k} (dim {rv.region.dimension}) {region_text(rv.region.poly, n)}",
                                 rv.result, rv.seconds, 0).replace(" max_rss=0MiB", ""))
    dt = time.perf_counter() - t
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    tot = {k: sum(rv.result.stats[k] for rv in rvs) for k in ("states", "look_pieces", "subsumed", "checks")}
    verdicts = " ".join(f"{p}={combine(rv.verdicts[p] for rv in rvs)}" for p in PROPS)
    fix = sum(rv.result.search.complete for rv in rvs)
    cyc = sum(rv.result.search.complete and rv.result.search.look_cycle() for rv in rvs)
    lines.append(f"{label} total: {fix}/{len(rvs)} fixpoints states={tot['states']} look_pieces={tot['look_pieces']} "
                 f"subsumed={tot['subsumed']} checks={tot['checks']} time={dt:.1f}s max_rss={peak / 2**20:.0f}MiB "
                 f"look_cycles={cyc} | {verdicts}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n3", action="store_true")
    ap.add_argument("--n4", action="store_true")
    ap.add_argument("--hold", nargs="*", default=[], metavar="START")
    ap.add_argument("--seconds", type=float, default=3600, help="bound per job")
    a = ap.parse_args(argv)
    jobs = []
    if a.n3 or not (a.n4 or a.hold):
        jobs.append(("3: every start", 3, None, a.seconds, ()))  # seconds: per region
    if a.n4 or not (a.n3 or a.hold):
        for s in N4_STARTS:
            jobs.append((f"4: {','.join(map(str, s))} @ 16", 4, s, a.seconds, ("min_sum", "terminates")))
    for h in a.hold:
        s = tuple(int(x) for x in h.split(","))
        jobs.append((f"4: {h} @ 16", 4, s, a.seconds, ()))
    ctx = multiprocessing.get_context("spawn")
    for spec in jobs:
        with ctx.Pool(1) as pool:
            print(pool.apply(job, (spec,)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
