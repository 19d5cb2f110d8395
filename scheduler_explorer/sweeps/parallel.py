"""Parallel ``map`` for sweeps: a local process pool or a Dask cluster.

``make_mapper(jobs, backend, address)`` returns a context manager whose
``map(fn, iterable)`` yields ``fn(x)`` for every ``x``, in completion order
(``run_sweep`` sorts the results by start, so the order does not matter)::

    with make_mapper(2) as mp:
        result = run_sweep(6, 24, settings, mapper=mp.map)

Both backends send the work in small chunks (a sweep's starts differ by
orders of magnitude in size, so big chunks would leave a worker idle), and
every worker process keeps its decision cache between chunks
(``sweep._WORKERS``).  Results are identical to ``jobs=1``: every start is
explored the same way, whatever process explores it.

Sweeps get one more thing.  When ``fn`` is ``sweep.explore_one``, the
mapper first computes the algorithm's decisions and D* for the classes of
all the starts in parallel (each class once, in some worker), merges them,
and gives the whole table to every worker before the exploration starts.
Without it each worker would recompute the decisions of most classes
itself (a start's executions visit configurations of many classes), and
that computation is a large share of a sweep once the exploration is
compiled.  The table is only a cache: a worker that misses a class
computes it as it would anyway, so results cannot depend on it.

Backends:

* ``"process"``: ``concurrent.futures.ProcessPoolExecutor`` with ``jobs``
  processes (``fork`` where available, so workers inherit the table).
* ``"dask"``: ``dask.distributed.Client(address)`` for a running scheduler,
  or, with ``address=None``, a ``LocalCluster`` of worker processes with one
  thread each (2 workers, or ``jobs`` when larger); the table is
  broadcast with ``Client.scatter`` as one pickle (``Whole``), and a sweep's settings (which hold a
  whole decision table for ``table:FILE``) go to each worker once, not
  with every task.  Each result is released as soon as it is received, so
  a sweep of 165,288 starts (8 @ 32) does not pile its results up in the
  workers' memory; ``stats`` says how many classes the table had, how
  long it took and the workers' CPU seconds up to then (bench/bench_dask.py).

Why Dask and not Ray: Dask's distributed scheduler is pure Python and
installs from PyPI with pip alone (``dask[distributed]``, the optional
``distributed`` dependency), with no native daemon, object store or
dashboard to start; ``LocalCluster`` gives real worker processes on one
machine, which is what the tests use, and the same code talks to a remote
cluster by address.  Ray is heavier (a native runtime, a large wheel, a
shared-memory object store, its own process supervisor) for a workload that
is just a map of independent, CPU-bound, picklable tasks.
"""

from __future__ import annotations

import itertools
import multiprocessing
import os
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass

from model.errors import InputError

BACKENDS = ("process", "dask")

# The decision table a worker got from the mapper (installed into its oracle
# by ``_install``); in a forked pool it is inherited from the parent.
_TABLE: dict | None = None
_INSTALLED: set = set()


def make_mapper(jobs: int = 1, backend: str = "process", address: str | None = None, chunksize: int | None = None,
                table: ClassTable | None = None):
    """A context manager with ``map(fn, iterable)``; see the module docstring.  ``table`` (Dask only): a
    decision table computed before (``DaskMapper.class_table``), broadcast instead of one of the sweep's own
    starts; a sweep of a subset of starts visits the classes of many others, which each worker would
    otherwise compute again by itself."""
    if jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {jobs}")
    if backend not in BACKENDS:
        raise InputError(f"unknown backend '{backend}' (known: {', '.join(BACKENDS)})")
    if backend == "dask":
        return DaskMapper(jobs, address, chunksize, table)
    if table is not None:
        raise InputError("a precomputed decision table is for the dask backend (a process pool shares its own by fork)")
    if jobs == 1:
        return SerialMapper()
    return ProcessMapper(jobs, chunksize)


def ignore_sigint():
    """Pool initializer: workers leave Ctrl-C to the parent, which stops and reports what finished."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def end_pool(pool: ProcessPoolExecutor, cancel: bool) -> None:
    """Shut a pool down; after Ctrl-C (``cancel``) end its workers instead of waiting for them."""
    if not cancel:
        pool.shutdown(wait=True, cancel_futures=True)
        return
    # No future of a pool whose workers are ended is cancelled first: Python 3.11's pool, finding them
    # gone, sets an error on every pending future, and a cancelled one kills its manager thread with a
    # traceback on stderr (InvalidStateError).
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        proc.terminate()
    pool.shutdown(wait=False)


def _fresh_worker():
    """Pool initializer: ignore Ctrl-C, and forget decision caches a forked worker inherited from the parent."""
    from scheduler_explorer.sweeps import sweep
    ignore_sigint()
    sweep._WORKERS.clear()
    _INSTALLED.clear()


# --- what the workers run -------------------------------------------------------


def _is_sweep_task(fn) -> bool:
    from scheduler_explorer.sweeps import sweep
    return fn is sweep.explore_one


def _worker(key: dict, ticks: int, with_traces: bool):
    """This process's sweep worker for (key, ticks, with_traces), as ``sweep.explore_one`` keeps it."""
    from scheduler_explorer.sweeps import sweep
    return sweep.worker_for(key, ticks, with_traces)


def _class_facts_chunk(args):
    """Decisions, D* and off-grid Looks of the classes of some starts: {canonical positions: ``class_facts``}."""
    key, ticks, with_traces, starts = args
    w = _worker(key, ticks, with_traces)
    oracle = w.oracle
    out = {}
    if not hasattr(oracle, "class_facts"):
        return out  # the naive oracle caches nothing
    for p in starts:
        canon = oracle.canonical(sorted(p))
        out[canon] = oracle.class_facts(canon)
    return out


def _class_facts_whole(args):
    """``_class_facts_chunk`` as one pickle for Dask (``Whole``)."""
    return Whole(_class_facts_chunk(args))


def _install(key: dict, ticks: int, with_traces: bool, table: dict | None, tag) -> None:
    if table is None or tag in _INSTALLED:
        return
    oracle = _worker(key, ticks, with_traces).oracle
    if hasattr(oracle, "install"):
        oracle.install(table)
    _INSTALLED.add(tag)


def _run_chunk(fn, items, table=None, tag=None):
    """``[fn(x) for x in items]`` in a worker; a sweep chunk first installs the shared table."""
    if tag is not None:
        key, ticks, _, with_traces = items[0]
        _install(key, ticks, with_traces, table if table is not None else _TABLE, tag)
    return [fn(x) for x in items]


def _chunks(items: list, size: int) -> list[list]:
    return [items[i:i + size] for i in range(0, len(items), size)]


def _chunk_size(n_items: int, jobs: int, chunksize: int | None) -> int:
    if chunksize:
        return max(1, chunksize)
    # many more chunks than workers: sizes of starts are very uneven
    return max(1, min(16, n_items // (jobs * 32) or 1))


def _sweep_groups(items: list) -> dict:
    """Sweep tasks grouped by (settings key, ticks, with_traces): {group: (key, ticks, with_traces, starts)}."""
    groups: dict = {}
    for key, ticks, positions, with_traces in items:
        g = (repr(sorted(key.items())), ticks, with_traces)
        if g not in groups:
            groups[g] = (key, ticks, with_traces, [])
        groups[g][3].append(positions)
    return groups


class SerialMapper:
    """``jobs=1`` with the process backend: the built-in map, in this process."""

    jobs = 1
    backend = "process"

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    def close(self) -> None:
        pass

    def map(self, fn, iterable):
        return map(fn, iterable)


class ProcessMapper:
    """A process pool; see the module docstring."""

    backend = "process"

    def __init__(self, jobs: int, chunksize: int | None = None):
        self.jobs = jobs
        self.chunksize = chunksize
        methods = multiprocessing.get_all_start_methods()
        self._ctx = multiprocessing.get_context("fork" if "fork" in methods else None)
        self._pool: ProcessPoolExecutor | None = None
        self._tags = itertools.count()
        self._interrupted = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close(cancel=exc[0] is not None or self._interrupted)
        return False

    def _new_pool(self, table=None):
        self.close()
        global _TABLE
        if self._ctx.get_start_method() == "fork":
            _TABLE = table  # inherited by the forked workers, not pickled
            self._pool = ProcessPoolExecutor(self.jobs, mp_context=self._ctx, initializer=_fresh_worker)
        else:
            self._pool = ProcessPoolExecutor(self.jobs, mp_context=self._ctx, initializer=_set_table, initargs=(table,))
        return self._pool

    def close(self, cancel: bool = False) -> None:
        """Shut the pool down; after Ctrl-C (``cancel``) end the workers instead of waiting for them."""
        global _TABLE
        if self._pool is not None:
            end_pool(self._pool, cancel)
            self._pool = None
        _TABLE = None

    def _stream(self, pool, fn, chunks, table=None, tag=None):
        """Results of every chunk as they complete, keeping at most a few chunks per worker queued."""
        pending = set()
        it = iter(chunks)
        limit = 4 * self.jobs
        try:
            for ch in it:
                pending.add(pool.submit(_run_chunk, fn, ch, table, tag))
                if len(pending) >= limit:
                    done, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for f in done:
                        yield from f.result()
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    yield from f.result()
        except (KeyboardInterrupt, GeneratorExit):  # GeneratorExit: the caller stopped reading (its Ctrl-C)
            self._interrupted = True
            raise
        finally:
            if not self._interrupted:  # else the pool's workers are ended (``end_pool``)
                for f in pending:
                    f.cancel()

    def map(self, fn, iterable):
        items = list(iterable)
        if not items:
            return
        size = _chunk_size(len(items), self.jobs, self.chunksize)
        if not _is_sweep_task(fn):
            pool = self._pool or self._new_pool()
            yield from self._stream(pool, fn, _chunks(items, size))
            return
        # Sweep: the decision table of all the starts' classes first, in parallel.
        pool = self._new_pool()
        table: dict = {}
        try:
            for key, ticks, with_traces, starts in _sweep_groups(items).values():
                wchunks = [(key, ticks, with_traces, ch) for ch in _chunks(starts, max(1, len(starts) // (8 * self.jobs) or 1))]
                # futures, not pool.map, whose clean-up cancels them (see ``end_pool``)
                for f in [pool.submit(_class_facts_chunk, w) for w in wchunks]:
                    table.update(f.result())
        except KeyboardInterrupt:
            self._interrupted = True  # its workers are ended, not waited for (``__exit__``)
            raise
        # Then the exploration, in fresh workers that start with the whole table.
        pool = self._new_pool(table)
        tag = f"table-{os.getpid()}-{next(self._tags)}"
        yield from self._stream(pool, fn, _chunks(items, size), None, tag)


def _set_table(table) -> None:
    global _TABLE
    _fresh_worker()
    _TABLE = table


@dataclass(frozen=True)
class ClassTable:
    """Decisions and D* of configuration classes ({canonical positions: facts}) for one sweep's settings."""

    settings: str  # ``_settings_of`` the sweep's key and ticks
    facts: dict


def _settings_of(key: dict, ticks: int) -> str:
    # the state bound changes how far each start is explored, not the decisions of a class or its D*
    return repr((sorted((k, v) for k, v in key.items() if k != "max_states"), ticks))


class DaskMapper:
    """A Dask distributed client (given address) or a local cluster; see the module docstring."""

    backend = "dask"

    def __init__(self, jobs: int = 1, address: str | None = None, chunksize: int | None = None,
                 table: ClassTable | None = None):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise InputError("the dask backend needs dask[distributed]: pip install 'minsum-verify[distributed]'") from None

        self.jobs = jobs
        self.chunksize = chunksize
        self.table = table
        self._cluster = None
        self.client = None
        if address is None:
            n_workers = jobs if jobs > 1 else 2
            self._cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                         dashboard_address=None)
            self.client = Client(self._cluster)
        else:
            try:
                self.client = Client(address, timeout="10s")
            except OSError as e:
                raise InputError(f"cannot reach the Dask scheduler at {address}: {e}") from None
        self.n_workers = max(1, len(self.client.scheduler_info().get("workers", {})) or jobs)
        self._tags = itertools.count()
        self.stats: dict = {}  # of the last sweep: classes in the decision table, seconds to compute it

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self) -> None:
        if self.client is not None:
            self.client.close()
            self.client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def map(self, fn, iterable):
        from dask.distributed import as_completed

        items = list(iterable)
        if not items:
            return
        size = _chunk_size(len(items), self.n_workers, self.chunksize)
        if _is_sweep_task(fn):
            futures = self._sweep_futures(fn, items, size)
        else:
            chunks = _chunks(items, size)
            futures = self.client.map(_run_chunk, [fn] * len(chunks), chunks, pure=False)
        # Each result leaves the cluster once it is here: held futures would keep every start's result
        # (traces included) in the workers' memory to the end of the sweep.
        done = as_completed(futures)
        del futures
        try:
            for f in done:
                part = f.result()
                del f
                yield from part
        finally:
            left = list(done.futures)
            done.clear()
            if left:
                self.client.cancel(left)

    def class_table(self, key: dict, ticks: int, with_traces: bool, starts) -> ClassTable:
        """The algorithm's decisions and D* for the classes of ``starts``, computed by the workers in parallel
        and merged here."""
        from dask.distributed import as_completed

        starts = list(starts)
        wchunks = [(key, ticks, with_traces, ch)
                   for ch in _chunks(starts, max(1, len(starts) // (8 * self.n_workers) or 1))]
        table: dict = {}
        for f in as_completed(self.client.map(_class_facts_whole, wchunks, pure=False)):
            table.update(f.result().value)
        return ClassTable(_settings_of(key, ticks), table)

    def _sweep_futures(self, fn, items, size):
        """The decision table of all classes first (in parallel, merged here, sent once to every worker),
        then the exploration: one task per chunk of starts, whose settings travel once per worker."""
        t0 = time.perf_counter()
        groups = list(_sweep_groups(items).values())
        if self.table is not None:
            for key, ticks, _, _ in groups:
                if _settings_of(key, ticks) != self.table.settings:
                    # a cache of another algorithm's decisions would change the verdicts, not just the time
                    raise InputError("the precomputed decision table was made for other settings or ticks")
            table = self.table.facts
        else:
            table = {}
            for key, ticks, with_traces, starts in groups:
                table.update(self.class_table(key, ticks, with_traces, starts).facts)
        self.stats.update(classes=len(table), table_seconds=time.perf_counter() - t0,
                          table_cpu_seconds=sum(self.client.run(_cpu_seconds).values()))
        # Whole: Dask serialises a dict (a list, a tuple) element by element, and hash=False: no token of all
        # of it; for the 165,288 classes of 8 @ 32 the two took 11 s and 8 s before the first task could run
        table_f = self.client.scatter([Whole(table)], broadcast=True, hash=False)[0]
        del table  # the workers have it; this process needs no copy
        tag = f"table-{os.getpid()}-{id(self)}-{next(self._tags)}"
        futures = []
        for key, ticks, with_traces, starts in groups:
            # a decision table (table:FILE) is in the settings: big at n = 8, and the same for every task
            head = self.client.scatter([Whole((key, ticks, with_traces))], hash=False)[0]
            chunks = _chunks(starts, size)
            futures += self.client.map(_run_sweep_chunk, [fn] * len(chunks), [head] * len(chunks), chunks,
                                       table=table_f, tag=tag, pure=False)
        return futures


def _cpu_seconds() -> float:
    """This worker process's CPU seconds so far (``DaskMapper.stats``: what the decision table cost)."""
    import resource

    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


@dataclass(frozen=True)
class Whole:
    """A value Dask sends as one pickle (see ``DaskMapper._sweep_futures``)."""

    value: object


def _run_sweep_chunk(fn, head, starts, table=None, tag=None):
    """``_run_chunk`` for starts of one settings group, the settings given once (``head``)."""
    key, ticks, with_traces = head.value
    return _run_chunk(fn, [(key, ticks, p, with_traces) for p in starts], None if table is None else table.value, tag)
