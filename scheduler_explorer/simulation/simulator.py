"""``simulate``: seeded adversarial runs of a grid-independent algorithm on the real circle.

Each run starts from the start, lets one strategy of ``adversary`` pick steps of the continuous
semantics (``continuous``), checks every property on real positions after each step, and ends
when every robot is idle on a regular n-gon or in a deadlock, at a collision, or after
``max_steps`` steps (unfinished: neither a violation nor a proof of termination); see ``run_once``
for the violations it goes on after.  Runs take the
strategies in turn; run k draws from ``random.Random(seed * RUN_STRIDE + k)``, so a seed fixes
every run.  A violation keeps its steps; ``sim_trace.trace_of`` writes it as a ``trace@1`` trace.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from fractions import Fraction

from model.algorithms.real import RealDecisions
from scheduler_explorer.simulation.adversary import DENOMINATORS, REFINEMENT, STRATEGIES, Adversary
from scheduler_explorer.simulation.continuous import (
    Context, RealFinding, RealStep, all_idle, apply, check_end, check_step, choices_of, initial_state, make_context,
)
from scheduler_explorer.simulation.sim_trace import RealRecheck, RecheckError, recheck_witness, trace_of  # noqa: F401  (the API)

RUN_STRIDE = 1_000_003
ENDS = ("goal", "deadlock", "collision", "violation", "unfinished")  # how a run ends (run_once)
DEFAULT_MAX_STEPS = 2_000


def default_delta(m: int) -> Fraction:
    """δ when none is given: a quarter tick of the start's grid, 1/(4m) of a turn."""
    return Fraction(1, 4 * m)


@dataclass(frozen=True)
class SimSettings:
    """How to simulate; ``denominators`` and ``refinement`` bound the points the adversary uses."""

    strategies: tuple[str, ...] = STRATEGIES
    runs: int = 100
    seed: int = 0
    delta: Fraction | None = None  # fraction of a turn; None: default_delta(m)
    max_steps: int = DEFAULT_MAX_STEPS
    denominators: tuple[int, ...] = DENOMINATORS
    refinement: int = REFINEMENT  # a run's grid stays within refinement * m ticks
    stop_at_first: bool = False  # end a run at its first violation of any property (run_once)


@dataclass(frozen=True)
class SimViolation:
    """The first violation of one run: the steps up to it, and what the checks found."""

    prop: str
    strategy: str
    run: int
    steps: tuple[RealStep, ...]
    finding: RealFinding


@dataclass
class SimReport:
    start: tuple[Fraction, ...]
    m: int
    delta: Fraction
    ctx: Context
    runs: int = 0
    steps: int = 0
    runs_by_strategy: dict = field(default_factory=dict)
    ends: dict = field(default_factory=lambda: dict.fromkeys(ENDS, 0))
    counts: dict = field(default_factory=dict)  # property -> runs violating it
    first: dict = field(default_factory=dict)  # (property, strategy) -> the first SimViolation

    @property
    def violations(self) -> list[SimViolation]:
        return list(self.first.values())


def start_violation(ctx: Context) -> SimViolation | None:
    """At a start whose Looks name several polygons no polygon is fixed: two Looks that disagree."""
    if len(ctx.start_polygons) < 2:
        return None
    state = initial_state(ctx.start)
    seen: dict = {}
    for i in range(len(state)):
        for c in choices_of(ctx, state, i):
            if c is not None and c[2] not in seen and i not in {s.robot for s in seen.values()} and len(seen) < 2:
                seen[c[2]] = RealStep("look", i, c[0], c[1])
    steps = tuple(seen.values())
    return SimViolation("target_invariance", "start", 0, steps, RealFinding("target_invariance", ("polygons",)))


def run_once(ctx: Context, adversary: Adversary, max_steps: int, stop_at_first: bool = False):
    """(steps, how it ended: "goal" | "deadlock" | "collision" | "unfinished" | "violation", findings).

    ``findings`` maps each property violated to (number of steps up to its first violation, finding).
    A run goes on after a min_sum or target_invariance violation (the explorer's loops do too: a
    D* rise often follows an off-polygon Look) unless ``stop_at_first``; a collision ends it (the
    algorithms are undefined with two robots on a point), and so does its all-idle end."""
    state = initial_state(ctx.start)
    steps: list[RealStep] = []
    findings: dict = {}
    while len(steps) < max_steps:
        if all_idle(state):
            ended, finding = check_end(ctx, state)
            if ended:
                if finding is not None:
                    findings.setdefault(finding.prop, (len(steps), finding))
                return steps, "deadlock" if finding is not None and finding.prop == "terminates" else "goal", findings
        for st in adversary.next(state):
            after, hit, moved = apply(ctx, state, st)
            steps.append(st)
            finding = check_step(ctx, state, st, after, hit, moved)
            state = after
            if finding is not None:
                findings.setdefault(finding.prop, (len(steps), finding))
                if hit is not None:
                    return steps, "collision", findings
                if stop_at_first:
                    return steps, "violation", findings
            adversary.note(state, st)
    return steps, "unfinished", findings


def simulate(alg, start_ticks, m: int, settings: SimSettings, progress=None,
             decisions: RealDecisions | None = None) -> SimReport:
    """Runs of ``alg`` from the start (``start_ticks`` on m ticks); ``progress(report)`` after each run.

    ``alg`` must be grid-independent (``RealDecisions`` refuses the others, InputError).
    ``decisions``: a cache of ``alg``'s decisions to use (and fill), shared across starts."""
    for s in settings.strategies:
        if s not in STRATEGIES:
            raise ValueError(f"unknown strategy {s!r}")
    if decisions is None:
        decisions = RealDecisions(alg)
    elif decisions.alg != alg:
        raise ValueError("the decision cache belongs to another algorithm")
    delta = default_delta(m) if settings.delta is None else Fraction(settings.delta)
    ctx = make_context(decisions, [Fraction(x, m) for x in start_ticks], delta)
    rep = SimReport(ctx.start, m, delta, ctx)
    sv = start_violation(ctx)
    if sv is not None:
        rep.counts[sv.prop] = 1
        rep.first[(sv.prop, sv.strategy)] = sv
    cap = settings.refinement * m
    for k in range(settings.runs):
        strategy = settings.strategies[k % len(settings.strategies)]
        adv = Adversary(strategy, ctx, random.Random(settings.seed * RUN_STRIDE + k), m, settings.denominators, cap)
        steps, how, findings = run_once(ctx, adv, settings.max_steps, settings.stop_at_first)
        rep.runs += 1
        rep.steps += len(steps)
        rep.runs_by_strategy[strategy] = rep.runs_by_strategy.get(strategy, 0) + 1
        rep.ends[how] += 1
        for prop, (upto, finding) in findings.items():
            rep.counts[prop] = rep.counts.get(prop, 0) + 1
            if (prop, strategy) not in rep.first:
                rep.first[prop, strategy] = SimViolation(prop, strategy, k, tuple(steps[:upto]), finding)
        if progress is not None:
            progress(rep)
    return rep
