"""``verify check``'s pipeline as a function: enumerate, explore, prove, decide every claim.

No printing: progress goes through a callback, results come back as data
(``CheckResult``) for ``verify.report`` to write and ``cmd_check`` to print.
"""

from __future__ import annotations

import math
import os
import time
from concurrent.futures import ProcessPoolExecutor, wait
from dataclasses import dataclass, field, replace

from model.classes import SUBCLASSES, classify
from model.geometry import Segment, all_rings
from model.scope import Scope, off_grid_line, scope_of, static_text, verdict_text
from model.verdicts import Solvability, Verdict
from proofs import enumeration
from proofs.registry import BY_ID, Z3_IDS
from proofs.verdict import ENUMERATION, EXPLORATION, SYNTHESIS, Z3, ClaimResult
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.ladder import Ladder, check_ladder, run_ladder
from scheduler_explorer.sweeps.parallel import end_pool, ignore_sigint
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.sweeps.sweep import SweepResult, run_sweep
from verify.common import trace_filename
from verify.real_circle import recheck_real
from verify.counts import Count, circle_start_count, segment_start_count, z3_case_count
from verify.ledger import CLAIMS, WITH_SOLVABILITY, LedgerRow

MAX_EXAMPLES = 20


def default_ticks(n: int) -> int:
    """4n ticks: every class that exists at n shows up, and n = 5 stays fast (406 starts)."""
    return 4 * n


def default_segment_length(n: int) -> int:
    """2n: the targets are the odd points, every start is a choice of n of the 2n+1 points."""
    return 2 * n


# --- how big a check is, before it starts ---------------------------------------------------------

# Memory one start holds for the whole run: its classification (0.75 to 1.1 KiB measured at n = 5 to 7)
# and its sweep result.  One stored state of an exploration: 5.6 GiB at 25,000,000 states (6 @ 36).
START_BYTES = 2048
STATE_BYTES = 240
# A start takes about 1 to 3 ms to classify and explore at n = 5 to 7, so a million starts is about
# half an hour, and its table alone 2 GiB; 7 @ 28 (21,287 starts) and n = 8 (164,109) stay under it.
MAX_STARTS = 1_000_000
# The assignment claims (r-02, r-2, r-2:value) have one Z3 case per bijection up to mirror, about
# (n-1)!/2, each built before the solver's timeout applies: 2,544 cases at n = 8 take 43 s to build,
# n = 9 (about 20,000) ten times as long, with the memory to match.
MAX_Z3_CASES = 10_000


@dataclass(frozen=True)
class WorkEstimate:
    """What ``run_check`` would do, known before it starts: see ``estimate_work``."""

    circle_starts: Count
    segment_starts: Count
    max_states: int
    z3_cases: Count | None  # None without proofs
    physical_memory: int | None

    @property
    def starts(self) -> Count:
        a, b = self.circle_starts, self.segment_starts
        if a.exact is not None and b.exact is not None:
            return Count.of(a.exact + b.exact)
        hi, lo = max(a.log10, b.log10), min(a.log10, b.log10)
        return Count(None, hi + math.log10(1 + 10 ** (lo - hi)))

    @property
    def states_at_most(self) -> Count:
        """Every start stores at least one state and at most the bound."""
        return self.starts.times(self.max_states)

    @property
    def table_bytes(self) -> Count:
        return self.starts.times(START_BYTES)

    @property
    def bound_bytes(self) -> int:
        """What one worker may hold for a start that reaches the state bound."""
        return self.max_states * STATE_BYTES

    def over(self) -> list[str]:
        """The limits the run would break, in words; empty when it may run."""
        out = []
        if self.starts > MAX_STARTS:
            out.append(f"more than {MAX_STARTS:,} starts")
        if self.z3_cases is not None and self.z3_cases > MAX_Z3_CASES:
            out.append(f"Z3 queries of more than {MAX_Z3_CASES:,} cases (--no-proofs skips them)")
        mem = self.physical_memory
        if mem is not None and (self.table_bytes > mem // 2 or self.bound_bytes > mem):
            out.append(f"more memory than this machine's {mem / 2 ** 30:.1f} GiB")
        return out


def physical_memory() -> int | None:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, OSError, ValueError):
        return None


def estimate_work(n: int, ticks: int, segment_length: int, max_states: int, proofs: bool) -> WorkEstimate:
    """Starts, states and memory of ``run_check(n, ticks, segment_length, ...)``, computed in microseconds."""
    return WorkEstimate(circle_start_count(n, ticks), segment_start_count(n, segment_length), max_states,
                        z3_case_count(n) if proofs else None, physical_memory())


@dataclass
class CheckResult:
    n: int
    ticks: int
    segment_length: int
    settings: ExploreSettings
    classifications: dict = field(default_factory=dict)  # positions -> Classification
    circle: SweepResult | None = None
    segment: SweepResult | None = None
    z3: list = field(default_factory=list)
    z3_error: str | None = None
    claims: list[LedgerRow] = field(default_factory=list)
    seconds: dict = field(default_factory=dict)
    interrupted: bool = False
    segment_skipped: str | None = None  # why the segment was not explored, when it was left out on purpose
    classified_all: bool = False  # False when an interrupt stopped the classification: the enumeration saw part
    solvability: object | None = None  # ``synthesis.plan.Decision`` of ``--solvability``, else None
    rungs: int = 1  # K of ``--ladder``: the circle's starts also explored scaled by k on k·ticks, k = 2..K
    ladder: Ladder | None = None  # with rungs > 1: every circle start on every rung (``scheduler_explorer.sweeps.ladder``)
    # Hook for the continuous simulator (scheduler_explorer.simulation.simulator): whether it re-executed a refuting trace in
    # continuous semantics and found the violation (True) or not (False), by ``verify.common.trace_filename``; a
    # trace absent here was not re-checked, and the report does not say it was (``model.scope.Scope.rechecked_real``).
    rechecked_real: dict = field(default_factory=dict)
    properties: tuple[str, ...] = PROPERTY_NAMES  # the explorer's properties asked (``--properties``)

    def real_scope(self, rechecked: bool | None = None) -> Scope:
        """What the explored verdicts cover on the real circle (``model.scope``)."""
        s = self.settings
        return scope_of(s.algorithm, self.ticks, self.rungs, s.delta, s.rigid, rechecked)

    @property
    def decided_circle(self) -> SweepResult | None:
        """The circle's sweep as the ledger decides it: with a ladder, each start's combined verdicts."""
        if self.ladder is None or self.circle is None:
            return self.circle
        return self.ladder.combined_sweep(self.circle)

    @property
    def circle_total(self) -> Count:
        return circle_start_count(self.n, self.ticks)

    @property
    def segment_total(self) -> Count:
        return segment_start_count(self.n, self.segment_length)

    def class_table(self) -> dict[str, dict]:
        """Per class: starts, how many have an invariant optimal polygon (the paper's premise, not
        solvability), and, only when synthesis decided it (``--solvability``), ``solvability``: per grid
        the number of starts SOLVABLE / UNSOLVABLE / UNKNOWN."""
        out: dict[str, dict] = {}
        for c in self.classifications.values():
            row = out.setdefault(c.subclass, {"starts": 0, "invariant_optimal_polygon": 0})
            row["starts"] += 1
            row["invariant_optimal_polygon"] += int(c.has_invariant_optimal_polygon)
        if self.solvability is not None:
            for v in self.solvability.starts:
                row = out[self.classifications[v.start].subclass]
                grids = row.setdefault("solvability", [])
                for k, verdict in v.grids:
                    cell = next((g for g in grids if g["ticks"] == k * self.ticks), None)
                    if cell is None:
                        cell = {"ticks": k * self.ticks, **{s.value: 0 for s in Solvability}}
                        grids.append(cell)
                    cell[verdict.value] += 1
        return {k: out[k] for k in SUBCLASSES if k in out}


def _z3_task(task, n, timeout) -> list:
    from proofs.claims import JOINTS
    from proofs.runner import run_claim, run_joint

    return run_joint(task, n, timeout) if task in JOINTS else [run_claim(task, n, timeout)]


def _z3_tasks() -> list[str]:
    """Claim ids and joint queries (``proofs.claims.JOINTS``) for the solver workers, slowest first.

    A ledger claim that the registry has decided by another claim's query is not sent: its result
    is that claim's, under its own id (``decide_claims``).  The workers finish together when the
    slowest tasks start first (the registry's ``Z3Query.rank``; a joint query ranks as its slowest member).
    """
    from proofs.claims import JOINTS

    ids = list(dict.fromkeys(c.z3_query for c in CLAIMS if c.z3 is not None))
    used = [j for j in JOINTS.values() if set(j.members) <= set(ids)]
    joined = {cid for j in used for cid in j.members}
    tasks = [j.id for j in used] + [cid for cid in ids if cid not in joined]

    def rank(task):
        ranks = [BY_ID[cid].z3.rank for cid in (JOINTS[task].members if task in JOINTS else (task,))]
        known = [r for r in ranks if r is not None]
        return min(known) if known else len(Z3_IDS)

    return sorted(tasks, key=rank)


def split_jobs(jobs: int, proofs: bool) -> tuple[int, int]:
    """``--jobs`` as a total of busy processes: (exploration workers, Z3 workers).  Z3 gets half (it is
    mostly the slower part), the exploration the rest; one exploration worker is this process itself.
    ``jobs`` = 1 with proofs: one of each, the solver started only once the exploration is done."""
    if not proofs:
        return jobs, 0
    z3 = max(1, jobs // 2)
    return max(1, jobs - z3), z3


def run_check(n: int, ticks: int, segment_length: int, settings: ExploreSettings, *, jobs: int = 1,
              proofs: bool = True, timeout: float = 60.0, progress=None, mapper_factory=None,
              solvability: float | None = None, synthesis_progress=None, ladder: int = 1,
              properties: tuple[str, ...] = PROPERTY_NAMES) -> CheckResult:
    """``solvability``: also decide every start's solvability (``verify synthesize``) with this many seconds
    per problem; ``synthesis_progress(text)`` hears what it decides.  ``ladder``: K, the circle's starts also
    explored scaled by k on k·ticks for k = 2..K (``scheduler_explorer.sweeps.ladder``), each rung a sweep with its
    progress labelled ``circle@TICKS``; the ledger decides each start by its combined verdict.
    ``properties``: the explorer's properties asked (``--properties``); a row that needs another one is
    refuted by those asked or left UNKNOWN, and is not asked (``LedgerRow.asked``)."""
    table = settings.algorithm.table
    if table is not None:
        table.check_grid(n, ticks)
    check_ladder(ladder, settings)
    res = CheckResult(n, ticks, segment_length, settings, rungs=ladder, properties=tuple(properties))
    t0 = time.perf_counter()
    # The solver runs in worker processes (its share of --jobs, ``split_jobs``) while this one explores;
    # with --jobs 1 it starts after the exploration, so that one process is busy at a time.
    z3_jobs = split_jobs(jobs, proofs)[1]
    pool = ProcessPoolExecutor(max_workers=z3_jobs, initializer=ignore_sigint) if proofs else None
    tasks = _z3_tasks() if pool else []
    z3_futures = [] if jobs == 1 else [pool.submit(_z3_task, task, n, timeout) for task in tasks]
    try:
        for ring in all_rings(n, ticks):
            res.classifications[ring.positions] = classify(ring)
        res.classified_all = True
        res.seconds["classify"] = time.perf_counter() - t0

        def sweep(domain, m, label):
            s = ExploreSettings(settings.algorithm, domain, settings.scheduler, settings.rigid, settings.delta,
                                settings.reduction, settings.cache, settings.max_states)
            cb = None if progress is None else (lambda done, total, r: progress(label, done, total, r))
            if mapper_factory is None:
                return run_sweep(n, m, s, with_traces=True, progress=cb)
            with mapper_factory() as mp:
                return run_sweep(n, m, s, mapper=mp.map, with_traces=True, progress=cb)

        t1 = time.perf_counter()
        res.circle = sweep("circle", ticks, "circle")
        res.seconds["explore_circle"] = time.perf_counter() - t1
        if ladder > 1 and not res.circle.interrupted:
            t1 = time.perf_counter()
            cb = None if progress is None else (lambda m, *rest: progress(f"circle@{m}", *rest))
            res.ladder = run_ladder(n, ticks, replace(settings, domain="circle"), ladder, first=res.circle,
                                    first_seconds=res.seconds["explore_circle"], mapper_factory=mapper_factory, progress=cb)
            res.seconds["explore_ladder"] = time.perf_counter() - t1
            res.interrupted = res.ladder.interrupted
        if res.circle.interrupted or res.interrupted:
            res.interrupted = True
        elif settings.algorithm.circle_only:  # a table, or a plug-in without decide_segment
            res.segment_skipped = f"not explored: {settings.algorithm.circle_only}"
        else:
            t1 = time.perf_counter()
            res.segment = sweep("segment", segment_length, "segment")
            res.seconds["explore_segment"] = time.perf_counter() - t1
            res.interrupted = res.segment.interrupted
        if solvability is not None and not res.interrupted:
            from synthesis.cegar import Budget
            from synthesis.ladder import decide_ladder
            from synthesis.plan import Scope, decide

            t1 = time.perf_counter()
            sc = Scope(n, ticks, tuple(res.classifications), settings.scheduler, settings.delta, settings.rigid)
            # with --ladder K synthesis decides the same rungs 1..K, else m and 2m ticks
            res.solvability = (decide_ladder(sc, ladder, Budget(seconds=solvability), progress=synthesis_progress)
                               if ladder > 1 else decide(sc, Budget(seconds=solvability), progress=synthesis_progress))
            res.seconds["synthesis"] = time.perf_counter() - t1
        if tasks and not z3_futures and not res.interrupted:  # --jobs 1: the solver's turn now
            z3_futures = [pool.submit(_z3_task, task, n, timeout) for task in tasks]
        if z3_futures and not res.interrupted:
            t1 = time.perf_counter()
            _wait_for_z3(z3_futures, tasks, progress)
            try:
                res.z3 = [r for f in z3_futures for r in f.result()]
            except Exception as e:  # a crashed solver process must not hide the other results
                res.z3_error = f"{type(e).__name__}: {e}"
            res.seconds["z3_wait"] = time.perf_counter() - t1
    except KeyboardInterrupt:
        res.interrupted = True
    finally:
        if pool is not None:
            if res.interrupted:  # what the solver finished before the interrupt is as good as any result
                res.z3 = [r for f in z3_futures if f.done() and not f.cancelled() and f.exception() is None
                          for r in f.result()]
            # Ctrl-C: the solver workers ignore SIGINT (no tracebacks); end them now.
            end_pool(pool, cancel=res.interrupted)
    if not res.interrupted:  # after Ctrl-C the finished work is written at once, not re-checked first
        t1 = time.perf_counter()
        res.rechecked_real = recheck_real(res)
        res.seconds["recheck_real"] = time.perf_counter() - t1
    res.claims = decide_claims(res, proofs)
    res.seconds["total"] = time.perf_counter() - t0
    return res


Z3_LABEL = "z3"
# How often the progress line hears from the wait for the solver: a query may take the whole --timeout,
# and a line that stands still that long looks like a hang.
Z3_HEARTBEAT_SECONDS = 1.0


@dataclass(frozen=True)
class Z3Progress:
    """``progress(Z3_LABEL, done, total, Z3Progress)`` while ``run_check`` waits for the solver's queries."""

    pending: tuple[str, ...]  # the queries not finished, slowest first (``_z3_tasks``)
    seconds: float  # since the wait began


def _wait_for_z3(futures, tasks, progress) -> None:
    t0 = time.perf_counter()
    pending = set(futures)
    while True:
        if progress is not None:
            left = tuple(t for f, t in zip(futures, tasks) if f in pending)
            progress(Z3_LABEL, len(futures) - len(pending), len(futures), Z3Progress(left, time.perf_counter() - t0))
        if not pending:
            return
        _, pending = wait(pending, timeout=Z3_HEARTBEAT_SECONDS)


def _scope(res: CheckResult, domain: str) -> str:
    s = res.settings
    sched = f"{s.scheduler}{' rigid' if s.rigid else f' non-rigid delta={s.delta}'}"
    if domain == "segment":
        return f"n={res.n}, segment [0,{res.segment_length}], {sched}"
    ladder = "" if res.rungs == 1 else f" and the ladder of {', '.join(str(k * res.ticks) for k in range(2, res.rungs + 1))}"
    return f"n={res.n}, {res.ticks} ticks{ladder}, {sched}"


def decide_claims(res: CheckResult, proofs: bool) -> list[LedgerRow]:
    z3_by_id = {r.id: r for r in res.z3}
    segs = [] if res.segment is None else [Segment(res.segment_length, s.positions) for s in res.segment.starts]
    out = []
    specs = CLAIMS if res.solvability is None else WITH_SOLVABILITY
    enumerated = _enumerate(res, specs)
    for spec in specs:
        methods: list[ClaimResult] = []
        traces = []
        if spec.enumeration == "circle":
            methods.append(enumerated[spec.id])
        elif spec.enumeration == "segment":
            # An interrupted run checks the segment starts it explored, not all of them: at n = 50 there
            # are too many to enumerate before the deadline.
            seg_done = res.segment is not None and not _stopped_early(res.segment, res.segment_total.exact)
            methods.append(enumeration.decide_segment(spec, segs, res.segment_length, res.n, max_examples=MAX_EXAMPLES,
                                                      interrupted=res.interrupted and not seg_done,
                                                      total=res.segment_total.exact))
        real = None
        if spec.classes:
            m, tr = _explored(res, spec)
            methods.append(m)
            traces = tr
            real = _real_circle(res, spec, m, tr)
        if spec.synthesis:
            methods.append(_synthesised(res, spec))
        for part in spec.parts:
            sub = _synthesised(res, BY_ID[part])
            methods.append(replace(sub, reason=f"{part}: {sub.reason}" if sub.reason else part))
        if spec.z3 is not None and proofs:
            methods.append(_z3_method(res, spec, z3_by_id))
        if real is None:  # decided without running the algorithm on the circle: what its methods cover
            real = static_text(res.n, z3=spec.z3 is not None and proofs,
                               enumeration_ticks=res.ticks if spec.enumeration == "circle" else None,
                               segment_length=res.segment_length if "segment" in (spec.enumeration, *spec.classes) else None,
                               synthesis_ticks=(res.ticks, 2 * res.ticks) if spec.synthesis or spec.parts else ())
        out.append(LedgerRow(spec, tuple(methods), tuple(traces), real, asked=not not_asked(res, spec)))
    return out


def not_asked(res: CheckResult, spec) -> list[str]:
    """The explorer's properties this claim needs that ``--properties`` left out."""
    return [p for p in spec.properties if p not in res.properties] if spec.classes else []


def _real_circle(res: CheckResult, spec, m: ClaimResult, traces) -> str | None:
    """What the exploration's verdict covers on the real circle (``model.scope``); None on the segment."""
    if spec.classes == ("segment",):
        return None
    if m.verdict is Verdict.REFUTED and traces:
        tr = traces[0][2]  # the coarsest rung's shortest witness (``_explored``'s order)
        return verdict_text(m.verdict, res.real_scope(res.rechecked_real.get(trace_filename(tr))),
                            witness_ticks=tr["ticks"])
    return verdict_text(m.verdict, res.real_scope(), reasons=[r for r in m.reason.split("; ") if r] if m.reason else ())


def _synthesised(res: CheckResult, spec) -> ClaimResult:
    """A solvability claim decided by synthesis on every grid (m and 2m ticks, or the rungs of ``--ladder``):
    refuted when a start of its classes gets the other verdict on some grid, holds when every start gets its
    verdict on all."""
    starts = [p for p, c in res.classifications.items() if spec.hypothesis(c)]
    rungs = (1, 2) if res.solvability is None else tuple(k for k, _ in res.solvability.starts[0].grids)
    grids = ", ".join(f"{k * res.ticks}" for k in rungs[:-1]) + f" and {rungs[-1] * res.ticks} ticks"
    scope = (f"{_scope(res, 'circle')}, every decision table of candidate moves (synthesis) for each of "
             f"{len(starts)} start(s) in {'/'.join(spec.synthesis)}, on {grids}")
    if not starts:
        return _method(res, spec, SYNTHESIS, Verdict.HOLDS, scope,
                       "vacuous: no start of this class at this n and tick count", vacuous=True)
    if res.solvability is None:
        return _method(res, spec, SYNTHESIS, Verdict.UNKNOWN, scope,
                       "not decided: verify check --solvability decides it", vacuous=None)
    per = {v.start: v for v in res.solvability.starts}
    other = Solvability.SOLVABLE if spec.impossible else Solvability.UNSOLVABLE
    bad = [list(s) for s in starts if other in dict(per[s].grids).values()]
    open_ = sum(1 for s in starts if Solvability.UNKNOWN in dict(per[s].grids).values())
    counts = []
    for k in rungs:
        got: dict[str, int] = {}
        for s in starts:
            w = str(dict(per[s].grids)[k])
            got[w] = got.get(w, 0) + 1
        counts.append(f"{k * res.ticks} ticks: " + ", ".join(f"{w} {c}" for w, c in sorted(got.items())))
    differ = [list(s) for s in starts if per[s].differs]
    note = "; ".join(counts) + (f"; the grids disagree on {differ}" if differ else "")
    verdict = Verdict.REFUTED if bad else (Verdict.UNKNOWN if open_ else Verdict.HOLDS)
    return _method(res, spec, SYNTHESIS, verdict, scope, note, len(bad), bad[:MAX_EXAMPLES])


def _stopped_early(sweep: SweepResult, total: int | None) -> bool:
    """Whether an interrupt left starts of the sweep out (one right after its last start leaves none)."""
    return sweep.interrupted and (total is None or len(sweep.starts) < total)


def _enumerate(res: CheckResult, specs) -> dict[str, ClaimResult]:
    """The enumeration's result of every circle claim in ``specs``, by id: one pass over the starts, whose
    claims share what they compute (``enumeration.decide_circles``)."""
    # After Ctrl-C the finished work must be written within the interrupt's grace (``cli.GRACE_SECONDS``),
    # and the enumeration alone takes longer than that at n = 6: it is left undecided, not run.
    specs = [spec for spec in specs if spec.enumeration == "circle"]
    if res.interrupted:
        return {spec.id: _method(res, spec, ENUMERATION, Verdict.UNKNOWN, _scope(res, "circle"), "interrupted before it ran")
                for spec in specs}
    got = enumeration.decide_circles(specs, res.classifications, res.ticks, res.n, interrupted=not res.classified_all,
                                     max_examples=MAX_EXAMPLES, total=res.circle_total.exact)
    return {spec.id: r for spec, r in zip(specs, got)}


def _explored(res: CheckResult, spec) -> tuple[ClaimResult, list]:
    domain = "segment" if spec.classes == ("segment",) else "circle"
    sweep = res.segment if domain == "segment" else res.decided_circle
    if sweep is None:
        if domain == "segment" and res.segment_skipped:
            return _method(res, spec, EXPLORATION, Verdict.UNKNOWN, _scope(res, domain), res.segment_skipped), []
        why = enumeration.not_reached("the run was interrupted before this sweep")
        return _method(res, spec, EXPLORATION, Verdict.UNKNOWN, _scope(res, domain), why, vacuous=None), []
    starts = []
    for s in sweep.starts:
        if domain == "segment":
            starts.append(s)
        elif res.classifications[s.positions].subclass in spec.classes:
            starts.append(s)
    asked = [p for p in spec.properties if p in res.properties]
    bad, unknown, off_grid, traces = [], 0, 0, []
    for s in starts:
        vs = [s.verdict(p) for p in asked]
        if Verdict.REFUTED in vs:
            bad.append(list(s.positions))
            for prop, tr in s.traces:
                if prop in asked:
                    traces.append((s.positions, prop, tr))
        elif Verdict.UNKNOWN in vs and s.off_grid:
            off_grid += 1
        elif Verdict.UNKNOWN in vs:
            unknown += 1
    total = (res.circle_total if domain == "circle" else res.segment_total).exact
    incomplete = _stopped_early(sweep, total)
    left_out = not_asked(res, spec)
    verdict = Verdict.REFUTED if bad else (Verdict.UNKNOWN if unknown or off_grid or incomplete or left_out
                                           else Verdict.HOLDS)
    note = f"not asked: --properties leaves out {', '.join(left_out)}" if left_out and not bad else ""
    # No start of the classes in a sweep that stopped early says nothing about the classes at this n.
    vacuous = None if incomplete and not starts else not starts
    if incomplete:
        note = (note + "; " if note else "") + enumeration.interrupted_reason(len(sweep.starts), total, len(starts), f"in {'/'.join(spec.classes)}")
    elif not starts:
        note = (note + "; " if note else "") + "vacuous: no start of these classes at this n and tick count"
    if unknown:
        note = (note + "; " if note else "") + f"{unknown} start(s) hit the state bound"
    if off_grid:
        note = (note + "; " if note else "") + off_grid_line(off_grid)
    if domain == "circle" and res.ladder is not None and res.ladder.interrupted:
        note = (note + "; " if note else "") + "interrupted: not every start was explored on every rung"
    scope = (f"{_scope(res, domain)}, every execution of {len(starts)} start(s) in {'/'.join(spec.classes)}, "
             f"properties {', '.join(asked) or 'none asked'}, algorithm {res.settings.algorithm.name}")
    # the coarsest grid's witnesses first (a ladder's finer rungs come after), then the shortest
    traces.sort(key=lambda t: (t[2]["ticks"], len(t[2]["steps"]), t[0], t[1]))
    return _method(res, spec, EXPLORATION, verdict, scope, note, len(bad), bad[:MAX_EXAMPLES], vacuous), traces


def _method(res: CheckResult, spec, method: str, verdict: Verdict, scope: str, note: str = "", counterexamples: int = 0,
            examples=(), vacuous: bool | None = False, **kw) -> ClaimResult:
    """A ledger method result; a method the registry calls narrower says so in its scope."""
    narrower = spec.narrower_scope(method)
    return ClaimResult(spec.id, method, res.n, verdict, scope + (f"; narrower: {narrower}" if narrower else ""), note,
                       counterexamples=counterexamples, examples=tuple(examples), vacuous=vacuous,
                       exact=narrower is None, **kw)


def _z3_method(res: CheckResult, spec, z3_by_id) -> ClaimResult:
    if res.z3_error:
        return _method(res, spec, Z3, Verdict.UNKNOWN, f"n={res.n}, real positions",
                       f"solver process failed: {res.z3_error}")
    r = z3_by_id.get(spec.z3_query)
    if r is None:
        return _method(res, spec, Z3, Verdict.UNKNOWN, f"n={res.n}, real positions",
                       enumeration.not_reached("the run was interrupted before the solver decided it") if res.interrupted
                       else "no Z3 encoding of this claim", vacuous=None if res.interrupted else False)
    return _method(res, spec, Z3, r.verdict, f"n={res.n}, every real configuration (Z3, {r.seconds:.1f} s)",
                   r.reason or "", r.counterexamples, r.examples, r.vacuous, seconds=r.seconds, statistics=r.statistics)
