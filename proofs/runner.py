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
# At most this much of it on the whole query, after the implicant (``_Implicant``): there the grid searches
# of the one-move claims at n = 8 used all 10 s and found nothing; on the implicant they take under a second.
FULL_QUERY_SECONDS = 3.0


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


_CMP = {z3.Z3_OP_LT: (lambda a, b: a < b, lambda a, b: a >= b), z3.Z3_OP_LE: (lambda a, b: a <= b, lambda a, b: a > b),
        z3.Z3_OP_GT: (lambda a, b: a > b, lambda a, b: a <= b), z3.Z3_OP_GE: (lambda a, b: a >= b, lambda a, b: a < b)}


class _Implicant:
    """A conjunction of linear constraints, true in ``model``, that implies the formulas it is given.

    The model picks one branch of every ``If`` and one true disjunct of every ``Or``: the
    constraints saying so cut out a polyhedron around the model's point inside the set of
    counterexamples.  Searching it for a point on a small grid is plain linear arithmetic, where
    the whole query (the one-move claims at n = 8) spent the tidying budget without one.
    A node of any other kind is kept whole, which is still implied; Booleans keep their values.
    """

    def __init__(self, model: z3.ModelRef):
        self.model, self.out, self._seen, self._terms = model, [], set(), {}

    def _true(self, e) -> bool:
        return z3.is_true(self.model.eval(e, model_completion=True))

    def term(self, e):
        """e with every ``If`` replaced by the branch the model takes (its condition recorded)."""
        key = e.get_id()
        if key not in self._terms:
            if z3.is_app_of(e, z3.Z3_OP_ITE):
                c = e.arg(0)
                taken = self._true(c)
                self.formula(c, taken)
                self._terms[key] = self.term(e.arg(1) if taken else e.arg(2))
            elif z3.is_app(e) and e.num_args() > 0 and not z3.is_bool(e):
                self._terms[key] = e.decl()(*[self.term(a) for a in e.children()])
            else:
                self._terms[key] = e
        return self._terms[key]

    def formula(self, e, value: bool = True) -> None:
        """Record constraints that imply ``e == value`` (true in the model)."""
        key = (e.get_id(), value)
        if key in self._seen:
            return
        self._seen.add(key)
        if z3.is_true(e) or z3.is_false(e):
            return
        if z3.is_not(e):
            return self.formula(e.arg(0), not value)
        if z3.is_and(e) or z3.is_or(e):
            if z3.is_and(e) == value:  # every child has the value
                for a in e.children():
                    self.formula(a, value)
            else:  # one child has it
                self.formula(next(a for a in e.children() if self._true(a) == value), value)
            return
        if z3.is_implies(e):
            a, b = e.children()
            if value:
                return self.formula(a, False) if not self._true(a) else self.formula(b, True)
            self.formula(a, True)
            return self.formula(b, False)
        if z3.is_app_of(e, z3.Z3_OP_ITE):
            taken = self._true(e.arg(0))
            self.formula(e.arg(0), taken)
            return self.formula(e.arg(1) if taken else e.arg(2), value)
        if e.num_args() == 2 and z3.is_arith(e.arg(0)) and (e.decl().kind() in _CMP or z3.is_eq(e)):
            a, b = self.term(e.arg(0)), self.term(e.arg(1))
            if z3.is_eq(e):
                if value:
                    self.out.append(a == b)
                else:
                    self.out.append(a < b if self._true(a < b) else a > b)
            else:
                self.out.append(_CMP[e.decl().kind()][0 if value else 1](a, b))
            return
        if z3.is_eq(e) and z3.is_bool(e.arg(0)):
            for a in e.children():
                self.formula(a, self._true(a))
            return
        if z3.is_const(e) or e.decl().kind() in (z3.Z3_OP_PB_EQ, z3.Z3_OP_PB_LE, z3.Z3_OP_PB_GE):
            for a in e.children():
                self.formula(a, self._true(a))
        self.out.append(e if value else z3.Not(e))


def _implicant_solver(assertions, model: z3.ModelRef):
    """A fresh solver over ``_Implicant``'s constraints, every Boolean constant kept at its value; None if unsat."""
    imp = _Implicant(model)
    for a in assertions:
        imp.formula(a, True)
    s = z3.Solver()
    s.add(imp.out + [d() == model[d] for d in model.decls() if d.arity() == 0 and d.range() == z3.BoolSort()])
    s.set("timeout", 2000)
    return s if s.check() == z3.sat else None


def _satisfies(model: z3.ModelRef, assertions) -> bool:
    return assertions is None or z3.is_true(model.eval(z3.And(assertions), model_completion=True))


def _nicer_model(solver: z3.Solver, model: z3.ModelRef, n: int, budget: float, assertions=None):
    if _ticks(model, n) <= NICE_TICKS * n:
        return model
    deadline = time.perf_counter() + budget
    best = model
    # the implicant first (fast, but only around the model's point), then the whole query (slow) for a little while
    implicant = _implicant_solver(assertions, model) if assertions is not None else None
    for s, until in ((implicant, deadline), (solver, min(deadline, time.perf_counter() + FULL_QUERY_SECONDS))):
        if s is None or _ticks(best, n) <= NICE_TICKS * n:
            continue
        for search in (_on_grid, _pinned):
            candidate = search(s, best, n, until)
            if candidate is not None and _ticks(candidate, n) < _ticks(best, n) and _satisfies(candidate, assertions):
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
    if c is not None and c.z3 is None:
        # a ledger claim decided by other methods: name the command that decides it, not "unknown"
        command = "verify check --solvability" if c.synthesis and len(c.methods) == 1 else "verify check"
        raise InputError(f"claim '{claim_id}' has no Z3 query: {command} decides it (by {', '.join(c.methods)}); "
                         f"verify prove decides {', '.join(Z3_IDS)}")
    if c is None:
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
        values = q.extract(idx, _nicer_model(solver, solver.model(), n, budget, case))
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
        values = q.extract(idx, _nicer_model(solver, model, n, min(NICE_SECONDS, max(0.0, timeout - 5)), q.cases[idx]))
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
    """The premise is unsat (in every part of its split): True; satisfiable: False; undecided in time: None."""
    deadline = time.perf_counter() + seconds
    for w in q.premise_split or [None]:
        left = deadline - time.perf_counter()
        if left <= 0:
            return None
        s = _solver(q)
        s.set("timeout", max(1, int(left * 1000)))
        s.add(q.premise + ([] if w is None else [w]))
        r = s.check()
        if r != z3.unsat:
            return None if r == z3.unknown else False
    return True


def run_claims(n: int, claim_ids=None, timeout: float = 60, smt2_dir: str | None = None) -> list[ClaimResult]:
    """Every claim Z3 decides (or those named), in registry order."""
    ids = list(Z3_IDS if claim_ids is None else claim_ids)
    for cid in ids:
        _z3_claim(cid)
    if not isinstance(n, int) or n < 2:
        raise InputError(f"n must be an integer >= 2, got {n!r}")
    return [run_claim(cid, n, timeout, smt2_dir) for cid in ids]
