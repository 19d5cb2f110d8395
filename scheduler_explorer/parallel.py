"""Mappers that run a sweep's per-start explorations in parallel.

``run_sweep`` takes any ``map``; results are sorted by start afterwards, so
order does not matter and every backend gives identical results.

* ``process``: a local process pool.  Each worker keeps its decision cache
  between the starts it is given (``sweep._WORKERS``), so starts are handed
  out in chunks.
* ``dask``: Dask distributed, on a running scheduler (``address``) or on a
  local cluster of ``jobs`` single-threaded worker processes.  Dask rather
  than Ray: it is pure pip, needs no daemon, has a LocalCluster that tests can
  start and stop in-process, and its ``Client.map`` is exactly the shape of a
  sweep (independent tasks, results gathered as they finish).
"""

from __future__ import annotations

import contextlib

from model.errors import InputError


class _PoolMapper:
    def __init__(self, executor, chunksize: int):
        self.executor, self.chunksize = executor, chunksize

    def map(self, fn, items):
        return self.executor.map(fn, items, chunksize=self.chunksize)


class _DaskMapper:
    def __init__(self, client, batch: int):
        self.client, self.batch = client, batch

    def map(self, fn, items):
        from dask.distributed import as_completed

        items = list(items)
        # Batches of starts per task, so each worker's decision cache is reused.
        batches = [items[k:k + self.batch] for k in range(0, len(items), self.batch)]
        futures = self.client.map(_run_batch, [fn] * len(batches), batches, pure=False)
        for fut in as_completed(futures):
            yield from fut.result()


def _ignore_sigint():
    """Workers leave Ctrl-C to the parent, which stops the sweep and reports what finished."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_batch(fn, batch):
    return [fn(x) for x in batch]


@contextlib.contextmanager
def make_mapper(jobs: int = 1, backend: str = "process", address: str | None = None, chunksize: int = 16):
    """A context manager yielding an object with ``map(fn, items)`` for ``run_sweep``."""
    if jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {jobs}")
    if backend == "process":
        if jobs == 1:
            class _Serial:
                map = staticmethod(map)
            yield _Serial()
            return
        from concurrent.futures import ProcessPoolExecutor

        ex = ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_sigint)
        try:
            yield _PoolMapper(ex, chunksize)
        finally:
            # After Ctrl-C the caller keeps what finished; do not wait for the rest.
            ex.shutdown(wait=True, cancel_futures=True)
        return
    if backend != "dask":
        raise InputError(f"unknown backend '{backend}' (known: process, dask)")
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise InputError("the dask backend needs dask[distributed]: pip install 'minsum-verify[distributed]'") from None
    if address:
        try:
            client = Client(address, timeout="10s")
        except OSError as e:
            raise InputError(f"cannot reach the Dask scheduler at {address}: {e}") from None
        with client:
            yield _DaskMapper(client, chunksize)
        return
    with LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            yield _DaskMapper(client, chunksize)
