"""Explore every start of a given n and tick count, and aggregate.

A sweep is a list of independent per-start explorations, so it parallelises
by starts: ``run_sweep`` takes a ``map`` function (built-in ``map`` for one
process, a process pool's or a Dask client's for more) and the results are
identical whatever it is, because every start is explored the same way and
results are sorted by start.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field

from model.algorithms.registry import Algorithm, get_algorithm
from model.algorithms.table import table_from_json
from model.classes import class_of
from model.costs import d_star
from model.errors import InputError
from model.geometry import Ring, all_rings, all_segments
from model.verdicts import Verdict
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start, make_oracle
from scheduler_explorer.domain.off_grid import NOT_TRACKED
from scheduler_explorer.loops.settings import choose_loop, requested_loop, summaries_supported
from scheduler_explorer.domain.properties import PROPERTY_NAMES


@dataclass(frozen=True)
class StartResult:
    """What a sweep keeps of one exploration (plain data, picklable)."""

    positions: tuple[int, ...]
    cls: str
    states: int
    transitions: int
    complete: bool
    verdicts: tuple[tuple[str, Verdict], ...]
    traces: tuple[tuple[str, dict], ...] = ()
    summary: tuple[int, int, int, int] | None = None  # with summaries (``run_sweep(shared=True)``) only
    joint: bool = False  # its unknown verdicts of joint.JOINT_PROPERTIES given to the joint graph (``run_sweep(joint=...)``)
    off_grid: str | None = None  # ``OffGridState.reason()``: a Look off the grid made its verdicts UNKNOWN

    def verdict(self, prop: str) -> Verdict:
        return dict(self.verdicts)[prop]


@dataclass
class SweepResult:
    settings: dict
    ticks: int
    n: int
    starts: list[StartResult] = field(default_factory=list)
    interrupted: bool = False
    shared: bool = False  # explored with summaries (``run_sweep(shared=True)``): verdicts only
    joint: tuple[int, int, int, bool] | None = None  # (starts, states, transitions, complete) of the joint graph

    @property
    def total_states(self) -> int:
        return sum(s.states for s in self.starts)

    @property
    def total_transitions(self) -> int:
        return sum(s.transitions for s in self.starts)

    def violating(self, prop: str) -> list[StartResult]:
        return [s for s in self.starts if s.verdict(prop) == Verdict.REFUTED]

    def counts(self) -> dict[str, int]:
        return {p: len(self.violating(p)) for p in PROPERTY_NAMES}

    def counts_by_class(self) -> dict[str, dict[str, int]]:
        out: dict[str, dict[str, int]] = {}
        for s in self.starts:
            row = out.setdefault(s.cls, {"starts": 0, **{p: 0 for p in PROPERTY_NAMES}})
            row["starts"] += 1
            for p in PROPERTY_NAMES:
                if s.verdict(p) == Verdict.REFUTED:
                    row[p] += 1
        return dict(sorted(out.items()))


def starts_for(domain: str, n: int, ticks: int) -> list[tuple[int, ...]]:
    if domain == "circle":
        return [r.positions for r in all_rings(n, ticks)]
    return [s.positions for s in all_segments(n, ticks)]


def settings_key(s: ExploreSettings) -> dict:
    d = {f: getattr(s, f) for f in ("domain", "scheduler", "rigid", "delta", "reduction", "cache", "max_states")}
    d["algorithm"] = s.algorithm.name
    d["options"] = dict(s.algorithm.options)
    if s.algorithm.table is not None:  # the decisions travel with the task: a worker need not see the file
        d["table"] = s.algorithm.table.to_json()
    return d


def settings_from_key(d: dict) -> ExploreSettings:
    if "table" in d:
        alg = Algorithm(d["algorithm"], (), table_from_json(d["table"]))
    else:
        alg = get_algorithm(d["algorithm"], d["options"])
    return ExploreSettings(alg, d["domain"], d["scheduler"], d["rigid"], d["delta"], d["reduction"], d["cache"], d["max_states"])


# The compiled kernel costs seconds of compiling on a machine's first run and a fraction of a second
# of loading in every process that uses it, while on small sweeps the pure-Python loop is about as
# fast: `python bench/bench.py --only 5:20 --jobs 1 --no-naive --no-shared --no-joint --spin 0` under
# MINSUM_KERNEL=python and under MINSUM_KERNEL=numba measures the two loops on verify check --n 5's
# sweep.  So each worker explores its first PYTHON_BUDGET states in Python; a start that outgrows what
# is left is explored again by the kernel, which then takes every later start.  The loops give
# identical results (tests/test_parallel.py).
PYTHON_BUDGET = 50_000


@dataclass(frozen=True)
class KernelNote:
    """What ``run_sweep`` passes to ``progress`` in place of a start's result just before the first compiled
    exploration of this process: numba then compiles the kernel (seconds, on a machine's first run) or
    loads it from its cache, and no start finishes meanwhile."""

    text: str = "starting the compiled kernel: numba compiles it on a machine's first run (seconds), then loads it"


# (process id, callback) of the running sweep: a forked pool worker inherits it but must not call it,
# since the callback belongs to the parent, whose streams the worker does not share.
_KERNEL_HOOK: tuple[int, object] | None = None


def _swap_kernel_hook(hook):
    global _KERNEL_HOOK
    before, _KERNEL_HOOK = _KERNEL_HOOK, hook
    return before


def kernel_compiled() -> bool:
    """Whether this process has run the compiled kernel already (without numba there is nothing to compile)."""
    from scheduler_explorer.loops import kernel
    return bool(getattr(kernel.k_explore, "signatures", True))


def _before_kernel() -> None:
    hook = _KERNEL_HOOK
    if hook is not None and hook[0] == os.getpid() and not kernel_compiled():
        hook[1]()


class _Worker:
    """Explores starts for one settings/ticks, keeping its decision cache between starts."""

    def __init__(self, key: dict, ticks: int, with_traces: bool):
        self.settings = settings_from_key(key)
        self.ticks = ticks
        self.with_traces = with_traces
        self.loop = key.get("loop", "auto")
        self.oracle = make_oracle(self.settings, ticks)
        self.compiled = choose_loop(self.settings, key.get("n", 3), ticks, self.loop) == "numba"
        adaptive = self.loop == "auto" and self.compiled
        self.python_left = PYTHON_BUDGET if adaptive else 0
        self.sweep = None  # the shared sweep whose summaries ``summaries`` holds
        self.summaries = None  # a ``summaries.SummaryTable``, made on the first shared task
        self.learned = 0  # how many of them (a sweep's list only ever grows)

    def learn(self, sweep, summaries) -> None:
        """Register the summaries of this sweep not seen yet; those of an earlier sweep are dropped,
        so what a start can use depends on its sweep alone."""
        from scheduler_explorer.loops.summaries import SummaryTable

        if self.summaries is None:
            self.summaries = SummaryTable()
        if sweep != self.sweep:
            self.summaries.clear()
            self.sweep, self.learned = sweep, 0
        for sm in summaries[self.learned:]:
            self.summaries.add(sm)
        self.learned = len(summaries)

    def _explore(self, positions, summarise=False):
        if summarise:
            # its own summary comes back with the next layer's task (``learn``): within a layer it is of no use
            if self.compiled:
                _before_kernel()
            return explore_start(self.ticks, positions, self.settings, oracle=self.oracle, loop=self.loop,
                                 summaries=self.summaries)
        if self.python_left > 0:
            limit = self.python_left
            e = explore_start(self.ticks, positions, self.settings, oracle=self.oracle, loop="python", limit=limit)
            self.python_left -= e.n_states
            if e.complete or limit >= self.settings.max_states:
                return e
        if self.compiled:
            _before_kernel()
        return explore_start(self.ticks, positions, self.settings, oracle=self.oracle, loop=self.loop)

    def __call__(self, positions, summarise=False) -> StartResult:
        e = self._explore(positions, summarise)
        cls = class_of(Ring(self.ticks, positions)) if self.settings.domain == "circle" else "segment"
        traces = ()
        if self.with_traces:
            traces = tuple((p, t) for p in PROPERTY_NAMES if (t := e.trace(p)) is not None)
        return StartResult(tuple(positions), cls, e.n_states, e.n_transitions, e.complete,
                           tuple(e.verdicts().items()), traces, e.summary,
                           off_grid=None if e.off_grid is None else e.off_grid.reason())


_WORKERS: dict = {}


def worker_for(key: dict, ticks: int, with_traces: bool) -> _Worker:
    """This process's worker for (settings key, ticks, with_traces)."""
    wk = (repr(sorted(key.items())), ticks, with_traces)
    w = _WORKERS.get(wk)
    if w is None:
        # One cache per worker process: the decision cache is what makes sweeps fast.
        _WORKERS.clear()
        w = _WORKERS[wk] = _Worker(key, ticks, with_traces)
    return w


def explore_one(args) -> StartResult:
    """Top-level (picklable) entry for worker processes: (settings_key, ticks, positions, with_traces)."""
    key, ticks, positions, with_traces = args
    return worker_for(key, ticks, with_traces)(positions)


def explore_shared(args) -> list[StartResult]:
    """Top-level entry of a sweep with summaries: (settings_key, ticks, starts, sweep id, summaries of smaller D*)."""
    key, ticks, starts, sweep, summaries = args
    w = worker_for(key, ticks, False)
    w.learn(sweep, summaries)
    return [w(p, summarise=True) for p in starts]


def run_sweep(n: int, ticks: int, settings: ExploreSettings, mapper=map, with_traces: bool = True,
              progress=None, starts=None, shared: bool = False, loop: str | None = None,
              joint: int | None = None, joint_root_budget: int | None = None,
              joint_store: str = "graph", joint_stops_anytime: bool = False) -> SweepResult:
    """Explore every start (or ``starts``); ``progress(done, total, result)`` is called after each, and with
    a ``KernelNote`` for ``result`` before this process first runs the compiled kernel.

    ``shared``: explore the starts in increasing D* and let each use the summaries of the starts
    explored before it (``explorer``'s "summaries of explored starts").  The same verdicts where
    the explorations are complete, far fewer states; no traces.  Circle sweeps on the compiled
    kernel only; otherwise it is ignored (``SweepResult.shared`` says which).  ``loop``: as
    ``explorer.explore_with``'s (the results are the same).

    ``joint`` (a state bound; circle sweeps on the compiled kernel): the starts with a verdict of
    ``joint.JOINT_PROPERTIES`` (collision_free, min_sum, terminates, reaches_optimum) left unknown
    by the state bound are explored once more, all together in one joint graph of at most ``joint``
    states (``scheduler_explorer.joint_graphs.joint``), which decides what it can of those unknown verdicts
    (``StartResult.joint``; ``SweepResult.joint``: its size).  Nothing else changes.  The
    open starts go in by increasing states of their own exploration, each at most
    ``joint_root_budget`` new states (``joint.explore_joint``'s ``root_budget``).  ``joint_store``:
    "graph" (``joint.explore_joint``) or "compact" (``joint_compact.explore_joint_compact``: the same
    graph and verdicts in about a quarter of the memory).  ``joint_stops_anytime``: the joint graph at
    δ = 0 where δ = 1 (``joint.stops_anytime``: the same verdicts of collision_free, min_sum and
    reaches_optimum, terminates only refuted by a deadlock, in fewer states).
    """
    _check_joint_store(joint_store)  # refused before the sweep, not after it
    starts = starts_for(settings.domain, n, ticks) if starts is None else starts
    result = SweepResult(settings_key(settings), ticks, n)
    key = dict(result.settings, loop=requested_loop(loop), n=n)  # what a worker needs besides the settings
    result.shared = shared and summaries_supported(settings, loop)
    tasks = _shared_tasks(ticks, starts) if result.shared else [[(key, ticks, p, with_traces) for p in starts]]
    summaries: list = []  # of the layers done, in a fixed order: workers learn only what is new
    sweep = f"{os.getpid()}-{time.time_ns()}"
    before = _swap_kernel_hook(None if progress is None else
                               (os.getpid(), lambda: progress(len(result.starts), len(starts), KernelNote())))
    found = None
    try:
        for layer in tasks:
            if result.shared:
                frozen = tuple(summaries)
                found = (r for rs in mapper(explore_shared, [(key, ticks, ch, sweep, frozen) for ch in layer]) for r in rs)
            else:
                found = mapper(explore_one, layer)
            got = []
            for r in found:
                got.append(r)
                result.starts.append(r)
                if progress is not None:
                    progress(len(result.starts), len(starts), r)
            summaries += [r.summary for r in sorted(got, key=lambda r: r.positions) if r.summary is not None]
    except KeyboardInterrupt:
        result.interrupted = True
        if hasattr(found, "close"):  # a pool's stream: closing it tells the pool to end its workers, not wait for them
            found.close()
    finally:
        _swap_kernel_hook(before)
    result.starts.sort(key=lambda s: s.positions)
    if (result.shared or joint) and any(s.off_grid for s in result.starts):
        raise InputError(NOT_TRACKED)
    if joint and not result.interrupted and summaries_supported(settings, loop):
        decide_jointly(result, settings, joint, joint_root_budget, joint_store, joint_stops_anytime, loop=loop)
    return result


def decide_jointly(result: SweepResult, settings: ExploreSettings, bound: int, root_budget: int | None = None,
                   store: str = "graph", stops_anytime: bool = False, loop: str | None = None,
                   stats: dict | None = None, spill: str | None = None) -> None:
    """``run_sweep``'s ``joint``, in this process (with its worker's decision cache), on a sweep's ``result``
    (changed in place): the starts it left open, in one joint graph.  Callable after the sweep, once its
    workers are gone and their memory is free.  ``stats`` and ``spill``: the compact store's
    (``joint_compact.explore_joint_compact``)."""
    from dataclasses import replace

    from scheduler_explorer.joint_graphs import joint as J
    _check_joint_store(store)
    if not summaries_supported(settings, loop):
        raise InputError("a joint graph needs a circle sweep on the compiled kernel")
    oracle = worker_for(dict(result.settings, loop=requested_loop(loop), n=result.n), result.ticks, False).oracle
    if store == "compact":
        from scheduler_explorer.joint_graphs.joint_compact import explore_joint_compact

        def explore(*args):
            return explore_joint_compact(*args, stats=stats, spill=spill)
    else:
        explore = J.explore_joint

    open_ = [k for k, s in enumerate(result.starts) if any(s.verdict(p) == Verdict.UNKNOWN for p in J.JOINT_PROPERTIES)]
    if not open_:
        return
    open_.sort(key=lambda k: (result.starts[k].states, result.starts[k].positions))
    joint_settings = replace(settings, max_states=bound)
    if stops_anytime:
        joint_settings = J.stops_anytime(joint_settings)
    found = explore(result.ticks, [result.starts[k].positions for k in open_], joint_settings, oracle, root_budget)
    if oracle.saw_off_grid:
        raise InputError(NOT_TRACKED)
    for k in open_:
        s = result.starts[k]
        got = dict(found.verdicts[s.positions])
        verdicts = tuple((p, got[p] if v == Verdict.UNKNOWN and p in got else v) for p, v in s.verdicts)
        result.starts[k] = replace(s, verdicts=verdicts, joint=True)
    result.joint = (len(open_), found.states, found.transitions, found.complete)


JOINT_STORES = ("graph", "compact")  # run_sweep's joint_store: joint.explore_joint, joint_compact's


def _check_joint_store(store: str) -> None:
    if store not in JOINT_STORES:
        raise InputError(f"unknown joint store '{store}' (known: {', '.join(JOINT_STORES)})")
SHARED_CHUNKS = 8  # tasks per D* layer of a shared sweep (each carries the summaries so far)


def _shared_tasks(ticks, starts) -> list[list[list]]:
    """The starts by D* layer, each layer in SHARED_CHUNKS interleaved chunks."""
    layers: dict[int, list] = {}
    for p in starts:
        layers.setdefault(d_star(Ring(ticks, p)), []).append(p)
    return [[ps[i::SHARED_CHUNKS] for i in range(min(SHARED_CHUNKS, len(ps)))] for _, ps in sorted(layers.items())]
