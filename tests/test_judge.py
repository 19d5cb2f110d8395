"""The judge (``scheduler_explorer.domain.judge``): one source of every property's rule, run as Python by the
Python loops and compiled by numba in the kernel; the two builds give the same bits on every event."""

import pathlib

import pytest
from hypothesis import given, settings, strategies as st

from scheduler_explorer.domain import judge as J
from scheduler_explorer.domain.async_rule import LOOK, MOVE, STOP
from scheduler_explorer.domain.properties import PROPERTIES, PROPERTY_NAMES

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _compiled():
    from scheduler_explorer.loops import kernel

    return kernel.judge_edge, kernel.judge_deadlock


EVENTS = st.tuples(st.sampled_from([LOOK, MOVE, STOP, J.ROUND]), st.integers(0, 7), st.integers(0, 40),
                   st.integers(0, 40), st.integers(-1, 40), st.sampled_from([-1, 1]), st.integers(-1, 7),
                   st.integers(0, 3), st.sampled_from([J.NO_D, 0, 3, 7]), st.integers(0, 9))
CHECKS = st.tuples(st.one_of(st.just(J.NO_ALLOWED), st.integers(0, (1 << 40) - 1)), st.integers(3, 40),
                   st.integers(0, 1))


@settings(max_examples=400, deadline=None)
@given(ev=EVENTS, chk=CHECKS)
def test_the_compiled_judge_is_the_python_judge(ev, chk):
    judge_edge, _ = _compiled()
    ev = tuple(int(v) for v in ev)
    if ev[J.EV_KIND] == LOOK and ev[J.EV_TARGET] < 0:
        ev = ev[:J.EV_TARGET] + (0,) + ev[J.EV_TARGET + 1:]
    assert judge_edge(ev, chk) == J.judge_edge(ev, chk)


@settings(max_examples=300, deadline=None)
@given(ev=EVENTS, chk=CHECKS)
def test_the_silent_kinds_are_silent(ev, chk):
    # as the expanders make them: a Look or a Stop moves nobody, hits nobody, carries no D*
    kind, actor, x, _, target, direction = (int(v) for v in ev[:6])
    made = (kind, actor, x, x, max(target, 0), direction, -1, 0, J.NO_D, J.NO_D)
    if kind in J.silent_kinds(chk):
        assert J.judge_edge(made, chk) == 0


def test_the_compiled_deadlock_is_the_python_one():
    assert _compiled()[1]() == J.judge_deadlock() == J.TERMINATES


def test_what_each_rule_says():
    chk = J.checks({0, 4, 8, 12}, 16, True)
    assert J.judge_edge(J.look_event(0, 1, 4, 1), chk) == 0
    assert J.judge_edge(J.look_event(0, 1, 5, 1), chk) == J.TARGET_INVARIANCE
    assert J.judge_edge(J.look_event(0, 1, 5, 1), J.checks(None, 16, True)) == 0
    # a move of one tick from 3 to 4, towards 8, that lowers D* from 5 to 4: nothing violated
    assert J.judge_edge((MOVE, 0, 3, 4, 8, 1, -1, 1, 5, 4), chk) == 0
    assert J.judge_edge((MOVE, 0, 3, 4, 8, 1, -1, 1, 5, 5), chk) == J.MIN_SUM
    # the long way round: from 3 to 2 towards 8 (5 ticks clockwise, 11 the other way)
    assert J.judge_edge((MOVE, 0, 3, 2, 8, -1, -1, 1, 5, 4), chk) == J.SHORTEST_PATHS
    assert J.judge_edge((MOVE, 0, 3, 2, 8, -1, -1, 1, 5, 4), J.checks(None, 16, False)) == J.SHORTEST_PATHS
    # a collision decides its edge, whatever else the move does
    assert J.judge_edge((MOVE, 0, 3, 2, 8, -1, 1, 1, J.NO_D, J.NO_D), chk) == J.COLLISION_FREE
    assert J.judge_edge((STOP, 0, 3, 3, 8, 1, -1, 0, J.NO_D, J.NO_D), chk) == 0
    assert J.judge_goal((0, 1, 3, 6), (2, 6, 10, 14), 16, True, 8) == J.REACHES_OPTIMUM
    assert J.judge_goal((0, 1, 3, 6), (1, 5, 9, 13), 16, True, 8) == 0
    assert J.judge_start([(0, 4, 8, 12)]) == 0 and J.judge_start([(0, 4, 8, 12), (1, 5, 9, 13)]) == J.TARGET_INVARIANCE
    assert J.may_cycle(J.MIN_SUM, 1) and J.may_cycle(0, 0) and not J.may_cycle(J.SHORTEST_PATHS, 1)


def test_every_property_has_a_bit_and_the_run_bits_are_the_start_independent_ones():
    assert [J.BIT[p] for p in PROPERTY_NAMES] == [1 << k for k in range(len(PROPERTY_NAMES))]
    assert J.names(J.RUN_BITS) == [p.name for p in PROPERTIES if not p.depends_on]
    assert set(J.EDGE_MESSAGES) <= set(PROPERTY_NAMES)


def test_the_newest_property_is_named_by_the_registry_and_the_judge_only():
    """shortest_paths was added by editing ``properties`` and ``judge`` alone: no loop, store, joint graph,
    summary, trace or report names it, and yet every one of them checks it (tests/test_loops.py, test_joint.py,
    test_summaries.py, test_violations.py)."""
    naming = sorted(str(p.relative_to(ROOT)) for layer in ("model", "scheduler_explorer", "proofs", "synthesis", "verify")
                    for p in (ROOT / layer).rglob("*.py") if "shortest_paths" in p.read_text(encoding="utf-8"))
    assert naming == ["scheduler_explorer/domain/judge.py", "scheduler_explorer/domain/properties.py"]


def test_the_kernels_cache_knows_the_judges_source():
    """numba keys a cached function by its own file; the kernel inlines or calls the judge, the stores and the
    canonical forms from other files, so its stamp is a digest of all of them (``jit.KERNEL_SOURCES``)."""
    pytest.importorskip("numba")
    from numba.core import caching

    from scheduler_explorer.loops import jit, kernel

    if not jit._enabled():
        pytest.skip("numba's JIT is disabled")
    names = {p.name for p in jit.KERNEL_SOURCES}
    assert {"judge.py", "properties.py", "kernel.py", "kernel_stores.py", "kernel_canon.py", "joint_compact.py"} <= names
    locator = caching.CacheImpl._locator_classes[0]
    assert locator.__name__ == "KernelSources"
    got = locator.from_function(kernel.k_explore.py_func, kernel.__file__)
    assert got is not None and got.get_source_stamp()[1] == jit.kernel_digest()
    assert jit.kernel_digest()[:12] in got.get_disambiguator()
    assert locator.from_function(_compiled.__code__, __file__) is None  # other files: numba's own locators
