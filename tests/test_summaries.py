"""Sweeps with summaries of explored starts (``run_sweep(shared=True)``): the same verdicts as plain
sweeps, from far fewer states."""

import pytest

from model.algorithms.registry import get_algorithm
from model.costs import d_star
from model.geometry import Ring
from scheduler_explorer.domain import judge as J
from scheduler_explorer.loops import kernel_structs as K
from scheduler_explorer.loops import summaries as SM
from scheduler_explorer.loops.explorer import ExploreSettings, explore_with
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.sweeps.parallel import make_mapper
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.domain.semantics import Semantics
from scheduler_explorer.loops.settings import numba_available
from scheduler_explorer.sweeps.sweep import run_sweep, starts_for
from scheduler_explorer.domain.violations import Recorder

pytestmark = pytest.mark.skipif(not numba_available(), reason="summaries need the compiled kernel (numba)")


def _both(alg, n, m, jobs=1, backend="process"):
    settings = ExploreSettings(get_algorithm(alg))
    with make_mapper(jobs, backend) as mp:
        shared = run_sweep(n, m, settings, mapper=mp.map, with_traces=False, shared=True)
    plain = run_sweep(n, m, settings, with_traces=False)
    return shared, plain


# (algorithm, n, m, jobs)
CASES = [("paper", 4, 24, 1), ("paper", 5, 20, 2), ("paper", 6, 18, 2), ("bug-no-free-path", 4, 20, 2),
         ("bug-no-free-path", 5, 20, 1), ("bug-longer-arc", 4, 24, 1), ("bug-orientation-tie", 5, 20, 1)]


SLOW_CASES = [("paper", 6, 24, 2), ("bug-orientation-tie", 6, 18, 2)]


@pytest.mark.parametrize("case", CASES + [pytest.param(c, marks=pytest.mark.slow) for c in SLOW_CASES],
                         ids=lambda c: "-".join(map(str, c)))
def test_shared_sweeps_give_the_plain_verdicts(case):
    shared, plain = _both(*case)
    assert shared.shared and not plain.shared
    assert [s.positions for s in shared.starts] == [s.positions for s in plain.starts]
    # every start decided: 6 @ 24's largest has 3,357,973 states, within the default bound
    assert all(s.complete for s in shared.starts) and all(s.complete for s in plain.starts)
    assert [s.verdicts for s in shared.starts] == [s.verdicts for s in plain.starts]
    assert all(s.traces == () and s.summary is not None for s in shared.starts)
    assert shared.total_states <= plain.total_states


def test_pinned_shared_state_counts():
    # plain: 199,295 and 32,009 states (tests/test_parallel.py pins 5 @ 20's).  Where from: the shared
    # sweeps whose verdicts test_shared_sweeps_give_the_plain_verdicts checks against the plain ones.
    assert run_sweep(4, 24, ExploreSettings(get_algorithm("paper")), with_traces=False, shared=True).total_states == 107698
    assert run_sweep(5, 20, ExploreSettings(get_algorithm("paper")), with_traces=False, shared=True).total_states == 18097


def test_dask_shared_sweep_is_identical():
    pytest.importorskip("distributed")
    dask, _ = _both("bug-no-free-path", 4, 20, 2, "dask")
    local, _ = _both("bug-no-free-path", 4, 20, 1)
    assert dask.starts == local.starts


def _summarised(alg, n, m):
    """Explorations in increasing D*, each with the summaries of those before it."""
    spec = DomainSpec("circle", m)
    sem, settings, oracle = Semantics(spec), ExploreSettings(get_algorithm(alg)), CachedOracle(get_algorithm(alg), spec)
    out = {}
    table = SM.SummaryTable()
    for p in sorted(starts_for("circle", n, m), key=lambda p: (d_star(Ring(m, p)), p)):
        e = out[p] = explore_with(p, settings, sem, oracle, summaries=table)
        table.add(e.summary)
    return out


def test_violations_through_summaries_are_covered():
    # bug-no-free-path at 4 @ 20 (in CASES) reaches every kind of violation through a summarised start
    via = set()
    for e in _summarised("bug-no-free-path", 4, 20).values():
        via |= {p for p, v in e.violations.items() if v.detail.get("summary")}
        assert e.leaves or not any(v.detail.get("summary") for v in e.violations.values())
    # reaches_optimum is never violated by the registered algorithms: see the next test
    assert via == {"collision_free", "min_sum", "target_invariance", "terminates"}


def test_a_summary_carries_every_property_the_run_alone_decides():
    # the flags are the judge's bits: a property added to the registry (shortest_paths: bug-longer-arc's
    # robots head the long way round) reaches the later starts through the summaries with no edit here
    acc = [0] * K.N_ACC
    acc[K.A_FLEAF], acc[K.A_LEAVES] = J.RUN_BITS, 1
    rec = Recorder(PROPERTY_NAMES)
    assert SM.apply_leaves(acc, (0, 1, 2, 3), 16, 6, None, rec, True)
    assert set(rec.first) == set(J.names(J.RUN_BITS)) >= {"collision_free", "min_sum", "terminates", "shortest_paths"}
    # and the shared sweeps above give the plain verdicts of every property, bug-longer-arc's shortest_paths too
    assert "bug-longer-arc" in {c[0] for c in CASES}


def test_a_summarised_polygon_is_checked_against_the_start():
    start, m = (0, 1, 3, 6), 16  # D* = 8; the polygon through 2 costs 10, the others 8
    acc = [0] * 5
    acc[K.A_LEAVES] = 1
    for offset, bad in ((2, True), (1, False)):
        acc[K.A_PLEAF] = sum(1 << (offset + 4 * k) for k in range(4))
        rec = Recorder(PROPERTY_NAMES)
        assert SM.apply_leaves(acc, start, m, d_star(Ring(m, start)), None, rec, True)
        assert rec.seen("reaches_optimum") == bad and rec.counts["reaches_optimum"] == int(bad)
    acc[K.A_PLEAF] = sum(1 << (2 + 4 * k) for k in range(4))
    SM.apply_leaves(acc, start, m, 8, None, rec, True)
    detail = rec.first["reaches_optimum"].detail
    assert detail["polygon"] == [2, 6, 10, 14] and detail["summary"]


def test_an_incomplete_summary_leaves_the_verdicts_unknown():
    acc = [0] * 5
    acc[K.A_FLEAF], acc[K.A_LEAVES] = SM.F_INCOMPLETE | J.MIN_SUM, 1
    rec = Recorder(PROPERTY_NAMES)
    assert not SM.apply_leaves(acc, (0, 1, 2, 3), 16, 6, None, rec, True)
    assert set(rec.first) == {"min_sum"}


def test_summaries_are_ignored_where_they_are_not_supported():
    seg = run_sweep(3, 6, ExploreSettings(get_algorithm("paper"), "segment"), with_traces=False, shared=True)
    assert not seg.shared and seg.starts == run_sweep(3, 6, ExploreSettings(get_algorithm("paper"), "segment"),
                                                      with_traces=False).starts


def test_a_shared_sweep_does_not_use_an_earlier_sweeps_summaries():
    settings = ExploreSettings(get_algorithm("paper"))
    half = starts_for("circle", 4, 24)[1::2]
    first = run_sweep(4, 24, settings, with_traces=False, shared=True, starts=half)
    full = run_sweep(4, 24, settings, with_traces=False, shared=True)  # the same worker: all the summaries
    again = run_sweep(4, 24, settings, with_traces=False, shared=True, starts=half)
    assert again.starts == first.starts
    assert sum(s.states for s in full.starts if s.positions in set(half)) < first.total_states
