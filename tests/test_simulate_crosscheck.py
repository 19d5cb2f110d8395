"""The simulator against the explorer: runs whose points all fall on ticks of k*m are paths of the
explorer's state graph on k*m ticks (reduction none, the generic loop: its states are concrete)."""

from __future__ import annotations

import functools
import random
from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from model.algorithms.real import RealDecisions
from model.algorithms.registry import get_algorithm
from model.geometry import all_rings
from scheduler_explorer.simulation.adversary import STRATEGIES, Adversary
from scheduler_explorer.simulation.continuous import apply, make_context
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.simulation.simulator import run_once

STARTS = [(3, 6, r.positions) for r in all_rings(3, 6)] + [(4, 8, r.positions) for r in all_rings(4, 8)] + \
         [(3, 9, r.positions) for r in all_rings(3, 9)]


@functools.cache
def explored(name: str, ticks: int, start: tuple[int, ...]) -> frozenset:
    e = explore_start(ticks, start, ExploreSettings(get_algorithm(name), reduction="none"), loop="generic")
    assert e.complete
    return frozenset(e.states)


def _tick_state(state, grid: int, delta_ticks: int) -> tuple:
    out = []
    for x, t, d, mv in state:
        if t is None:
            out.append((int(x * grid), -1, 0, 0))
        else:
            out.append((int(x * grid), int(t * grid), d, min(int(mv * grid), delta_ticks)))
    return tuple(out)


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(STARTS), st.sampled_from([1, 2]), st.sampled_from(STRATEGIES), st.integers(0, 10**6),
       st.sampled_from(["paper", "bug-no-free-path", "bug-orientation-tie"]))
def test_simulated_runs_on_ticks_are_explorer_paths(start, k, strategy, seed, name):
    n, m, pos = start
    grid = k * m
    alg = get_algorithm(name)
    delta = Fraction(1, grid)  # one tick of the fine grid: the explorer's delta = 1
    ctx = make_context(RealDecisions(alg), [Fraction(x, m) for x in pos], delta)
    # every point the adversary picks on the grid of k*m ticks: drawn units 1/(k*m), solved points
    # only where they fall on it (the run's grid may not exceed k*m)
    adv = Adversary(strategy, ctx, random.Random(seed), m, denominators=(k,), cap=grid)
    steps, how, _ = run_once(ctx, adv, 300)
    states = explored(name, grid, tuple(k * x for x in pos))
    state = tuple((x, None, 0, Fraction(0)) for x in ctx.start)
    assert _tick_state(state, grid, 1) in states
    for s in steps:
        before = state
        state, hit, moved = apply(ctx, state, s)
        if s.action == "move":
            assert (moved * grid).denominator == 1
            x, t, d, mv = before[s.robot]
            for j in range(1, int(moved * grid)):  # the ticks passed on the way are explorer states too
                mid = before[:s.robot] + (((x + d * Fraction(j, grid)) % 1, t, d, mv + Fraction(j, grid)),) + \
                    before[s.robot + 1:]
                assert _tick_state(mid, grid, 1) in states
        assert _tick_state(state, grid, 1) in states, (steps, s)
    assert how in ("goal", "deadlock", "collision", "unfinished")
