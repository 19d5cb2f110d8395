"""Every start of 6 robots on 36 ticks, decided (a script, not a test; issue 18, item 2).

    nice -n 10 python bench/bench_636.py                     # the run of README's 6 @ 36 paragraph
    python bench/bench_636.py --per-start 50000 --joint 20000000 --only 2000   # a short look

Two stages, one ``run_sweep`` call:

1. the sweep with summaries (``run_sweep(shared=True)``), each start bounded by ``--per-start``
   states, on ``--jobs`` worker processes: it decides min_sum, target_invariance and terminates for
   every start, and collision_free and reaches_optimum for all but the starts whose runs break
   min_sum and wander (and the starts that reach them);
2. the starts it leaves open, all in one joint graph (``scheduler_explorer/joint.py``: states up to
   all 72 isometries of the ring) on the compact store (``scheduler_explorer/joint_compact.py``,
   about 66 bytes per state), at most ``--joint`` states, in this process; at δ = 0 (a robot may be
   stopped before its first tick: ``joint.stops_anytime``, the same verdicts of collision_free,
   min_sum and reaches_optimum in fewer states) unless ``--exact-stops``.

It prints the verdict counts per property, the states of each stage (the largest start of the
sweep, the joint graph's states and transitions), the wall time of each stage and the peak resident
memory of this process (the joint graph) and of the largest worker.
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from model.algorithms.registry import get_algorithm  # noqa: E402
from scheduler_explorer.explorer import ExploreSettings  # noqa: E402
from scheduler_explorer.parallel import make_mapper  # noqa: E402
from scheduler_explorer.properties import PROPERTY_NAMES  # noqa: E402
from scheduler_explorer.sweep import run_sweep, starts_for  # noqa: E402

PER_START = 250_000  # states per start of the sweep with summaries (stage 1)
JOINT_BOUND = 250_000_000  # states of the joint graph (stage 2): about 16 GiB on the compact store


def _mib(who) -> float:
    return resource.getrusage(who).ru_maxrss / 1024.0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=6)
    p.add_argument("--ticks", type=int, default=36)
    p.add_argument("--per-start", type=int, default=PER_START, help=f"state bound per start of stage 1 (default {PER_START:,})")
    p.add_argument("--joint", type=int, default=JOINT_BOUND, help=f"state bound of the joint graph (default {JOINT_BOUND:,})")
    p.add_argument("--root-budget", type=int, default=None, help="new states per open start in the joint graph (default: no limit)")
    p.add_argument("--store", choices=("compact", "graph"), default="compact", help="the joint graph's store")
    p.add_argument("--exact-stops", action="store_true",
                   help="the joint graph at the sweep's delta (default: delta 0, joint.stops_anytime)")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--only", type=int, default=None, metavar="K", help="every K-th start only (a short look)")
    args = p.parse_args(argv)
    settings = ExploreSettings(get_algorithm("paper"), max_states=args.per_start)
    starts = starts_for("circle", args.n, args.ticks)
    if args.only:
        starts = starts[::args.only]
    marks = {}

    def progress(done, total, _result):
        if done == total and "sweep" not in marks:
            marks["sweep"] = time.perf_counter()

    t0 = time.perf_counter()
    with make_mapper(args.jobs) as mp:
        r = run_sweep(args.n, args.ticks, settings, mapper=mp.map, with_traces=False, starts=starts, shared=True,
                      progress=progress, joint=args.joint, joint_root_budget=args.root_budget, joint_store=args.store,
                      joint_stops_anytime=not args.exact_stops)
    t1 = time.perf_counter()
    t_sweep = marks.get("sweep", t1) - t0
    print(f"{args.n} @ {args.ticks}: {len(r.starts):,} starts; stage 1 (summaries, {args.per_start:,} states per start, "
          f"--jobs {args.jobs}): {r.total_states:,} states, largest start {max(s.states for s in r.starts):,}, "
          f"{sum(1 for s in r.starts if not s.complete):,} starts stopped at the bound, {t_sweep:.0f} s")
    if r.joint is not None:
        opened, states, transitions, complete = r.joint
        print(f"stage 2 (joint graph, {args.store} store, {'delta as the sweep' if args.exact_stops else 'delta 0'}, "
              f"bound {args.joint:,}): {opened:,} open starts, {states:,} states, "
              f"{transitions:,} transitions, {'complete' if complete else 'cut by the bound'}, {t1 - t0 - t_sweep:.0f} s")
    else:
        print("stage 2: no start left open")
    print(f"wall {t1 - t0:.0f} s; peak resident: this process {_mib(resource.RUSAGE_SELF):,.0f} MiB, "
          f"largest worker {_mib(resource.RUSAGE_CHILDREN):,.0f} MiB")
    for q in PROPERTY_NAMES:
        c = Counter(str(s.verdict(q)) for s in r.starts)
        print(f"  {q}: " + ", ".join(f"{v} {c[v]:,}" for v in ("holds", "violated", "unknown") if c[v]))
    left = [s.positions for s in r.starts if any(str(v) == "unknown" for _, v in s.verdicts)]
    print(f"starts with a verdict unknown: {len(left):,}" + (f" (first: {left[:5]})" if left else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
