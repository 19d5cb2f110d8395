"""Deciding solvability class by class and start by start, on the tick grid and on the grid twice as fine.

For each class in scope one table must solve every start of the class (the
class's verdict).  When none does, or the budget runs out, each start of the
class is decided alone, so that every start gets its own verdict: a start is
SOLVABLE when some algorithm solves it, UNSOLVABLE when none does.

Grid dependence.  A verdict of the discretised model can depend on the tick
count: an optimal polygon on half ticks is out of reach on m ticks, and a finer
grid also lets the adversary stop robots at more points.  So every start is also
decided scaled by two on 2m ticks, and a start whose two verdicts differ is
flagged.

What the verdicts imply for the continuous problem.  SOLVABLE: the table solves
the start when robots sit on ticks and can be stopped only on ticks; on the
continuous circle the adversary stops robots anywhere, so it is not an algorithm
for the paper's model.  It does refute, for that start, any impossibility
argument whose adversary keeps the robots on ticks (the paper's proof of the I3
case uses SSYNC with rigid moves to grid vertices).  UNSOLVABLE: no algorithm
for the grid exists, which means every continuous algorithm loses against an
adversary that keeps the robots on ticks only if the algorithm's moves stay on
ticks, so it is evidence, not a proof, of continuous unsolvability; a continuous
algorithm may use points between ticks (the 2m verdict looks at half ticks).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from model.algorithms.registry import Algorithm
from model.algorithms.table import table_from_json
from model.classes import classify
from model.geometry import Ring
from model.verdicts import Solvability, Verdict
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start
from synthesis.cegar import GOALS, Budget, Problem, Result, synthesize
from synthesis.certificate import certificate, recheck


@dataclass(frozen=True)
class Scope:
    """What to decide: n robots on ``ticks`` ticks, these starts, these semantics."""

    n: int
    ticks: int
    starts: tuple[tuple[int, ...], ...]
    scheduler: str = "async"
    delta: int = 1
    rigid: bool = False
    finer: bool = True  # also decide every start scaled by two on 2 * ticks


@dataclass(frozen=True)
class StartVerdict:
    start: tuple[int, ...]
    cls: str
    verdict: Solvability  # on ``ticks``
    finer: Solvability | None  # the start scaled by two, on 2 * ticks

    @property
    def differs(self) -> bool:
        return self.finer is not None and self.finer != self.verdict

    @property
    def grids(self) -> tuple[tuple[int, Solvability], ...]:
        """(factor of the ticks, verdict) on every grid decided, coarse first (as ``ladder.StartLadder``)."""
        return ((1, self.verdict),) + (() if self.finer is None else ((2, self.finer),))


@dataclass(frozen=True)
class Decision:
    scope: Scope
    results: tuple[Result, ...]  # joint class problems and single starts, in the order decided
    starts: tuple[StartVerdict, ...]


def classes_of(starts, m: int, progress=None) -> dict[str, list[tuple[int, ...]]]:
    """The starts by class; ``progress(done, total)``, if given, after each start."""
    out: dict[str, list[tuple[int, ...]]] = {}
    for k, s in enumerate(starts):
        out.setdefault(classify(Ring(m, s)).subclass, []).append(s)
        if progress is not None:
            progress(k + 1, len(starts))
    return dict(sorted(out.items()))


def verified(result: Result) -> Result:
    """The result as reported: a table the plain explorer re-verifies from its JSON, a certificate that
    re-checks from its JSON; anything else is UNKNOWN, with the reason."""
    p = result.problem
    if result.verdict == Solvability.SOLVABLE:
        table = table_from_json(result.table().to_json())  # from its file's form, as a user loads it
        settings = ExploreSettings(Algorithm("table:synthesised", (), table), "circle", p.scheduler, p.rigid, p.delta)
        for s in p.starts:
            e = explore_start(p.ticks, s, settings)
            bad = [g for g in GOALS if e.verdict(g) is not Verdict.HOLDS]
            if bad:
                return _unknown(result, f"the found table fails its re-verification from {list(s)}: {', '.join(bad)}")
    elif result.verdict == Solvability.UNSOLVABLE:
        rc = recheck(certificate(result))
        if not rc.unsat:
            return _unknown(result, f"the certificate fails its re-check: {rc.problem}")
    return result


def _unknown(r: Result, reason: str) -> Result:
    return Result(r.problem, Solvability.UNKNOWN, (), r.clauses, r.iterations, r.seconds, r.explorations, r.states,
                  reason, r.learned)


def decide_rung(scope: Scope, factor: int, by_class: dict, budget: Budget, progress=None, clock=time.monotonic,
                hint=None, prior: tuple = ()) -> tuple[dict[tuple[int, ...], Solvability], list[Result]]:
    """Every start of ``by_class`` scaled by ``factor`` onto ``factor * scope.ticks`` ticks: on the start's own
    grid (factor 1) each class jointly, then alone every start of a class not solved jointly; on a finer grid
    every start alone (its verdicts are per start; a joint table there is costly and says no more).  Returns
    the verdict of every scaled start and the results in the order decided.  ``hint(start)``, if given, is
    the preferred table of a scaled start (``synthesize``'s ``hint``); ``prior``, clauses already known on
    this grid (a coarser rung's, refined)."""
    m = scope.ticks * factor
    got: dict[tuple[int, ...], Solvability] = {}
    results: list[Result] = []
    learned = tuple(prior)  # the runs learned so far on this grid: their facts hold for every problem on it
    for cls, originals in by_class.items():
        starts = [tuple(x * factor for x in s) for s in originals]
        if factor == 1 or len(starts) == 1:
            if progress:
                progress(f"{cls} on {m} ticks: {len(starts)} start(s) jointly")
            joint = verified(synthesize(Problem(scope.n, m, tuple(starts), f"class {cls}", scope.scheduler,
                                                scope.delta, scope.rigid), budget, clock=clock, prior=learned,
                                        hint=hint and _merged(hint, starts)))
            learned = joint.learned
            results.append(joint)
            if joint.verdict == Solvability.SOLVABLE or len(starts) == 1:
                for s in starts:
                    got[s] = joint.verdict
                continue
        for s in starts:
            if progress:
                progress(f"{cls} on {m} ticks: start {list(s)} alone")
            r = verified(synthesize(Problem(scope.n, m, (s,), f"start {','.join(map(str, s))}",
                                            scope.scheduler, scope.delta, scope.rigid), budget, clock=clock,
                                    prior=learned, hint=hint and hint(s)))
            learned = r.learned
            results.append(r)
            got[s] = r.verdict
    return got, results


def _merged(hint, starts) -> dict:
    out: dict = {}
    for s in starts:
        out.update(hint(s) or {})
    return out


def decide(scope: Scope, budget: Budget, progress=None, clock=time.monotonic, classified=None) -> Decision:
    """Every class of the scope on its grid and, with ``scope.finer``, scaled by two (``decide_rung``).
    ``progress(text)`` is told what is being decided, ``classified(done, total)`` how far the
    classification of the starts is."""
    results: list[Result] = []
    per_grid = []
    # scaling a start by two keeps its symmetries and its extremal robots, so its class: classify once
    by_class = classes_of(scope.starts, scope.ticks, classified)
    for factor in ((1, 2) if scope.finer else (1,)):
        got, rs = decide_rung(scope, factor, by_class, budget, progress, clock)
        results.extend(rs)
        per_grid.append(got)
    verdicts = []
    cls_of = {s: cls for cls, ss in by_class.items() for s in ss}
    for s in scope.starts:
        fine = per_grid[1][tuple(2 * x for x in s)] if scope.finer else None
        verdicts.append(StartVerdict(s, cls_of[s], per_grid[0][s], fine))
    return Decision(scope, tuple(results), tuple(verdicts))
