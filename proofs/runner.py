"""Run claims: solve the negation, turn a model into a witness, re-check it in model/."""

from __future__ import annotations

import os
import time
from fractions import Fraction
from math import lcm

import z3

from model.errors import InputError
from model.verdicts import Verdict
from proofs.registry import BY_ID, Z3_IDS
from proofs.verdict import Z3, ClaimResult

# A witness on a small grid is easier to read and cheaper to re-check.  Z3's
# first model usually is one; otherwise the real variables are constrained to
# multiples of 1/(g*n) for a small g (a brief mixed-integer query each), and
# failing that pinned one at a time to a nearby grid point.
GRIDS = (1, 2, 3, 4, 6, 12, 24)
NICE_TICKS = 4
# Seconds at most for that search: at n = 8 it used all of 30 s on several refuted claims without reaching
# NICE_TICKS, which put them near the 60 s of a claim.
NICE_SECONDS = 10.0


def _real_vars(model: z3.ModelRef):
    return sorted((d() for d in model.decls() if d.arity() == 0 and d.range() == z3.RealSort()), key=str)


def _val(model, x) -> Fraction:
    q = model.eval(x, model_completion=True)
    return Fraction(q.numerator_as_long(), q.denominator_as_long())


def _ticks(model, n) -> int:
    return lcm(n, *(_val(model, x).denominator for x in _real_vars(model)))


def _rv(q: Fraction):
    return z3.RealVal(f"{q.numerator}/{q.denominator}")


def _check(solver, extra, seconds):
    solver.push()
    solver.add(extra)
    solver.set("timeout", max(1, int(seconds * 1000)))
    r = solver.check()
    m = solver.model() if r == z3.sat else None
    solver.pop()
    return m


def _on_grid(solver, model, n, deadline):
    xs = _real_vars(model)
    for g in GRIDS:
        left = deadline - time.perf_counter()
        if left <= 0.2:
            return None
        den = g * n
        m = _check(solver, [x * den == z3.ToReal(z3.Int(f"__grid_{i}")) for i, x in enumerate(xs)], min(8.0, left))
        if m is not None:
            return m
    return None


def _pinned(solver, model, n, deadline):
    fixed = []
    for x in _real_vars(model):
        q = _val(model, x)
        tries = list(dict.fromkeys(Fraction(round(q * g * n), g * n) for g in GRIDS))
        for c in tries:
            left = deadline - time.perf_counter()
            if left <= 0.05:
                break
            m = _check(solver, fixed + [x == _rv(c)], min(1.0, left))
            if m is not None:
                model, q = m, c
                break
        fixed.append(x == _rv(q))
    return model


def _nicer_model(solver: z3.Solver, model: z3.ModelRef, n: int, budget: float):
    if _ticks(model, n) <= NICE_TICKS * n:
        return model
    deadline = time.perf_counter() + budget
    best = model
    for candidate in (_on_grid(solver, model, n, deadline), _pinned(solver, model, n, deadline)):
        if candidate is not None and _ticks(candidate, n) < _ticks(best, n):
            best = candidate
        if _ticks(best, n) <= NICE_TICKS * n:
            break
    return best


def _add_stats(acc: dict, solver: z3.Solver) -> None:
    """Sum z3's numeric statistics over the cases (max for memory)."""
    st = solver.statistics()
    for k in st.keys():
        v = st.get_key_value(k)
        if not isinstance(v, (int, float)):
            continue
        acc[k] = max(acc.get(k, 0), v) if "memory" in k else acc.get(k, 0) + v


def _smt2_name(claim_id: str, n: int, case: int | None) -> str:
    base = claim_id.replace(":", "_").replace("/", "_") + f"-n{n}"
    return base + (f"-case{case:03d}" if case is not None else "") + ".smt2"


def _z3_claim(claim_id: str):
    c = BY_ID.get(claim_id)
    if c is None or c.z3 is None:
        raise InputError(f"unknown claim '{claim_id}' (known: {', '.join(Z3_IDS)})")
    return c


def _result(claim_id: str, n: int, verdict: Verdict, seconds: float, witness: dict | None, reason: str,
            stats: dict) -> ClaimResult:
    vacuous = stats.get("vacuous", False) if verdict is Verdict.HOLDS else False
    return ClaimResult(claim_id, Z3, n, verdict, reason=reason, seconds=seconds,
                       counterexamples=int(verdict is Verdict.REFUTED), examples=(witness,) if witness else (),
                       vacuous=vacuous, statistics=stats)


def run_claim(claim_id: str, n: int, timeout: float = 60, smt2_dir: str | None = None) -> ClaimResult:
    """Z3's verdict on one claim of ``proofs.registry`` (by the query the registry names for it)."""
    from proofs.claims import QUERIES

    c = _z3_claim(claim_id)
    if not isinstance(n, int) or n < 2:
        raise InputError(f"n must be an integer >= 2, got {n!r}")
    t0 = time.perf_counter()
    q = QUERIES[c.z3_query](n)
    stats: dict = {"cases": len(q.cases), "build_seconds": round(time.perf_counter() - t0, 3)}
    return _solve(claim_id, n, q, t0, timeout, smt2_dir, stats)


def _solve(claim_id: str, n: int, q, t0: float, timeout: float, smt2_dir: str | None, stats: dict) -> ClaimResult:
    solve = 0.0
    for idx, case in enumerate(q.cases):
        left = timeout - (time.perf_counter() - t0)
        if left <= 0:
            return _result(claim_id, n, Verdict.UNKNOWN, time.perf_counter() - t0, None,
                           f"timeout after {idx} of {len(q.cases)} cases", stats)
        solver = _solver(q)
        solver.set("timeout", max(1, int(left * 1000)))
        solver.add(case)
        if smt2_dir:
            os.makedirs(smt2_dir, exist_ok=True)
            with open(os.path.join(smt2_dir, _smt2_name(claim_id, n, idx if len(q.cases) > 1 else None)), "w") as fh:
                # the same solver parameters, so that z3 on the file answers the same way
                fh.write("".join(f"(set-option :smt.{k} {v})\n" for k, v in q.params.items()) + solver.to_smt2())
        t1 = time.perf_counter()
        res = solver.check()
        solve += time.perf_counter() - t1
        _add_stats(stats, solver)
        stats["solve_seconds"] = round(solve, 3)
        if res == z3.unsat:
            continue
        if res != z3.sat:
            return _result(claim_id, n, Verdict.UNKNOWN, time.perf_counter() - t0, None,
                           f"solver: {solver.reason_unknown()} (case {idx + 1} of {len(q.cases)})", stats)
        budget = max(0.0, min(NICE_SECONDS, timeout - (time.perf_counter() - t0) - 5))
        values = q.extract(idx, _nicer_model(solver, solver.model(), n, budget))
        witness, failure, description = q.recheck(n, values)
        secs = time.perf_counter() - t0
        if failure is not None and q.fallback is not None:
            # The weaker negation's model is no counterexample: the exact query decides.
            q = q.fallback()
            stats = {"cases": len(q.cases), "build_seconds": stats["build_seconds"], "weaker_query_model_rejected": True}
            return _solve(claim_id, n, q, t0, timeout, smt2_dir, stats)
        if failure is not None:
            return _result(claim_id, n, Verdict.UNKNOWN, secs, witness, f"witness failed model re-check: {failure}", stats)
        return _result(claim_id, n, Verdict.REFUTED, secs, witness, description, stats)
    reason = "negation unsat" + (f" in all {len(q.cases)} cases" if len(q.cases) > 1 else "")
    if q.premise is not None:
        vac = _vacuous(q, min(10.0, max(1.0, timeout - (time.perf_counter() - t0))))
        stats["vacuous"] = vac
        if vac:
            reason += "; vacuous: no configuration satisfies the hypothesis"
        elif vac is None:
            reason += "; could not decide whether the hypothesis is satisfiable"
    return _result(claim_id, n, Verdict.HOLDS, time.perf_counter() - t0, None, reason, stats)


def run_joint(joint_id: str, n: int, timeout: float = 60, smt2_dir: str | None = None) -> list[ClaimResult]:
    """The members of a joint query (``claims.JOINTS``), in member order.

    Unsat proves them all.  A model is a counterexample to the members whose
    own case (same index) it satisfies -- each re-checked as ``run_claim``
    would -- and the other members are run alone.
    """
    from proofs.claims import JOINTS, QUERIES

    if joint_id not in JOINTS:
        raise InputError(f"unknown joint query '{joint_id}' (known: {', '.join(JOINTS)})")
    joint = JOINTS[joint_id]
    t0 = time.perf_counter()
    q = joint.build(n)
    stats: dict = {"cases": len(q.cases), "build_seconds": round(time.perf_counter() - t0, 3), "joint": joint_id}
    for idx, case in enumerate(q.cases):
        left = timeout - (time.perf_counter() - t0)
        solver = _solver(q)
        solver.set("timeout", max(1, int(left * 1000)))
        solver.add(case)
        res = solver.check() if left > 0 else z3.unknown
        _add_stats(stats, solver)
        if res == z3.unsat:
            continue
        model = solver.model() if res == z3.sat else None
        return [_member(cid, QUERIES[BY_ID[cid].z3_query](n), idx, model, n, timeout, smt2_dir) for cid in joint.members]
    secs = time.perf_counter() - t0
    reason = (f"negation unsat in all {len(q.cases)} cases, decided jointly: the disjunction of the negations of "
              + " and ".join(joint.members))
    return [_result(cid, n, Verdict.HOLDS, secs, None, reason, stats) for cid in joint.members]


def _member(cid: str, q, idx: int, model, n: int, timeout: float, smt2_dir) -> ClaimResult:
    if model is not None and idx < len(q.cases) and z3.is_true(model.eval(z3.And(q.cases[idx]), model_completion=True)):
        t0 = time.perf_counter()
        solver = _solver(q)
        solver.add(q.cases[idx])
        values = q.extract(idx, _nicer_model(solver, model, n, min(NICE_SECONDS, max(0.0, timeout - 5))))
        witness, failure, description = q.recheck(n, values)
        if failure is None:
            return _result(cid, n, Verdict.REFUTED, time.perf_counter() - t0, witness, description,
                           {"cases": len(q.cases), "from_joint_query": True})
    return run_claim(cid, n, timeout, smt2_dir)


def _solver(q) -> z3.Solver:
    s = z3.Solver()
    for k, v in q.params.items():
        s.set(k, v)
    return s


def _vacuous(q, seconds) -> bool | None:
    s = _solver(q)
    s.set("timeout", int(seconds * 1000))
    s.add(q.premise)
    r = s.check()
    return None if r == z3.unknown else r == z3.unsat


def run_claims(n: int, claim_ids=None, timeout: float = 60, smt2_dir: str | None = None) -> list[ClaimResult]:
    """Every claim Z3 decides (or those named), in registry order."""
    ids = list(Z3_IDS if claim_ids is None else claim_ids)
    for cid in ids:
        _z3_claim(cid)
    if not isinstance(n, int) or n < 2:
        raise InputError(f"n must be an integer >= 2, got {n!r}")
    return [run_claim(cid, n, timeout, smt2_dir) for cid in ids]
