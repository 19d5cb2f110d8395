"""Benchmark: the sweep of n = 8 at 32 ticks on a Dask cluster (issue 18, item 4); a script, not a test.

    python bench/bench_dask.py                        # k = 1, 2 and 4 workers, every 200th start
    python bench/bench_dask.py --workers 2 --stride 1000
    python bench/bench_dask.py --stride 1             # every start: many hours on a 2-core machine
    python bench/bench_dask.py --shared --workers 2   # every start, with summaries of explored starts
    python bench/bench_dask.py --workers 2 --stride 1 --max-states 1000000 --table-file t.pickle   # end to end

For each k it starts a scheduler (``dask scheduler``) and k workers (``dask worker ADDRESS --nworkers 1
--nthreads 1``), separate processes that stand in for k machines and join through the scheduler's address,
waits until all k have joined, and runs the sweep through ``make_mapper(backend="dask", address=ADDRESS)``,
connecting by address as it would to a real cluster.  Then it stops the workers and the scheduler.

The whole sweep has 165,288 starts; one start takes about 0.1 to 0.3 s on average on this machine, and
most of that is the few starts (about one in 170) that run into the state bound, so all of it would take
many hours.  By default it runs a fixed subset: every STRIDE-th start of ``starts_for("circle", 8, 32)``
(canonical starts in lexicographic order), from the first.  Totals for all starts are then the subset's
times STRIDE, printed as extrapolations (marked ~); the subset is systematic, not random, so it is the
same on every run.

First, a cluster of as many workers as cores computes the algorithm's decisions for the classes of all
165,288 starts (about 470 CPU seconds here), once, as the whole sweep needs; every run then gets that table
before exploring.  The subset's runs visit the classes of many other starts: with a table of the subset's
classes only (``--table subset``), every worker computes those again by itself, so the CPU time grows with
k and the speed-up measures that duplication, not the cluster.  The extrapolation to all starts is the
table once plus the subset's exploration STRIDE times.

A probe first runs a fixed piece of the sweep (and a pure arithmetic loop) once alone and twice at once:
how much a second process adds on this machine, whatever Dask does.

It reports per k: starts, reduced states, the starts that hit the state bound (their unfound violations
are UNKNOWN, never HOLDS), wall time of the decision table of all classes and of the whole sweep, the
speed-up over one worker, and the peak resident memory (getrusage maxrss) of every worker process and of
this one (the client, which merges the decision table).  The results must be identical for every k.

A k larger than the cores runs oversubscribed: the workers then share the cores (and the scheduler and
the client share them too), so the speed-up stops growing at the core count.
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import resource
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model.algorithms.registry import get_algorithm  # noqa: E402
from model.verdicts import Verdict  # noqa: E402
from scheduler_explorer.loops.explorer import ExploreSettings  # noqa: E402
from scheduler_explorer.sweeps.parallel import make_mapper  # noqa: E402
from scheduler_explorer.sweeps.sweep import run_sweep, starts_for  # noqa: E402

N, TICKS = 8, 32
WORKER_COUNTS = (1, 2, 4)
STRIDE = 200
JOIN_TIMEOUT = 120  # seconds for the scheduler to start and the workers to join


def usage() -> tuple[float, float]:
    """This process's peak resident set in MiB (Linux reports kilobytes) and its CPU seconds so far."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_maxrss / 1024, r.ru_utime + r.ru_stime


class Cluster:
    """A scheduler and k worker processes on this machine, joined by address; stopped on exit."""

    def __init__(self, k: int, workdir: str):
        self.k, self.workdir = k, workdir
        self.procs: list[subprocess.Popen] = []
        self.address = None

    def _start(self, *argv) -> subprocess.Popen:
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
        log = open(os.path.join(self.workdir, f"process-{len(self.procs)}.log"), "w")
        p = subprocess.Popen([sys.executable, "-m", "dask", *argv], cwd=self.workdir, env=env,
                             stdout=log, stderr=subprocess.STDOUT)
        log.close()
        self.procs.append(p)
        return p

    def __enter__(self):
        from dask.distributed import Client

        info = os.path.join(self.workdir, "scheduler.json")
        self._start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", info)
        deadline = time.monotonic() + JOIN_TIMEOUT
        while not os.path.exists(info) or not os.path.getsize(info):
            if time.monotonic() > deadline or self.procs[0].poll() is not None:
                raise RuntimeError(f"the scheduler did not start (see {self.workdir})")
            time.sleep(0.2)
        time.sleep(0.2)  # the file is written whole once it is non-empty, but give it its newline
        with open(info) as f:
            self.address = json.load(f)["address"]
        for i in range(self.k):
            self._start("worker", self.address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                        "--name", f"machine-{i + 1}", "--local-directory", self.workdir)
        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(self.k, timeout=JOIN_TIMEOUT)
        return self

    def worker_usage(self) -> dict[str, tuple[float, float]]:
        """Peak resident MiB and CPU seconds of each worker process, by worker name."""
        from dask.distributed import Client

        with Client(self.address, timeout="30s") as c:
            names = {a: w.get("name", a) for a, w in c.scheduler_info()["workers"].items()}
            return {str(names[a]): v for a, v in sorted(c.run(usage).items())}

    def __exit__(self, *exc):
        for p in reversed(self.procs):  # workers first, the scheduler last
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        return False


def class_table(settings, n: int, ticks: int, everything):
    """The decisions of every class, computed once by a cluster of as many workers as cores: (table, wall s,
    worker CPU s)."""
    from scheduler_explorer.sweeps.parallel import _cpu_seconds
    from scheduler_explorer.loops.settings import requested_loop
    from scheduler_explorer.sweeps.sweep import settings_key

    key = dict(settings_key(settings), loop=requested_loop(None), n=n)  # as run_sweep keys its tasks
    with tempfile.TemporaryDirectory(prefix="bench-dask-") as workdir, Cluster(os.cpu_count() or 1, workdir) as c:
        with make_mapper(1, "dask", c.address) as mp:
            t0 = time.perf_counter()
            table = mp.class_table(key, ticks, True, everything)
            return table, time.perf_counter() - t0, sum(mp.client.run(_cpu_seconds).values())


def run_one(k: int, n: int, ticks: int, settings, starts, quiet: bool, table=None, shared: bool = False) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-dask-") as workdir, Cluster(k, workdir) as cluster:
        t0 = time.perf_counter()
        last = [t0]

        def progress(done, total, r):
            now = time.perf_counter()
            if not quiet and (now - last[0] > 30 or done == total):
                last[0] = now
                print(f"  k={k}: {done}/{total} starts, {now - t0:.0f} s", file=sys.stderr, flush=True)

        with make_mapper(1, "dask", cluster.address, table=table) as mp:
            result = run_sweep(n, ticks, settings, mapper=mp.map, with_traces=not shared, starts=starts,
                               progress=progress, shared=shared)
            stats = dict(mp.stats)
        wall = time.perf_counter() - t0
        used = cluster.worker_usage()
        load = os.getloadavg()[0]
    verdicts = Counter(v for s in result.starts for _, v in s.verdicts)
    per_property = Counter((p, Verdict(v).word) for s in result.starts for p, v in s.verdicts)
    return {
        "workers": k, "starts": len(result.starts), "states": result.total_states,
        "transitions": result.total_transitions,
        "bound_hit": sum(not s.complete for s in result.starts),
        "verdicts": {Verdict(v).word: c for v, c in sorted(verdicts.items())},
        "per_property": per_property,
        "table_classes": stats.get("classes"), "table_s": stats.get("table_seconds", 0.0),
        "table_cpu_s": stats.get("table_cpu_seconds", 0.0), "wall_s": wall,
        "worker_peak_mib": {w: u[0] for w, u in used.items()}, "worker_cpu_s": sum(u[1] for u in used.values()),
        "client_peak_mib": usage()[0], "load": load,
        "fingerprint": [(s.positions, s.states, s.transitions, s.complete, s.verdicts) for s in result.starts],
    }


PROBE_STRIDE = 2000  # the probe's own subset: every 2000th start (83 starts), a few seconds of CPU
_PROBE_SWEEP = (
    "import resource, sys\n"
    "sys.path.insert(0, sys.argv[1])\n"
    "from model.algorithms.registry import get_algorithm\n"
    "from scheduler_explorer.loops.explorer import ExploreSettings\n"
    "from scheduler_explorer.sweeps.sweep import run_sweep, starts_for\n"
    "starts = starts_for('circle', 8, 32)[::int(sys.argv[2])]\n"
    "r0 = resource.getrusage(resource.RUSAGE_SELF)\n"
    "run_sweep(8, 32, ExploreSettings(get_algorithm('paper')), starts=starts, with_traces=False)\n"
    "r1 = resource.getrusage(resource.RUSAGE_SELF)\n"
    "print(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)\n"
)
# integer arithmetic only: no memory traffic, so a slowdown here is two processes sharing one core's pipeline
_PROBE_ALU = "import time\nt = time.process_time()\nx = 0\nfor i in range(30_000_000):\n    x ^= i * 7\nprint(time.process_time() - t)\n"


def core_probe() -> dict[str, tuple[float, float]]:
    """How much work two processes get done at once on this machine, against one alone: for the sweep's own
    workload and for pure arithmetic, the CPU seconds of one copy alone and of the slower of two concurrent
    copies.  A second worker adds ``2 * alone / together - 1`` of a worker; on a machine whose two cores are
    one physical core's hyperthreads (a VM cannot tell from lscpu), that is well below 1."""
    out = {}
    for name, argv in (("sweep", ["-c", _PROBE_SWEEP, str(ROOT), str(PROBE_STRIDE)]), ("arithmetic", ["-c", _PROBE_ALU])):
        _copies(argv, 1)  # numba's cache and the page cache warm, so neither measurement pays for them
        out[name] = (_copies(argv, 1), _copies(argv, 2))
    return out


def _copies(argv: list[str], copies: int) -> float:
    """Run ``copies`` copies of ``python ARGV`` at once; the largest CPU seconds one of them prints."""
    procs = [subprocess.Popen([sys.executable, *argv], stdout=subprocess.PIPE, text=True) for _ in range(copies)]
    return max(float(p.communicate()[0]) for p in procs)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=N, help=f"robots (default {N}; smaller ones for a quick try)")
    ap.add_argument("--ticks", type=int, default=TICKS, help=f"ticks (default {TICKS})")
    ap.add_argument("--workers", type=int, nargs="+", default=list(WORKER_COUNTS), help="worker counts k to run")
    ap.add_argument("--stride", type=int, default=STRIDE, help="every STRIDE-th start (1: all of them)")
    ap.add_argument("--max-states", type=int, help="state bound per start (default: the explorer's)")
    ap.add_argument("--quiet", action="store_true", help="no progress on stderr")
    ap.add_argument("--table", choices=("all", "subset"), default="all",
                    help="the decision table every run gets before exploring: of all classes, computed once, as the "
                         "whole sweep needs (default), or of the subset's starts only, by each run (each worker then "
                         "computes the classes its runs visit again by itself, so the CPU time grows with k)")
    ap.add_argument("--shared", action="store_true",
                    help="every start (no stride), with the summaries of explored starts (run_sweep(shared=True): "
                         "verdicts only, no traces): the whole sweep end to end")
    ap.add_argument("--no-probe", action="store_true", help="skip the probe of how two processes share this machine")
    ap.add_argument("--table-file", metavar="FILE",
                    help="keep the decision table of all classes in FILE (a pickle): computed and written if FILE does "
                         "not exist, read from it if it does (its settings are checked as any table's)")
    args = ap.parse_args(argv)

    from scheduler_explorer.sweeps.warm_up import COMPILE_NOTICE, warm_up

    # compiled (or loaded) here, before any clock runs: the workers then load it from numba's cache
    warm_up(lambda: print(COMPILE_NOTICE, file=sys.stderr, flush=True))
    settings = ExploreSettings(get_algorithm("paper"))
    if args.max_states:
        settings = ExploreSettings(settings.algorithm, max_states=args.max_states)
    everything = starts_for("circle", args.n, args.ticks)
    if args.shared:  # summaries need the starts of smaller D* explored first: a subset would lose them
        args.stride, args.table = 1, "subset"
    starts = everything[::args.stride]
    which = ("every start, with summaries of explored starts (verdicts only)" if args.shared else
             f"every {args.stride}th, {len(starts):,} starts; decision table of "
             f"{'all classes' if args.table == 'all' else 'the subset only'}")
    print(f"n = {args.n} at {args.ticks} ticks: {len(everything):,} starts; this run: {which}; "
          f"state bound {settings.max_states:,}; {os.cpu_count()} cores")
    if not args.no_probe:
        for name, (alone, together) in core_probe().items():
            print(f"two processes at once ({name}): {alone:.2f} CPU s alone, {together:.2f} CPU s each together: "
                  f"a second process adds {2 * alone / together - 1:.2f} of one")
    table, t_wall, t_cpu = None, 0.0, 0.0  # the table of all classes, and what it cost (in the totals once)
    if args.table == "all" and args.table_file and os.path.exists(args.table_file):
        with open(args.table_file, "rb") as f:
            table, t_wall, t_cpu = pickle.load(f)
        print(f"decision table read from {os.path.basename(args.table_file)} (as computed then:)")
    elif args.table == "all":
        table, t_wall, t_cpu = class_table(settings, args.n, args.ticks, everything)
        if args.table_file:
            with open(args.table_file, "wb") as f:
                pickle.dump((table, t_wall, t_cpu), f, protocol=pickle.HIGHEST_PROTOCOL)
    if args.table == "all":
        print(f"decision table of all {len(table.facts):,} classes: {t_wall:.1f} s wall on {os.cpu_count()} workers, "
              f"{t_cpu:.1f} s of worker CPU (computed once; every run below gets it before exploring)")
    rows = []
    for k in args.workers:
        rows.append(run_one(k, args.n, args.ticks, settings, starts, args.quiet, table, args.shared))
    one = next((r["wall_s"] for r in rows if r["workers"] == 1), None)  # the speed-ups are over k = 1

    def whole(r, field):
        """All starts: the subset's exploration times STRIDE (a table of all classes, computed once above, is
        counted there; a table of the subset's classes is part of the exploration's clock and scales too)."""
        return (r[field] - (r["table_s"] if field == "wall_s" else r["table_cpu_s"])) * args.stride

    ex = " (extrapolated: times the stride)" if args.stride > 1 else ""
    one_x = next((r["wall_s"] - r["table_s"] for r in rows if r["workers"] == 1), None)
    print(f"\n{'k':>2} {'starts':>7} {'states':>11} {'at bound':>8} {'table s':>8} {'explore s':>9} {'wall s':>8} "
          f"{'speed-up':>8} {'explore speed-up':>16} {'worker CPU s':>12} {'worker peak MiB':>15} {'client MiB':>10} "
          f"{'load':>5}   all starts{ex}")
    for r in rows:
        speed = f"{one / r['wall_s']:.2f}" if one else "-"
        x = r["wall_s"] - r["table_s"]
        xspeed = f"{one_x / x:.2f}" if one_x else "-"
        print(f"{r['workers']:>2} {r['starts']:>7,} {r['states']:>11,} {r['bound_hit']:>8} {r['table_s']:>8.1f} "
              f"{x:>9.1f} {r['wall_s']:>8.1f} {speed:>8} {xspeed:>16} {r['worker_cpu_s']:>12.1f} {max(r['worker_peak_mib'].values()):>15,.0f} "
              f"{r['client_peak_mib']:>10,.0f} {r['load']:>5.1f}   {'~' if ex else ''}{(whole(r, 'wall_s') + t_wall) / 3600:.2f} h wall, "
              f"{'~' if ex else ''}{(whole(r, 'worker_cpu_s') + t_cpu) / 3600:.2f} h of worker CPU")
    for r in rows:
        print(f"k={r['workers']}: verdicts {r['verdicts']}; worker peaks (MiB) "
              + ", ".join(f"{w} {v:,.0f}" for w, v in r["worker_peak_mib"].items()))
    if rows:
        counts = rows[0]["per_property"]
        for prop in dict.fromkeys(p for p, _ in counts):
            print(f"  {prop}: " + ", ".join(f"{w} {counts[prop, w]:,}" for w in sorted({w for q, w in counts if q == prop})))
    same = all(r["fingerprint"] == rows[0]["fingerprint"] for r in rows)
    print(f"identical results for every k: {'yes' if same else 'NO'}")
    print("load: the 1-minute load average of this machine at the end of each run (other work included)")
    if ex and rows:
        r = rows[0]
        print(f"extrapolated to all {len(everything):,} starts (times {args.stride}): ~{r['states'] * args.stride:,} "
              f"states, ~{r['bound_hit'] * args.stride:,} starts at the state bound (UNKNOWN where no violation was found)")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
