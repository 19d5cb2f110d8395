"""The refinement ladder: the starts of one grid, scaled onto finer grids and explored on each.

A start C of the m-tick grid is, scaled by k, the same configuration on k·m ticks: the rung k of
C.  Its executions there are those whose stops are multiples of 1/(k·m) of a turn (δ stays the
same number of ticks on every rung, so it is 1/(k·m) of a turn at the default δ = 1).  For an
algorithm that is a function of real positions the rungs are finer and finer looks at the same
real-circle problem; ``model.scope`` says in words what their verdicts cover.

How the rungs combine, per start and property (``model.verdicts.combine``): REFUTED when any rung
refutes it (the witness is that rung's execution), HOLDS only when every rung holds, UNKNOWN
otherwise (a rung not reached, after an interrupt, counts as UNKNOWN).  *Stable*: every rung of the
ladder was explored and gave the same verdict.

The rungs are sweeps (``sweep.run_sweep``) of the scaled starts only: the ladder of 4 @ 16 with
K = 3 explores 72 starts on 48 ticks, not the 2,168 starts that grid has.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from model.errors import InputError
from model.geometry import all_rings
from model.verdicts import Verdict, combine
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.loops.settings import ExploreSettings
from scheduler_explorer.sweeps.sweep import StartResult, SweepResult, run_sweep

LADDER_REFUSES_TABLE = ("--ladder explores the starts on finer grids, and a decision table (table:FILE) belongs to "
                        "the grid it was made on")


def scaled(positions: Sequence[int], k: int) -> tuple[int, ...]:
    """The start scaled by k: the same configuration on k times the ticks."""
    return tuple(k * x for x in positions)


def check_ladder(K: int, settings: ExploreSettings) -> None:
    """InputError unless a ladder of K rungs can run with ``settings``."""
    if isinstance(K, bool) or not isinstance(K, int) or K < 1:
        raise InputError(f"--ladder must be a whole number of rungs, at least 1, got {K!r}")
    if K > 1 and settings.algorithm.table is not None:
        raise InputError(LADDER_REFUSES_TABLE)
    if K > 1 and settings.domain != "circle":
        raise InputError("--ladder refines the circle's grid; the segment has none to refine")


def combined_verdict(verdicts: Sequence[Verdict], rungs: int) -> Verdict:
    """The ladder's verdict from the rungs' (coarse first; fewer than ``rungs`` when the ladder stopped early)."""
    vs = tuple(verdicts)
    return combine(vs if len(vs) == rungs or Verdict.REFUTED in vs else (*vs, Verdict.UNKNOWN))


def is_stable(verdicts: Sequence[Verdict], rungs: int) -> bool:
    """Whether every one of the ``rungs`` was explored and gave the same verdict."""
    vs = tuple(verdicts)
    return len(vs) == rungs and len(set(vs)) == 1


@dataclass(frozen=True)
class StartLadder:
    """One start of the coarse grid on every rung: ``results[k-1]`` explored it scaled by k on k·m ticks."""

    positions: tuple[int, ...]  # on the coarse grid
    ticks: int  # m
    rungs: int  # K, the rungs asked for; ``results`` is shorter when an interrupt stopped the ladder
    results: tuple[StartResult, ...]

    @property
    def cls(self) -> str:
        return self.results[0].cls

    def rung_ticks(self) -> tuple[int, ...]:
        return tuple(k * self.ticks for k in range(1, len(self.results) + 1))

    def verdicts(self, prop: str | Sequence[str]) -> tuple[Verdict, ...]:
        """The verdict of ``prop`` on each rung explored, coarse first; of several properties, all of them
        together (``combine``: a claim's verdict on the start)."""
        props = (prop,) if isinstance(prop, str) else tuple(prop)
        return tuple(combine(Verdict(r.verdict(p)) for p in props) for r in self.results)

    def verdict(self, prop: str) -> Verdict:
        return combined_verdict(self.verdicts(prop), self.rungs)

    def stable(self, prop: str) -> bool:
        return is_stable(self.verdicts(prop), self.rungs)

    def witness_rung(self, prop: str) -> int | None:
        """k of the first rung that refutes ``prop``, or None."""
        return next((k for k, v in enumerate(self.verdicts(prop), 1) if v is Verdict.REFUTED), None)

    def off_grid(self) -> str | None:
        """The first rung's reason why an off-grid move left it UNKNOWN, if any did."""
        return next((r.off_grid for r in self.results if r.off_grid), None)

    def combined(self) -> StartResult:
        """The start as one result: the combined verdicts, each refuted property's trace from its witness rung
        (on that rung's ticks and scaled positions), states and transitions summed over the rungs."""
        traces = []
        for prop in PROPERTY_NAMES:
            k = self.witness_rung(prop)
            if k is not None:
                traces += [(p, t) for p, t in self.results[k - 1].traces if p == prop]
        first = self.results[0]
        return replace(first, states=sum(r.states for r in self.results),
                       transitions=sum(r.transitions for r in self.results),
                       complete=len(self.results) == self.rungs and all(r.complete for r in self.results),
                       verdicts=tuple((p, self.verdict(p)) for p in PROPERTY_NAMES), traces=tuple(traces),
                       off_grid=self.off_grid())


@dataclass(frozen=True)
class Ladder:
    """Every start of the m-tick grid (or the ones asked for) on rungs k·m, k = 1..K."""

    n: int
    ticks: int  # m
    rungs: int  # K
    starts: tuple[StartLadder, ...]
    seconds: tuple[float, ...]  # per rung explored
    states: tuple[int, ...]  # per rung explored
    interrupted: bool = False

    def rung_ticks(self) -> tuple[int, ...]:
        return tuple(k * self.ticks for k in range(1, self.rungs + 1))

    def by_positions(self) -> dict[tuple[int, ...], StartLadder]:
        return {s.positions: s for s in self.starts}

    def changed(self, prop: str | Sequence[str], among=None) -> tuple[StartLadder, ...]:
        """The starts (whose positions are in ``among``, default all) whose verdict of ``prop`` (or of several
        properties together) differs between the rungs explored."""
        return tuple(s for s in self.starts if (among is None or s.positions in among) and len(set(s.verdicts(prop))) > 1)

    def combined_sweep(self, first: SweepResult) -> SweepResult:
        """``first`` (the coarse sweep) with every start's combined result (``StartLadder.combined``)."""
        return replace(first, starts=[s.combined() for s in self.starts], interrupted=first.interrupted or self.interrupted)


def run_ladder(n: int, ticks: int, settings: ExploreSettings, rungs: int, starts=None, *,
               first: SweepResult | None = None, first_seconds: float = 0.0, mapper_factory: Callable | None = None,
               progress: Callable | None = None, with_traces: bool = True) -> Ladder:
    """Explore ``starts`` (default: every start of ``ticks``) scaled by k on k·ticks, for k = 1..``rungs``.

    ``first``: the sweep of rung 1, already run (``verify check`` runs it anyway) in ``first_seconds``, or None
    to run it here.
    ``mapper_factory()``: a context manager with ``map`` (``parallel.make_mapper``), one per rung; None runs
    in this process.  ``progress(rung_ticks, done, total, result)`` is ``run_sweep``'s, per rung.
    An interrupted rung ends the ladder: the starts keep the rungs they have (``Ladder.interrupted``).
    """
    check_ladder(rungs, settings)
    if first is not None:
        starts = [s.positions for s in first.starts]
    elif starts is None:
        starts = [r.positions for r in all_rings(n, ticks)]
    starts = [tuple(p) for p in starts]
    per: dict[tuple[int, ...], list[StartResult]] = {p: [] for p in starts}
    seconds, states, interrupted = [], [], False
    for k in range(1, rungs + 1):
        t0 = time.perf_counter()
        if k == 1 and first is not None:
            sweep = first
        else:
            sweep = _sweep(n, k * ticks, settings, [scaled(p, k) for p in starts], mapper_factory, progress, with_traces)
        back = {scaled(p, k): p for p in starts}
        for r in sweep.starts:
            per[back[r.positions]].append(r)
        seconds.append(first_seconds if k == 1 and first is not None else time.perf_counter() - t0)
        states.append(sweep.total_states)
        if sweep.interrupted:
            interrupted = True
            break
    done = tuple(StartLadder(p, ticks, rungs, tuple(rs)) for p, rs in sorted(per.items()) if rs)
    return Ladder(n, ticks, rungs, done, tuple(seconds), tuple(states), interrupted)


def explore_ladder(ticks: int, positions: Sequence[int], settings: ExploreSettings, rungs: int,
                   progress: Callable | None = None, explore: Callable | None = None, **kw) -> tuple:
    """One start on every rung: ``explore`` (default ``explorer.explore_start``) of the start scaled by k on
    k·ticks, k = 1..``rungs`` (``kw`` goes to each), as a tuple of ``Exploration``s, coarse first;
    ``progress(rung_ticks, exploration, seconds)`` after each rung."""
    if explore is None:
        from scheduler_explorer.loops.explorer import explore_start as explore

    check_ladder(rungs, settings)
    out = []
    for k in range(1, rungs + 1):
        t0 = time.perf_counter()
        out.append(explore(k * ticks, scaled(positions, k), settings, **kw))
        if progress is not None:
            progress(k * ticks, out[-1], time.perf_counter() - t0)
    return tuple(out)


def _sweep(n, m, settings, starts, mapper_factory, progress, with_traces) -> SweepResult:
    cb = None if progress is None else (lambda done, total, r: progress(m, done, total, r))
    if mapper_factory is None:
        return run_sweep(n, m, settings, starts=starts, with_traces=with_traces, progress=cb)
    with mapper_factory() as mp:
        return run_sweep(n, m, settings, mapper=mp.map, starts=starts, with_traces=with_traces, progress=cb)
