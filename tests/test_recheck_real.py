"""Every refuting witness of a grid-independent algorithm is re-executed on real positions before the ledger
calls it "an execution of the real circle, re-checked by the simulator" (``verify.real_circle.recheck_real``)."""

from __future__ import annotations

import copy
from dataclasses import replace
from types import SimpleNamespace

from model.algorithms.registry import get_algorithm
from model.scope import RECHECKED, refuted_text, scope_of
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import run_sweep
from verify.common import trace_filename
from verify.real_circle import recheck_real


def _result(algorithm: str, starts, ticks: int = 16):
    settings = ExploreSettings(get_algorithm(algorithm))
    return SimpleNamespace(settings=settings, decided_circle=run_sweep(4, ticks, settings, starts=starts))


def test_every_witness_of_the_paper_is_rechecked_and_confirmed():
    res = _result("paper", [(0, 1, 3, 5), (0, 2, 4, 8)], ticks=32)
    got = recheck_real(res)
    names = {trace_filename(tr) for s in res.decided_circle.starts for _, tr in s.traces}
    assert names and set(got) == names and all(got.values())
    assert refuted_text(scope_of(res.settings.algorithm, 32, rechecked_real=True)).endswith(RECHECKED)


def test_a_witness_that_does_not_replay_on_real_positions_is_marked_false():
    res = _result("paper", [(0, 1, 3, 5)])
    s = res.decided_circle.starts[0]
    prop, tr = s.traces[0]
    bad = copy.deepcopy(tr)
    bad["violation"]["text"] = "something else"  # the recomputed violation no longer matches
    res.decided_circle.starts[0] = replace(s, traces=((prop, bad),))
    assert recheck_real(res) == {trace_filename(bad): False}
    assert RECHECKED not in refuted_text(scope_of(res.settings.algorithm, 16, rechecked_real=False))


def test_a_grid_dependent_algorithm_is_never_rechecked():
    res = _result("repaired", [(0, 1, 8, 9)])  # I6: it stays, so the start deadlocks
    assert res.decided_circle.starts[0].traces  # a witness there is, but of this grid only
    assert recheck_real(res) == {}
