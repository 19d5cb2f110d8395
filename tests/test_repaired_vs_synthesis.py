"""Issue 15's standard, machine-checked: the repaired algorithm solves every start that ``verify synthesize``
calls SOLVABLE, on the default grid of n = 4 and on finer ones, and the seven n = 6 I3 starts it once missed;
and, as the issue asks, every start synthesis leaves UNKNOWN that has an invariant optimal polygon on ticks.

Both sides are computed here, not pinned: synthesis decides each start (a table re-verified by the explorer,
or a re-checked certificate), and the repaired algorithm's sweep explores every start.  On 4 @ 32 the
standard is not met (docs/repaired-algorithm.md lists the starts missed).
"""

from __future__ import annotations

import pytest

from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.geometry import Ring, all_rings
from model.verdicts import Solvability
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import run_sweep
from synthesis.cegar import Budget
from synthesis.plan import Scope, decide
from verify.compare import invariant_on_ticks, solved


def _missed(n: int, ticks: int, starts=None) -> tuple[list, dict]:
    """The starts the repaired algorithm must solve and does not, and the count of each synthesis verdict."""
    starts = [r.positions for r in all_rings(n, ticks)] if starts is None else starts
    verdicts = decide(Scope(n, ticks, tuple(starts), finer=False), Budget(seconds=300)).starts
    counts: dict = {}
    for v in verdicts:
        counts[v.verdict] = counts.get(v.verdict, 0) + 1
    sweep = run_sweep(n, ticks, ExploreSettings(get_algorithm("repaired")), starts=starts, with_traces=False)
    ok = {s.positions for s in sweep.starts if solved(s)}
    def required(v) -> bool:
        return v.verdict is Solvability.SOLVABLE or (
            v.verdict is Solvability.UNKNOWN and invariant_on_ticks(classify(Ring(ticks, v.start))))

    return [v.start for v in verdicts if required(v) and v.start not in ok], counts


def test_every_solvable_start_of_4_at_16_is_solved():
    missed, counts = _missed(4, 16)
    assert missed == []
    assert counts == {Solvability.SOLVABLE: 57, Solvability.UNSOLVABLE: 15}


@pytest.mark.slow
@pytest.mark.parametrize("ticks, solvable", [(20, 125), (24, 221)])
def test_every_solvable_start_of_a_finer_4_grid_is_solved(ticks, solvable):
    missed, counts = _missed(4, ticks)
    assert missed == [] and counts[Solvability.SOLVABLE] == solvable


@pytest.mark.slow
def test_the_n6_i3_starts_synthesis_solves_are_solved():
    starts = [(0, 1, 2, 4, 5, 6), (0, 1, 2, 10, 11, 12), (0, 1, 3, 4, 6, 22), (0, 1, 3, 4, 7, 21),
              (0, 1, 3, 4, 8, 20), (0, 1, 3, 4, 9, 19), (0, 1, 3, 4, 10, 18)]
    missed, counts = _missed(6, 24, starts)
    assert missed == [] and counts == {Solvability.SOLVABLE: 7}
