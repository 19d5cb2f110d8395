"""The compiled kernel's own tests, small enough to run as plain Python too (tests/test_no_jit.py runs this file
with ``NUMBA_DISABLE_JIT=1``): the kernel against the compact Python loop on both stores' expansions, and the
joint store's graph on a small sweep."""

import pytest

from model.algorithms.registry import get_algorithm
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.domain.semantics import Semantics
from scheduler_explorer.joint_graphs.joint import explore_joint
from scheduler_explorer.loops.explorer import ExploreSettings, explore_with
from scheduler_explorer.loops.summaries import SummaryTable
from scheduler_explorer.sweeps.sweep import run_sweep, starts_for


def _snapshot(e):
    return (list(e.states), list(e.parent), list(e.edges), {k: set(v) for k, v in e.self_loops.items()},
            {k: (v.prop, v.src, v.dst, v.detail) for k, v in e.violations.items()}, e.violation_counts,
            e.complete, e.goal_states, e.deadlocks, e.collision_states, e.n_transitions, e.verdicts())


@pytest.mark.parametrize("alg,m,start,bound", [("paper", 16, (0, 1, 3, 5), 10 ** 6), ("bug-longer-arc", 16, (0, 1, 3, 5), 10 ** 6),
                                               ("bug-no-free-path", 12, (0, 1, 3, 7), 10 ** 6), ("paper", 16, (0, 1, 3, 5), 40),
                                               ("paper", 9, (0, 2, 3), 10 ** 6)])
def test_the_kernel_is_the_compact_loop(alg, m, start, bound):
    spec = DomainSpec("circle", m)
    s = ExploreSettings(get_algorithm(alg), max_states=bound)
    sem = Semantics(spec, "async", False, 1)
    got = [explore_with(start, s, sem, CachedOracle(s.algorithm, spec), loop=loop) for loop in ("python", "numba")]
    assert _snapshot(got[0]) == _snapshot(got[1])


def test_the_segment_and_rigid_moves_in_the_kernel():
    for domain, m, start, rigid in (("segment", 6, (0, 2, 5), False), ("circle", 12, (0, 1, 5), True)):
        spec = DomainSpec(domain, m)
        s = ExploreSettings(get_algorithm("paper"), domain=domain, rigid=rigid)
        sem = Semantics(spec, "async", rigid, 1)
        got = [explore_with(start, s, sem, CachedOracle(s.algorithm, spec), loop=loop) for loop in ("python", "numba")]
        assert _snapshot(got[0]) == _snapshot(got[1])


def test_summaries_in_the_kernel_keep_the_verdicts():
    spec, settings = DomainSpec("circle", 12), ExploreSettings(get_algorithm("bug-no-free-path"))
    sem, oracle = Semantics(spec), CachedOracle(settings.algorithm, spec)
    plain = {p: explore_with(p, settings, sem, oracle, loop="python").verdicts() for p in starts_for("circle", 3, 12)}
    table = SummaryTable()
    from model.costs import d_star
    from model.geometry import Ring

    for p in sorted(plain, key=lambda p: (d_star(Ring(12, p)), p)):
        e = explore_with(p, settings, sem, oracle, loop="numba", summaries=table)
        table.add(e.summary)
        assert e.verdicts() == plain[p], p


def test_the_joint_store_decides_as_the_starts_alone():
    settings = ExploreSettings(get_algorithm("bug-longer-arc"))
    plain = run_sweep(3, 12, settings, with_traces=False, loop="python")
    joint = explore_joint(12, [s.positions for s in plain.starts], settings)
    assert joint.complete
    for s in plain.starts:
        for p, v in joint.verdicts[s.positions]:
            assert v == s.verdict(p) or (p == "terminates" and str(v) == "unknown"), (s.positions, p)
