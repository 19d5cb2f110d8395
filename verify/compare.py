"""Several algorithms side by side on the same starts (``verify check --algorithm paper,repaired``), and what
"solved" means for a start."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.geometry import all_rings
from model.verdicts import Verdict
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import run_sweep
from verify.check import Z3_LABEL, CheckResult, decide_claims, run_check


def solved(start) -> bool:
    """Whether an explored start (``sweep.StartResult``) is solved: every property holds on every execution."""
    return all(Verdict(v) is Verdict.HOLDS for _, v in start.verdicts)


def invariant_on_ticks(c) -> bool:
    """Whether a start (its ``Classification``) has an invariant optimal polygon with every vertex on a tick.

    Only those can be reached on this grid: from a symmetric start the adversary can keep every Look
    symmetric (mirror robots look and move in turn), so the robots end on an invariant polygon; one
    with vertices on half ticks needs the grid of twice as many ticks.
    """
    return any(all(Fraction(v).denominator == 1 for v in poly) for poly in c.invariant_optimal_polygons)


@dataclass
class Comparison:
    """One ``CheckResult`` per algorithm, on the same starts (the first also ran the solver)."""

    results: list[CheckResult]

    @property
    def names(self) -> list[str]:
        return [r.settings.algorithm.name for r in self.results]

    @property
    def interrupted(self) -> bool:
        return any(r.interrupted for r in self.results)

    def solved_sets(self) -> list[set]:
        return [set() if r.circle is None else {s.positions for s in r.circle.starts if solved(s)} for r in self.results]

    def solved_table(self) -> dict[str, dict[str, int]]:
        """Per class: starts, invariant_optimal_polygon (the paper's premise), on ticks (one with tick vertices), and
        how many starts each algorithm solves."""
        first = self.results[0]
        sets = self.solved_sets()
        out: dict[str, dict[str, int]] = {}
        for pos, c in first.classifications.items():
            row = out.setdefault(c.subclass, {"starts": 0, "invariant_optimal_polygon": 0, "on_ticks": 0,
                                              **{n: 0 for n in self.names}})
            row["starts"] += 1
            row["invariant_optimal_polygon"] += int(c.has_invariant_optimal_polygon)
            row["on_ticks"] += int(invariant_on_ticks(c))
            for name, got in zip(self.names, sets):
                row[name] += int(pos in got)
        order = list(first.class_table())
        return {k: out[k] for k in order if k in out}

    def differences(self) -> dict[str, list[tuple[int, ...]]]:
        """Starts solved by one algorithm and not by another: ``"A not B"`` -> sorted starts."""
        sets = self.solved_sets()
        out = {}
        for i, a in enumerate(self.names):
            for j, b in enumerate(self.names):
                if i != j:
                    out[f"{a} not {b}"] = sorted(sets[i] - sets[j])
        return out

    def unsolved_without_tick_polygon(self) -> list[tuple[tuple[int, ...], str, list[str]]]:
        """Starts with no invariant optimal polygon on ticks (presumably unsolvable here; ``verify synthesize`` decides it): start, class,
        and for each algorithm the properties it violates there (collision_free and min_sum must hold)."""
        first = self.results[0]
        by_alg = [{} if r.circle is None else {s.positions: s for s in r.circle.starts} for r in self.results]
        out = []
        for pos, c in first.classifications.items():
            if invariant_on_ticks(c):
                continue
            bad = []
            for name, starts in zip(self.names, by_alg):
                s = starts.get(pos)
                bad.append("not explored" if s is None else
                           ", ".join(p for p, v in s.verdicts if Verdict(v) is Verdict.REFUTED) or "none")
            out.append((pos, c.subclass, bad))
        return sorted(out)


def run_compare(n: int, ticks: int, segment_length: int, settings: list[ExploreSettings], *, proofs: bool = True,
                progress=None, **kw) -> Comparison:
    """``run_check`` for each algorithm of ``settings`` on the same starts; the solver runs once (its claims
    do not depend on the algorithm) and every ledger gets its results."""
    results: list[CheckResult] = []
    for k, s in enumerate(settings):
        res = run_check(n, ticks, segment_length, s, proofs=proofs and k == 0, progress=_labelled(progress, s.algorithm.name), **kw)
        if k > 0:
            res.z3, res.z3_error = results[0].z3, results[0].z3_error
            res.claims = decide_claims(res, proofs)
        results.append(res)
        if res.interrupted:
            break
    return Comparison(results)


def _labelled(progress, name: str):
    """``progress`` with the algorithm's name on every sweep's label (the solver's runs once, unlabelled)."""
    if progress is None:
        return None

    def report(label, *rest):
        progress(label if label == Z3_LABEL else f"{label} ({name})", *rest)
    return report


def solved_starts(n: int, ticks: int, cls: str, algorithm: str = "repaired") -> tuple[tuple[int, ...], ...]:
    """The starts of class ``cls`` (a subclass name: "I3", "I1''", ...) of n robots on ``ticks`` that
    ``algorithm`` solves (every property holds on every ASYNC, non-rigid, delta = 1 execution)."""
    starts = [r.positions for r in all_rings(n, ticks) if classify(r).subclass == cls]
    sweep = run_sweep(n, ticks, ExploreSettings(get_algorithm(algorithm)), starts=starts, with_traces=False)
    return tuple(s.positions for s in sweep.starts if solved(s))
