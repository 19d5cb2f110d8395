"""Off-grid moves are never silent: a planted algorithm whose targets fall on half ticks.

``Halfway`` is the paper's rule stopped half way: a function of real positions (grid-independent),
whose target is a half tick wherever the paper's move has an odd length.  Its HOLDS on 16 ticks
would be claims about runs the grid cannot hold, so every loop must report the first state with such
a Look and leave that start's HOLDS (and its liveness refutations) UNKNOWN.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction

import pytest

from model.algorithms.registry import Algorithm, get_algorithm
from model.errors import InputError
from model.verdicts import Verdict
from scheduler_explorer.sweeps import sweep
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec


@dataclass(frozen=True)
class Halfway(Algorithm):
    def decide_circle(self, v):
        d = super().decide_circle(v)
        if d is None:
            return None
        dist = d.target if d.direction == 1 else v.ticks - d.target
        half = Fraction(dist, 2)
        return replace(d, target=half if d.direction == 1 else v.ticks - half)


PAPER = get_algorithm("paper")
HALFWAY = Halfway(PAPER.name, PAPER.option_items)
LOOPS = ("generic", "python", "numba")


@pytest.mark.parametrize("loop", LOOPS)
def test_a_half_tick_target_is_reported_with_its_state(loop):
    e = explore_start(16, (0, 1, 2, 4), ExploreSettings(HALFWAY), loop=loop)
    assert e.off_grid is not None
    assert (e.off_grid.state, e.off_grid.positions) == (2, (0, 1, 2, 5))
    assert (e.off_grid.look.position, e.off_grid.look.target) == (5, Fraction(11, 2))
    assert e.off_grid.reason() == ("off-grid move at state 2 [0, 1, 2, 5]: the robot at tick 5 would move to the "
                                   "point 11/2, between two ticks; explore on 2·16 = 32 ticks")
    v = e.verdicts()
    assert Verdict.HOLDS not in v.values()
    # an "always" refutation is a path of real moves, so it stands; the rest is unknown
    assert v["target_invariance"] == Verdict.REFUTED and e.trace("target_invariance") is not None
    assert v["terminates"] == Verdict.UNKNOWN and e.trace("terminates") is None


@pytest.mark.parametrize("loop", LOOPS)
def test_an_off_grid_look_at_the_start(loop):
    e = explore_start(16, (0, 1, 3, 5), ExploreSettings(HALFWAY), loop=loop)
    assert (e.off_grid.state, e.off_grid.look.target) == (0, Fraction(29, 2))
    assert set(e.verdicts().values()) == {Verdict.UNKNOWN}


def test_the_naive_oracle_finds_it_too():
    e = explore_start(16, (0, 1, 2, 4), ExploreSettings(HALFWAY, cache=False), loop="generic")
    assert e.off_grid.state == 2


def test_grid_algorithms_pay_nothing_and_report_nothing():
    e = explore_start(16, (0, 1, 2, 4), ExploreSettings(PAPER))
    assert e.off_grid is None and e.oracle.saw_off_grid is False
    assert e.verdict("min_sum") == Verdict.HOLDS  # on 16 ticks: it fails on 32 (docs/real-circle.md)


def test_the_oracle_never_rounds_and_keeps_the_exact_point():
    o = CachedOracle(HALFWAY, DomainSpec("circle", 16))
    choices = o.choices((0, 1, 3, 5))
    assert choices[0] == (None,)  # robot 0's Look is listed as null for the loops ...
    assert [(k.position, k.target) for k in o.off_grid_at((0, 1, 3, 5))] == [(0, Fraction(29, 2))]  # ... and kept
    # the same class elsewhere on the ring: mapped back exactly
    assert [(k.position, k.target) for k in o.off_grid_at((4, 5, 7, 9))] == [(4, Fraction(5, 2))]  # 29/2 + 4, mod 16


def test_class_facts_carry_the_off_grid_looks_to_other_oracles():
    a = CachedOracle(HALFWAY, DomainSpec("circle", 16))
    canon = a.canonical((0, 1, 3, 5))
    b = CachedOracle(PAPER, DomainSpec("circle", 16))  # its own algorithm is never asked: the facts are installed
    b.install({canon: a.class_facts(canon)})
    assert b.saw_off_grid and b.off_grid_at((0, 1, 3, 5)) == a.off_grid_at((0, 1, 3, 5))


def _halfway_sweeps(monkeypatch):
    # sweep workers rebuild the algorithm by name; this one exists in this module only
    monkeypatch.setattr(sweep, "get_algorithm", lambda name, options=None: HALFWAY)
    sweep._WORKERS.clear()


def test_a_sweep_records_the_reason_per_start(monkeypatch):
    _halfway_sweeps(monkeypatch)
    try:
        r = sweep.run_sweep(4, 16, ExploreSettings(HALFWAY), starts=[(0, 1, 2, 4), (0, 4, 8, 12)])
    finally:
        sweep._WORKERS.clear()
    by = {s.positions: s for s in r.starts}
    assert by[(0, 1, 2, 4)].off_grid.startswith("off-grid move at state 2 ")
    assert by[(0, 4, 8, 12)].off_grid is None  # already uniform: no Look moves
    assert by[(0, 4, 8, 12)].verdict("min_sum") == Verdict.HOLDS


def test_summaries_refuse_what_they_cannot_track(monkeypatch):
    _halfway_sweeps(monkeypatch)
    try:
        with pytest.raises(InputError, match="do not track off-grid moves"):
            sweep.run_sweep(4, 16, ExploreSettings(HALFWAY), starts=[(0, 1, 2, 4)], shared=True)
    finally:
        sweep._WORKERS.clear()
