"""Identical results everywhere: naive mode, fast mode (compiled and pure-Python loops, and the
generic loop), a process pool and a Dask local cluster."""

import itertools
import random
import time
from dataclasses import replace

import pytest

import scheduler_explorer.loops.explorer as ex
import scheduler_explorer.loops.loop_compact as loop_compact
import scheduler_explorer.loops.loop_compiled as loop_compiled
from model.algorithms.frame import Decision
from model.algorithms.registry import Algorithm, get_algorithm
from model.errors import InputError
from model.geometry import Ring, all_rings
from scheduler_explorer.loops.explorer import ExploreSettings, explore_with
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec, NaiveOracle, ring_canonical
import scheduler_explorer.sweeps.parallel as parallel
from scheduler_explorer.sweeps.parallel import make_mapper
from scheduler_explorer.domain.semantics import AsyncCodec, Semantics, initial_state, successors
from scheduler_explorer.loops.settings import numba_available
import scheduler_explorer.sweeps.sweep as sweep_mod
from scheduler_explorer.sweeps.sweep import run_sweep, starts_for

PAPER = get_algorithm("paper")
NAIVE = ExploreSettings(PAPER, reduction="naive", cache=False)
FAST = ExploreSettings(PAPER)


def _sweep(n, m, settings, jobs=1, backend="process", loop=None):
    with make_mapper(jobs, backend) as mp:
        return run_sweep(n, m, settings, mapper=mp.map, with_traces=True, loop=loop)


@pytest.fixture(scope="module")
def fast_4_16():
    return _sweep(4, 16, FAST)


@pytest.fixture(scope="module")
def fast_5_20():
    return _sweep(5, 20, FAST)


def test_fast_sweeps_are_the_pinned_ones(fast_4_16, fast_5_20):
    # Where from: the generic loop, naive mode (no cache, all 2m isometries) and the compact loops agree
    # on them (the tests below); 5 @ 20 is verify check --n 5's circle and bench/bench.py's first row.
    assert (len(fast_4_16.starts), fast_4_16.total_states, fast_4_16.total_transitions) == (72, 2026, 5636)
    assert (len(fast_5_20.starts), fast_5_20.total_states, fast_5_20.total_transitions) == (406, 32009, 113388)
    assert any(s.traces for s in fast_4_16.starts)


def test_naive_mode_sweep_is_identical(fast_4_16):
    assert _sweep(4, 16, NAIVE).starts == fast_4_16.starts


@pytest.mark.slow
def test_naive_mode_sweep_is_identical_n5(fast_5_20):
    assert _sweep(5, 20, NAIVE).starts == fast_5_20.starts


@pytest.mark.parametrize("kernel", ["numba", "python", "generic"])
def test_other_loops_give_the_same_sweep(kernel, fast_4_16):
    if kernel == "numba" and not numba_available():
        pytest.skip("numba is not installed")
    assert _sweep(4, 16, FAST, loop=kernel).starts == fast_4_16.starts


def _counting(monkeypatch, module, name):
    calls = []
    real = getattr(module, name)

    def wrapped(*a, **k):
        out = real(*a, **k)
        calls.append(out.n_states)
        return out

    monkeypatch.setattr(module, name, wrapped)
    return calls


def test_a_sweep_starts_in_python_and_hands_over_to_the_kernel(fast_4_16, monkeypatch):
    if not numba_available():
        pytest.skip("numba is not installed")
    monkeypatch.delenv("MINSUM_KERNEL", raising=False)
    monkeypatch.setattr(sweep_mod, "PYTHON_BUDGET", 300)
    monkeypatch.setattr(sweep_mod, "_WORKERS", {})  # a fresh worker, with the whole budget
    python = _counting(monkeypatch, loop_compact, "explore_compact")
    compiled = _counting(monkeypatch, loop_compiled, "explore_compiled")
    assert _sweep(4, 16, FAST).starts == fast_4_16.starts
    # Python until the budget ran out inside a start (cut short at what was left), that start again and
    # every later one compiled.
    assert sum(python) == 300 and len(python) + len(compiled) == len(fast_4_16.starts) + 1
    assert compiled and python[-1] < fast_4_16.starts[len(python) - 1].states == compiled[0]


def test_small_sweeps_stay_in_python(monkeypatch):
    monkeypatch.delenv("MINSUM_KERNEL", raising=False)
    monkeypatch.setattr(sweep_mod, "_WORKERS", {})
    compiled = _counting(monkeypatch, loop_compiled, "explore_compiled")
    _sweep(4, 16, FAST)
    assert compiled == []


@pytest.mark.parametrize("n, m", [(4, 16), (5, 20)])
def test_process_pool_is_identical(n, m, fast_4_16, fast_5_20):
    one = fast_4_16 if n == 4 else fast_5_20
    assert _sweep(n, m, FAST, jobs=2).starts == one.starts


def test_process_pool_naive_mode_and_plain_functions(fast_4_16):
    starts = starts_for("circle", 4, 16)[:12]
    with make_mapper(2) as mp:
        r = run_sweep(4, 16, NAIVE, mapper=mp.map, with_traces=True, starts=starts)
        assert sorted(mp.map(abs, range(-40, 0))) == list(range(1, 41))
    assert r.starts == [s for s in fast_4_16.starts if s.positions in set(starts)]


@pytest.mark.parametrize("n, m", [(4, 16), (5, 20)])
def test_dask_local_cluster_is_identical(n, m, fast_4_16, fast_5_20):
    pytest.importorskip("dask.distributed")
    one = fast_4_16 if n == 4 else fast_5_20
    assert _sweep(n, m, FAST, jobs=2, backend="dask").starts == one.starts


def test_dask_by_address_is_identical_and_keeps_no_result_it_gave(fast_4_16):
    """A running cluster joined by its address, as a real one is; every result leaves the cluster once the
    sweep has it (a held one would stay in a worker's memory until the sweep ends: at n = 8, 165,288 of them)."""
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        with make_mapper(1, "dask", cl.scheduler_address) as mp:
            assert mp.n_workers == 2
            assert run_sweep(4, 16, FAST, mapper=mp.map, with_traces=True).starts == fast_4_16.starts
            assert mp.stats["classes"] == 72  # one class per start: starts are canonical

            def tasks():
                return mp.client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks))

            key = dict(sweep_mod.settings_key(FAST), loop="auto", n=4)
            items = [(key, 16, s.positions, True) for s in fast_4_16.starts]
            got = mp.map(sweep_mod.explore_one, items)
            assert sorted(itertools.islice(got, len(items)), key=lambda r: r.positions) == fast_4_16.starts
            for _ in range(200):  # the releases are messages: wait for them, up to 20 s
                if tasks() == 0:
                    break
                time.sleep(0.1)
            assert tasks() == 0  # while the generator is still open
            got.close()


def test_dask_precomputed_table_of_all_classes_changes_no_verdict(fast_4_16):
    """A subset's sweep given the table of all classes (bench/bench_dask.py): the subset's results are those
    of the whole sweep, the workers' CPU up to the exploration is measured, and a table made for other
    settings or ticks is refused rather than used as a cache of the wrong decisions."""
    distributed = pytest.importorskip("dask.distributed")
    everything = starts_for("circle", 4, 16)
    subset = everything[::7]
    key = dict(sweep_mod.settings_key(FAST), loop="auto", n=4)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        with make_mapper(1, "dask", cl.scheduler_address) as mp:
            table = mp.class_table(key, 16, True, everything)
        assert len(table.facts) == 72
        with make_mapper(1, "dask", cl.scheduler_address, table=table) as mp:
            r = run_sweep(4, 16, FAST, mapper=mp.map, with_traces=True, starts=subset)
            assert mp.stats["classes"] == 72 and mp.stats["table_cpu_seconds"] > 0
        with make_mapper(1, "dask", cl.scheduler_address, table=table) as mp:
            with pytest.raises(InputError, match="other settings"):
                run_sweep(4, 20, FAST, mapper=mp.map, starts=[(0, 1, 2, 3)])
            with pytest.raises(InputError, match="other settings"):
                run_sweep(4, 16, replace(FAST, algorithm=get_algorithm("bug-no-free-path")), mapper=mp.map,
                          starts=[(0, 1, 2, 3)])
            # another state bound: the same decisions, so the table serves
            bounded = run_sweep(4, 16, replace(FAST, max_states=50), mapper=mp.map, starts=subset[:3])
            assert [s.positions for s in bounded.starts] == sorted(subset[:3])
    assert r.starts == [s for s in fast_4_16.starts if s.positions in set(subset)]
    with pytest.raises(InputError, match="dask backend"):
        make_mapper(2, table=table)


def test_a_sweep_chunk_gets_its_settings_once():
    key = dict(sweep_mod.settings_key(FAST), loop="auto", n=3)
    starts = starts_for("circle", 3, 12)
    one = parallel._run_sweep_chunk(sweep_mod.explore_one, parallel.Whole((key, 12, True)), starts)
    assert one == parallel._run_chunk(sweep_mod.explore_one, [(key, 12, p, True) for p in starts])


def test_bad_arguments():
    with pytest.raises(InputError):
        with make_mapper(2, "ray"):
            pass
    with pytest.raises(InputError):
        make_mapper(0)


# --- the compact loops against the generic one, start by start -------------------


class Stepper(Algorithm):
    """A frame-consistent toy: step towards the next robot clockwise in one's frame unless adjacent.

    It never stops on its own, so its state graphs have cycles (the fair-cycle search runs).
    """

    def look_circle(self, ring, i, o):
        p, m, n = ring.positions[i], ring.ticks, ring.n
        nxt = ring.positions[(i + o) % n]
        if (o * (nxt - p)) % m > 1:
            return Decision((p + o) % m, o, tuple(sorted((p + k * ring.side) % m for k in range(n))), "step")
        return None


def _snapshot(e):
    return (list(e.states), list(e.parent), list(e.edges), {k: set(v) for k, v in e.self_loops.items()},
            {k: (v.prop, v.src, v.dst, v.detail, v.cycle) for k, v in e.violations.items()},
            e.violation_counts, e.complete, e.goal_states, e.deadlocks, e.collision_states,
            e.n_states, e.n_transitions, e.verdicts(), {p: e.trace(p) for p in e.violations})


def _loops():
    out = ["python", "generic"]
    if numba_available():
        out.insert(0, "numba")
    return out


def _explore(loop, start, settings, sem, oracle):
    return _snapshot(explore_with(start, settings, sem, oracle, loop=loop))


CASES = [
    # algorithm, domain, n, m, rigid, delta, max_states
    ("paper", "circle", 4, 16, False, 1, 2_000_000),
    ("paper", "circle", 5, 20, False, 1, 2_000_000),
    ("paper", "circle", 4, 16, True, 1, 2_000_000),
    ("paper", "circle", 4, 12, False, 2, 2_000_000),
    ("paper", "circle", 5, 20, False, 1, 40),
    ("paper", "segment", 4, 16, False, 1, 2_000_000),
    ("paper", "segment", 3, 12, False, 2, 2_000_000),
    ("bug-no-free-path", "circle", 4, 16, False, 1, 2_000_000),
    ("bug-longer-arc", "circle", 4, 16, False, 1, 2_000_000),
    ("bug-orientation-tie", "circle", 4, 16, False, 1, 2_000_000),
    ("stepper", "circle", 3, 9, False, 1, 2_000_000),
    ("stepper", "circle", 3, 6, True, 1, 2_000_000),
]


@pytest.mark.parametrize("case", CASES, ids=lambda c: "-".join(map(str, c)))
def test_compact_loops_equal_the_generic_loop(case):
    name, domain, n, m, rigid, delta, max_states = case
    alg = Stepper("paper") if name == "stepper" else get_algorithm(name)
    spec = DomainSpec(domain, m)
    sem = Semantics(spec, "async", rigid, delta)
    settings = ExploreSettings(alg, domain, "async", rigid, delta, "fast", True, max_states)
    starts = starts_for(domain, n, m)
    rng = random.Random(hash(case) & 0xFFFF)
    sample = sorted(set(rng.sample(starts, min(8, len(starts))) + starts[:2] + starts[-2:]))
    oracles = {loop: CachedOracle(alg, spec) for loop in _loops()}  # one per loop, shared across starts
    for start in sample:
        got = {loop: _explore(loop, start, settings, sem, oracles[loop]) for loop in _loops()}
        for loop in got:
            assert got[loop] == got["generic"], (loop, start)


@pytest.mark.parametrize("loop", _loops())
def test_the_cycle_search_runs_only_while_terminates_is_undecided(loop, monkeypatch):
    # bug-longer-arc at 4 @ 16 breaks min_sum (so cycles are possible) both with and without deadlocks
    alg = get_algorithm("bug-longer-arc")
    spec = DomainSpec("circle", 16)
    sem, settings, oracle = Semantics(spec), ExploreSettings(alg), CachedOracle(alg, spec)
    import scheduler_explorer.loops.loop_generic as loop_generic

    searched, current = [], []
    module, name = {"generic": (loop_generic, "find_fair_cycle"), "python": (loop_compact, "find_fair_cycle"),
                    "numba": (loop_compiled, "fair_cycle_in_components")}[loop]
    real = getattr(module, name)
    monkeypatch.setattr(module, name, lambda *a, **k: searched.append(current[-1]) or real(*a, **k))
    got = {}
    for s in starts_for("circle", 4, 16):
        current.append(s)
        got[s] = explore_with(s, settings, sem, oracle, loop=loop)
    deadlocked = {s for s, e in got.items() if "terminates" in e.violations}
    cyclic = {s for s, e in got.items() if "min_sum" in e.violations} - deadlocked
    assert deadlocked and cyclic and not deadlocked & set(searched)
    assert all(e.violations["terminates"].cycle is None for e in got.values() if "terminates" in e.violations)
    assert set(searched) <= cyclic if loop == "python" else set(searched) == (cyclic if loop == "numba" else set(got) - deadlocked)


def test_symmetric_and_cyclic_cases_are_covered(monkeypatch):
    """The cases above do reach the group canonicalisation, collisions, deadlocks and fair cycles."""
    seen = set()
    for name, domain, n, m, rigid, delta, _ in CASES:
        alg = Stepper("paper") if name == "stepper" else get_algorithm(name)
        for start in starts_for(domain, n, m)[:30]:
            e = ex.explore_start(m, start, ExploreSettings(alg, domain, "async", rigid, delta))
            seen |= {"group"} if len(e.group) > 1 else set()
            seen |= {"collision"} if e.collision_states else set()
            seen |= {"deadlock"} if e.deadlocks else set()
            seen |= {"cycle"} if any(v.cycle for v in e.violations.values()) else set()
    assert seen == {"group", "collision", "deadlock", "cycle"}


def test_codec_successors_are_the_semantics():
    rng = random.Random(7)
    for domain, n, m, rigid, delta in [("circle", 4, 16, False, 1), ("circle", 5, 20, False, 2),
                                       ("circle", 3, 12, True, 1), ("segment", 4, 16, False, 1)]:
        spec = DomainSpec(domain, m)
        sem = Semantics(spec, "async", rigid, delta)
        oracle = CachedOracle(PAPER, spec)
        codec = AsyncCodec.get(sem, n)
        for start in rng.sample(starts_for(domain, n, m), 10):
            e = ex.explore_start(m, start, ExploreSettings(PAPER, domain, "async", rigid, delta))
            for state in list(e.states)[:200]:
                if len(set(r[0] for r in state)) < n:
                    continue  # a collision state is never expanded
                s = codec.pack(state)
                mask = sum(1 << r[0] for r in state)
                got = [(t[0], t[1], None if len(t) < 3 else codec.unpack(t[2]))
                       for t in codec.expand(s, codec.codes(s), mask, oracle.choices_mask(mask))]
                want = [("self" if t.self_loop else t.steps[0].action, t.actors[0],
                         None if t.self_loop else tuple(sorted(t.next))) for t in successors(sem, oracle, state)]
                kinds = {0: "self", 1: "look", 2: "move", 3: "stop"}
                assert [(kinds[k], i, nxt) for k, i, nxt in got] == want


# --- the pieces the fast paths rely on --------------------------------------------


def _old_ring_canonical(positions, m):
    from model.geometry import Transform

    n = len(positions)
    gaps = [(positions[(i + 1) % n] - positions[i]) % m for i in range(n)]
    best = best_key = None
    for i in range(n):
        g = tuple(gaps[i:] + gaps[:i])
        if best is None or g < best:
            best, best_key = g, (1, i)
        r = tuple(gaps[(i - 1 - k) % n] for k in range(n))
        if r < best:
            best, best_key = r, (-1, i)
    sign, i = best_key
    canon = [0]
    for g in best[:-1]:
        canon.append(canon[-1] + g)
    return tuple(canon), Transform(sign, (-sign * positions[i]) % m)


def test_ring_canonical_is_the_original_one():
    from itertools import combinations

    for n, m in [(3, 12), (4, 16), (4, 8), (6, 12), (5, 20)]:
        for rest in combinations(range(1, m), n - 1):
            pos = (0,) + rest
            assert ring_canonical(pos, m) == _old_ring_canonical(pos, m)


@pytest.mark.skipif(not numba_available(), reason="numba is not installed")
def test_compiled_canonical_form_is_the_oracles():
    import numpy as np

    rng = random.Random(3)
    for _ in range(3000):
        n = rng.randint(2, 7)
        m = n * rng.randint(1, 8)
        circle = rng.random() < 0.8
        npos = m if circle else m + 1
        if npos < n:
            continue
        pos = tuple(sorted(rng.sample(range(npos), n)))
        if circle and rng.random() < 0.3:  # rotationally symmetric configurations
            k = rng.choice([d for d in range(1, n + 1) if n % d == 0])
            base = rng.sample(range(m // k), n // k)
            pos = tuple(sorted({(b + j * (m // k)) % m for b in base for j in range(k)}))
        o = CachedOracle(PAPER, DomainSpec("circle" if circle else "segment", m))
        canon, t = o._canon(pos)
        from scheduler_explorer.loops.kernel import k_canon

        cm, sg, sh, anchor = k_canon(sum(1 << x for x in pos), n, m, circle,
                                     np.empty(n, np.int64), np.empty(4 * n, np.int64), np.empty(n, np.int64))
        assert (cm, sg, sh) == (sum(1 << x for x in canon), t.sign, t.shift)
        for k in range(n):
            v = sg * pos[(anchor + sg * k) % n] + sh
            assert (v % m if circle else v) == canon[k]


def _old_all_rings(n, m):
    from itertools import combinations

    seen, out = set(), []
    for rest in combinations(range(1, m), n - 1):
        c = Ring(m, (0,) + rest).canonical()
        if c.positions not in seen:
            seen.add(c.positions)
            out.append(c)
    return sorted(out, key=lambda r: r.positions)


def test_all_rings_is_the_original_enumeration():
    for n in range(2, 7):
        for m in range(n, 25 if n < 6 else 19, n):
            assert all_rings(n, m) == _old_all_rings(n, m)


def test_oracle_exact_caches_answer_as_the_class_cache():
    spec = DomainSpec("circle", 20)
    cached, naive = CachedOracle(PAPER, spec), NaiveOracle(PAPER, spec)
    for ring in all_rings(5, 20)[::7]:
        for r in range(0, 20, 3):
            pos = tuple(sorted((x + r) % 20 for x in ring.positions))
            mask = sum(1 << x for x in pos)
            assert cached.choices_mask(mask) == cached.choices(pos) == naive.choices(pos)
            assert cached.d_star_mask(mask) == cached.d_star(pos) == naive.d_star(pos)


def test_initial_state_packs_and_unpacks():
    sem = Semantics(DomainSpec("circle", 16))
    codec = AsyncCodec.get(sem, 4)
    s = initial_state((0, 1, 3, 5))
    assert codec.unpack(codec.pack(s)) == s
