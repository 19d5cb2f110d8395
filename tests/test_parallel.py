"""Sweeps give identical results in naive mode, fast mode, a process pool and on Dask."""

import pytest

from model.algorithms.registry import get_algorithm
from scheduler_explorer.explorer import ExploreSettings
from scheduler_explorer.parallel import make_mapper
from scheduler_explorer.sweep import run_sweep

PAPER = get_algorithm("paper")


def _sweep(n, m, settings, jobs=1, backend="process"):
    with make_mapper(jobs, backend) as mp:
        return run_sweep(n, m, settings, mapper=mp.map, with_traces=True)


@pytest.mark.parametrize("n, m", [(4, 16), (5, 20)])
def test_process_pool_is_identical(n, m):
    one = _sweep(n, m, ExploreSettings(PAPER))
    two = _sweep(n, m, ExploreSettings(PAPER), jobs=2)
    assert one.starts == two.starts


def test_naive_mode_sweep_is_identical():
    fast = _sweep(4, 16, ExploreSettings(PAPER))
    naive = _sweep(4, 16, ExploreSettings(PAPER, reduction="naive", cache=False))
    assert [(s.positions, s.states, s.transitions, s.verdicts, s.traces) for s in fast.starts] == \
           [(s.positions, s.states, s.transitions, s.verdicts, s.traces) for s in naive.starts]


@pytest.mark.slow
def test_naive_mode_sweep_is_identical_n5():
    fast = _sweep(5, 20, ExploreSettings(PAPER))
    naive = _sweep(5, 20, ExploreSettings(PAPER, reduction="naive", cache=False))
    assert [(s.states, s.transitions, s.verdicts) for s in fast.starts] == \
           [(s.states, s.transitions, s.verdicts) for s in naive.starts]


@pytest.mark.parametrize("n, m", [(4, 16), (5, 20)])
def test_dask_local_cluster_is_identical(n, m):
    pytest.importorskip("dask.distributed")
    one = _sweep(n, m, ExploreSettings(PAPER))
    dask = _sweep(n, m, ExploreSettings(PAPER), jobs=2, backend="dask")
    assert one.starts == dask.starts


def test_bad_backend():
    from model.errors import InputError

    with pytest.raises(InputError):
        with make_mapper(2, "ray"):
            pass
