"""Every start of 6 robots on 36 ticks, decided (a script, not a test; issue 18, item 2).

    python bench/bench_636.py --spill /var/tmp               # 6 @ 36 (docs/results.md): every start decided
    python bench/bench_636.py --per-start 50000 --joint 20000000 --only 2000   # a short look
    python bench/bench_636.py --stage1 s1.pickle --spill /var/tmp --joint 200000000   # stage 1 kept for reruns

Two stages (``run_sweep``, then ``sweep.decide_jointly``):

1. the sweep with summaries (``run_sweep(shared=True)``), each start bounded by ``--per-start``
   states, on ``--jobs`` worker processes: it decides min_sum, target_invariance and terminates for
   every start, and collision_free and reaches_optimum for all but the starts whose runs break
   min_sum and wander (and the starts that reach them);
2. the starts it leaves open, all in one joint graph (``scheduler_explorer/joint_graphs/joint.py``: states up to
   all 72 isometries of the ring) on the compact store (``scheduler_explorer/joint_graphs/joint_compact.py``,
   about 66 bytes per state), at most ``--joint`` states, in this process; at δ = 0 (a robot may be
   stopped before its first tick: ``joint.stops_anytime``, the same verdicts of collision_free,
   min_sum and reaches_optimum in fewer states) unless ``--exact-stops``; after stage 1's workers have
   ended (``sweep.decide_jointly``), so their memory is free for it.  ``--spill DIR``: the forward edges
   go to disk while they are reversed (``joint_compact``: about 72 bytes per state must stay in memory,
   not 120).

``--stage1 FILE`` keeps stage 1's result in FILE (a pickle, written if FILE does not exist, read if it
does and was written for the same --n, --ticks, --per-start and --only), so that stage 2 can be run
again with another bound without stage 1's minutes.

It prints the verdict counts per property, the states of each stage (the largest start of the
sweep, the joint graph's states and transitions), the wall time of each stage and the peak resident
memory of this process (the joint graph) and of the largest worker.
"""

from __future__ import annotations

import argparse
import os
import pickle
import resource
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from model.algorithms.registry import get_algorithm  # noqa: E402
from model.verdicts import Verdict  # noqa: E402
from scheduler_explorer.loops.explorer import ExploreSettings  # noqa: E402
from scheduler_explorer.sweeps.parallel import make_mapper  # noqa: E402
from scheduler_explorer.domain.properties import PROPERTY_NAMES  # noqa: E402
from scheduler_explorer.sweeps.sweep import decide_jointly, run_sweep, starts_for  # noqa: E402

PER_START = 250_000  # states per start of the sweep with summaries (stage 1)
JOINT_BOUND = 250_000_000  # states of the joint graph (stage 2); 6 @ 36 is complete at 63,827,752 (δ = 0), about 7.5 GiB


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
    p.add_argument("--stage1", metavar="FILE", help="stage 1's result: read from FILE if it exists, else written there")
    p.add_argument("--spill", metavar="DIR", help="a directory for the forward edges while they are reversed")
    args = p.parse_args(argv)
    from scheduler_explorer.sweeps.warm_up import COMPILE_NOTICE, warm_up

    # compiled (or loaded) before any clock runs, the joint graphs' functions too: never a silent compile
    warm_up(lambda: print(COMPILE_NOTICE, file=sys.stderr, flush=True), joint=True)
    settings = ExploreSettings(get_algorithm("paper"), max_states=args.per_start)
    starts = starts_for("circle", args.n, args.ticks)
    if args.only:
        starts = starts[::args.only]
    t0 = time.perf_counter()
    made_for = (args.n, args.ticks, args.per_start, args.only)  # what stage 1's result depends on
    if args.stage1 and os.path.exists(args.stage1):
        with open(args.stage1, "rb") as f:
            r, t_sweep, was = pickle.load(f)
        if was != made_for:
            print(f"bench_636: {args.stage1} holds stage 1 for --n, --ticks, --per-start, --only = {was}, "
                  f"not {made_for}", file=sys.stderr)
            return 2
        print(f"stage 1 read from {os.path.basename(args.stage1)} (its time is the run's that wrote it)")
    else:
        last = [t0]

        def progress(done, total, _result):
            now = time.perf_counter()
            if now - last[0] >= 60 or done == total:
                last[0] = now
                print(f"  stage 1: {done:,}/{total:,} starts, {now - t0:.0f} s", file=sys.stderr, flush=True)

        with make_mapper(args.jobs) as mp:
            r = run_sweep(args.n, args.ticks, settings, mapper=mp.map, with_traces=False, starts=starts, shared=True,
                          progress=progress)
        t_sweep = time.perf_counter() - t0
        if args.stage1:
            with open(args.stage1, "wb") as f:
                pickle.dump((r, t_sweep, made_for), f, protocol=pickle.HIGHEST_PROTOCOL)
    print(f"{args.n} @ {args.ticks}: {len(r.starts):,} starts; stage 1 (summaries, {args.per_start:,} states per start, "
          f"--jobs {args.jobs}): {r.total_states:,} states, largest start {max(s.states for s in r.starts):,}, "
          f"{sum(1 for s in r.starts if not s.complete):,} starts stopped at the bound, {t_sweep:.0f} s", flush=True)
    stats: dict = {}
    t1 = time.perf_counter()
    decide_jointly(r, settings, args.joint, args.root_budget, args.store, not args.exact_stops, stats=stats,
                   spill=args.spill)
    t2 = time.perf_counter()
    if r.joint is not None:
        opened, states, transitions, complete = r.joint
        print(f"stage 2 (joint graph, {args.store} store, {'delta as the sweep' if args.exact_stops else 'delta 0'}, "
              f"bound {args.joint:,}): {opened:,} open starts, {states:,} states, "
              f"{transitions:,} transitions, {'complete' if complete else 'cut by the bound'}, {t2 - t1:.0f} s")
        roots = stats.get("roots", [])
        if roots:
            grew = sorted(((b - a, p) for (_, a, _), (p, b, _) in zip([((), 0, True)] + roots, roots)), reverse=True)
            print(f"  roots explored: {len(roots):,} of {opened:,} ({sum(ok for *_, ok in roots):,} to their end); "
                  f"the most new states: " + ", ".join(f"{p} {d:,}" for d, p in grew[:5]))
            last = roots[-1]
            if not last[2]:
                print(f"  cut in root {last[0]}, at {last[1]:,} states in all")
    else:
        print("stage 2: no start left open")
    print(f"wall {t2 - t0:.0f} s; peak resident: this process {_mib(resource.RUSAGE_SELF):,.0f} MiB, "
          f"largest worker {_mib(resource.RUSAGE_CHILDREN):,.0f} MiB")
    for q in PROPERTY_NAMES:
        c = Counter(s.verdict(q) for s in r.starts)
        print(f"  {q}: " + ", ".join(f"{v.word} {c[v]:,}" for v in Verdict if c[v]))
    left = [s.positions for s in r.starts if any(v is Verdict.UNKNOWN for _, v in s.verdicts)]
    print(f"starts with a verdict unknown: {len(left):,}" + (f" (first: {left[:5]})" if left else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
