"""``verify check``'s pipeline as a function: enumerate, explore, prove, decide every claim.

No printing: progress goes through a callback, results come back as data
(``CheckResult``) for ``verify.report`` to write and ``cmd_check`` to print.
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

from model.classes import classify
from model.geometry import Segment, all_rings, all_segments
from proofs import enumeration
from scheduler_explorer.explorer import ExploreSettings
from scheduler_explorer.parallel import end_pool, ignore_sigint
from scheduler_explorer.sweep import SweepResult, run_sweep
from verify.ledger import (
    CLAIMS, HOLDS, REFUTED, THM_MAIN_PARTS, UNKNOWN, ClaimResult, MethodResult, combine,
)

MAX_EXAMPLES = 20
# Enumeration checks whose hypothesis is a class: they hold vacuously when the class is empty.
VACUOUS_UNLESS = {
    "obs-two-on-los": ("I2",), "obs-multi-los": ("I5",), "lemma-extremal-rot": ("I4",), "obs-rot-no-unique": ("I4",),
    "lemma-8": ("I3",), "thm-main:I3": ("I3",), "thm-main:I6": ("I6",), "thm-main:I1": ("I1'", "I1''"),
    "thm-main:I2": ("I2",), "thm-main:I4": ("I4",), "thm-main:I5": ("I5",), "l-4": ("I1'", "I1''", "I2", "I4"),
}


def default_ticks(n: int) -> int:
    """4n ticks: every class that exists at n shows up, and n = 5 stays fast (406 starts)."""
    return 4 * n


def default_segment_length(n: int) -> int:
    """2n: the targets are the odd points, every start is a choice of n of the 2n+1 points."""
    return 2 * n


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
    claims: list[ClaimResult] = field(default_factory=list)
    seconds: dict = field(default_factory=dict)
    interrupted: bool = False

    def class_table(self) -> dict[str, dict[str, int]]:
        out: dict[str, dict[str, int]] = {}
        for c in self.classifications.values():
            row = out.setdefault(c.subclass, {"starts": 0, "solvable": 0})
            row["starts"] += 1
            row["solvable"] += int(c.solvable)
        order = ["I1'", "I1''", "I2", "I3", "I4", "I5", "I6"]
        return {k: out[k] for k in order if k in out}


# r-02:exists is encoded as the very same query as r-2:value (global optimum
# == min_i D_r_i), so the check runs it once and reports it under both ids.
Z3_ALIASES = {"r-02:exists": "r-2:value"}
# Slowest first, so two workers finish together (times at n = 5, 6).
Z3_ORDER = ("r-02+r-2:value", "r-2:value", "r-02", "thm-main:I3", "l-8", "thm-main:I2", "lemma-8", "thm-main:I5", "thm-main:I1",
            "r-2", "l-3", "thm-main:I4", "lem:n-robots", "l-4", "thm-main:I6", "r-1")


def _z3_task(task, n, timeout) -> list:
    from proofs.claims import JOINTS
    from proofs.runner import run_claim, run_joint

    return run_joint(task, n, timeout) if task in JOINTS else [run_claim(task, n, timeout)]


def _z3_tasks() -> list[str]:
    """Claim ids and joint queries (``proofs.claims.JOINTS``) for the solver workers, slowest first."""
    from proofs.claims import JOINTS

    ids = [c.id for c in CLAIMS if c.z3 and c.id not in Z3_ALIASES]
    used = [j for j in JOINTS.values() if set(j.members) <= set(ids)]
    joined = {cid for j in used for cid in j.members}
    tasks = [j.id for j in used] + [cid for cid in ids if cid not in joined]
    rank = {cid: k for k, cid in enumerate(Z3_ORDER)}
    return sorted(tasks, key=lambda t: rank.get(t, len(rank)))


def run_check(n: int, ticks: int, segment_length: int, settings: ExploreSettings, *, jobs: int = 1,
              proofs: bool = True, timeout: float = 60.0, progress=None, mapper_factory=None) -> CheckResult:
    res = CheckResult(n, ticks, segment_length, settings)
    t0 = time.perf_counter()
    # The solver runs in worker processes while this one explores: two by
    # default, since the exploration itself is mostly the faster part.
    pool = ProcessPoolExecutor(max_workers=max(2, jobs), initializer=ignore_sigint) if proofs else None
    z3_futures = [pool.submit(_z3_task, task, n, timeout) for task in _z3_tasks()] if pool else []
    try:
        for ring in all_rings(n, ticks):
            res.classifications[ring.positions] = classify(ring)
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
        if res.circle.interrupted:
            res.interrupted = True
        else:
            t1 = time.perf_counter()
            res.segment = sweep("segment", segment_length, "segment")
            res.seconds["explore_segment"] = time.perf_counter() - t1
            res.interrupted = res.segment.interrupted
        if z3_futures and not res.interrupted:
            t1 = time.perf_counter()
            try:
                res.z3 = [r for f in z3_futures for r in f.result()]
            except Exception as e:  # a crashed solver process must not hide the other results
                res.z3_error = f"{type(e).__name__}: {e}"
            res.seconds["z3_wait"] = time.perf_counter() - t1
    except KeyboardInterrupt:
        res.interrupted = True
    finally:
        if pool is not None:
            # Ctrl-C: the solver workers ignore SIGINT (no tracebacks); end them now.
            end_pool(pool, cancel=res.interrupted)
    res.claims = decide_claims(res, proofs)
    res.seconds["total"] = time.perf_counter() - t0
    return res


def _scope(res: CheckResult, domain: str) -> str:
    s = res.settings
    sched = f"{s.scheduler}{' rigid' if s.rigid else f' non-rigid delta={s.delta}'}"
    if domain == "segment":
        return f"n={res.n}, segment [0,{res.segment_length}], {sched}"
    return f"n={res.n}, {res.ticks} ticks, {sched}"


def decide_claims(res: CheckResult, proofs: bool) -> list[ClaimResult]:
    z3_by_id = {r.id: r for r in res.z3}
    for alias, target in Z3_ALIASES.items():
        if target in z3_by_id:
            z3_by_id[alias] = z3_by_id[target]
    segs = [] if res.segment is None else [Segment(res.segment_length, s.positions) for s in res.segment.starts]
    out = []
    for spec in CLAIMS:
        methods: list[MethodResult] = []
        traces = []
        if spec.enumeration == "circle":
            methods.append(_enumerate(res, spec.id))
        elif spec.enumeration == "segment":
            methods.append(_enumerate_segment(res, spec.id, segs))
        if spec.classes:
            m, tr = _explored(res, spec)
            methods.append(m)
            traces = tr
        if spec.id == "thm-main":
            for part in THM_MAIN_PARTS:
                sub = _enumerate(res, part)
                sub.note = f"{part}: {sub.note}" if sub.note else part
                methods.append(sub)
        if spec.z3 and proofs:
            methods.append(_z3_method(res, spec.id, z3_by_id))
        out.append(ClaimResult(spec, methods, traces))
    return out


def _enumerate(res: CheckResult, cid: str) -> MethodResult:
    check = enumeration.CIRCLE_CHECKS[cid]
    bad = []
    for pos, c in res.classifications.items():
        w = check(c)
        if w is not None:
            bad.append({"ticks": res.ticks, "positions": list(pos), "class": c.subclass, **w})
    verdict = REFUTED if bad else (UNKNOWN if res.interrupted and not res.classifications else HOLDS)
    vacuous = cid in VACUOUS_UNLESS and not any(c.subclass in VACUOUS_UNLESS[cid] for c in res.classifications.values())
    return MethodResult("enumeration", verdict, f"{_scope(res, 'circle').split(',')[0]}, every start at {res.ticks} ticks "
                        f"({len(res.classifications)} up to rotation and reflection)", len(bad), bad[:MAX_EXAMPLES],
                        "vacuous: no start of the class at this n and tick count" if vacuous else "")


def _enumerate_segment(res: CheckResult, cid: str, segs) -> MethodResult:
    check = enumeration.SEGMENT_CHECKS[cid]
    if not segs:
        segs = [s for s in all_segments(res.n, res.segment_length)]
    bad = []
    for seg in segs:
        w = check(seg)
        if w is not None:
            bad.append({"ticks": res.segment_length, "positions": list(seg.positions), **w})
    return MethodResult("enumeration", REFUTED if bad else HOLDS,
                        f"n={res.n}, every start on [0,{res.segment_length}] ({len(segs)} up to mirror)", len(bad), bad[:MAX_EXAMPLES])


def _explored(res: CheckResult, spec) -> tuple[MethodResult, list]:
    domain = "segment" if spec.classes == ("segment",) else "circle"
    sweep = res.segment if domain == "segment" else res.circle
    if sweep is None:
        return MethodResult("exploration", UNKNOWN, _scope(res, domain), note="not explored (interrupted)"), []
    starts = []
    for s in sweep.starts:
        if domain == "segment":
            starts.append(s)
        elif res.classifications[s.positions].subclass in spec.classes:
            starts.append(s)
    bad, unknown, traces = [], 0, []
    for s in starts:
        vs = [s.verdict(p) for p in spec.properties]
        if "violated" in vs:
            bad.append(list(s.positions))
            for prop, tr in s.traces:
                if prop in spec.properties:
                    traces.append((s.positions, prop, tr))
        elif "unknown" in vs:
            unknown += 1
    incomplete = sweep.interrupted
    verdict = REFUTED if bad else (UNKNOWN if unknown or incomplete else HOLDS)
    note = ""
    if not starts:
        note = "vacuous: no start of these classes at this n and tick count"
    if incomplete:
        note = (note + "; " if note else "") + f"interrupted after {len(sweep.starts)} starts"
    if unknown:
        note = (note + "; " if note else "") + f"{unknown} start(s) hit the state bound"
    scope = (f"{_scope(res, domain)}, every execution of {len(starts)} start(s) in {'/'.join(spec.classes)}, "
             f"properties {', '.join(spec.properties)}, algorithm {res.settings.algorithm.name}")
    traces.sort(key=lambda t: (len(t[2]["steps"]), t[0], t[1]))
    return MethodResult("exploration", verdict, scope, len(bad), bad[:MAX_EXAMPLES], note), traces


def _z3_method(res: CheckResult, cid: str, z3_by_id) -> MethodResult:
    if res.z3_error:
        return MethodResult("z3", UNKNOWN, f"n={res.n}, real positions", note=f"solver process failed: {res.z3_error}")
    r = z3_by_id.get(cid)
    if r is None:
        return MethodResult("z3", UNKNOWN, f"n={res.n}, real positions",
                            note="not run" if res.interrupted else "no Z3 encoding of this claim")
    v = getattr(r.verdict, "name", str(r.verdict))
    verdict = {"PROVED": HOLDS, "REFUTED": REFUTED}.get(v, UNKNOWN)
    ex = [r.witness] if r.witness else []
    return MethodResult("z3", verdict, f"n={res.n}, every real configuration (Z3, {r.seconds:.1f} s)",
                        1 if verdict == REFUTED else 0, ex, r.reason or "")


def overall(claims) -> str:
    return combine(c.verdict for c in claims)
