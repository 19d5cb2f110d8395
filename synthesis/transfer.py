"""A run of a coarse grid as a run of a finer one: learned clauses shared between the rungs of a ladder.

Scaled by q, a state of m ticks is a state of q·m ticks, and an ASYNC run is
still a run: a Look commits to the scaled target, a one-tick Move becomes q
one-tick Moves (the robot passes ticks that no robot holds, since every other
robot stands on a multiple of q), a Stop stays a Stop (the robot has moved at
least as many ticks as before, so δ allows it).  The violation carries over: a
collision, a deadlock, a goal reached at the wrong cost, a fair cycle avoiding the
goal are the same scaled; a coarse tick that does not lower D* by one is q fine
ticks that together do not lower D* (scaled by q) by q, and since D* changes by
at most one a tick, a first fine tick among them does not lower it by one: the
fine run ends there.  The choices the run needs are the coarse ones scaled
(``ladder.scaled_choices``): each is a candidate of the fine view.

``refine`` builds the fine trace with the smallest table of its needs (as
``cegar.clause_trace`` does), and keeps it only when ``replay`` reproduces it,
violation included: a refined clause is checked as a certificate's clause is, and
``certificate.recheck`` checks it again in any certificate it ends up in.  So a
fine rung starts from everything the coarser rungs dividing it learned.
SSYNC and FSYNC rounds are not refined (their clauses are left out).
"""

from __future__ import annotations

from model.algorithms.registry import Algorithm
from model.errors import InputError
from scheduler_explorer.codecs.trace import ReplayError, real_violation, replay, trace_dict
from scheduler_explorer.domain.oracle import DomainSpec, NaiveOracle
from scheduler_explorer.domain.semantics import Semantics, Step, apply_step, initial_state, positions_of
from synthesis.cegar import Clause, clause_trace, facts_of, literals_of
from synthesis.moves import to_table


def _fine_steps(trace: dict, q: int, m: int) -> tuple[list[Step], dict[int, int]]:
    """The steps on q·m ticks, and the fine index of every coarse step (its first fine step)."""
    steps, at = [], {}
    pos = list(trace["initial"])
    heading: dict[int, int] = {}  # the direction of each robot's pending move
    for k, st in enumerate(trace["steps"]):
        at[k] = len(steps)
        i = st["robot"]
        if st["action"] == "look":
            t = st.get("target")
            steps.append(Step("look", i, None if t is None else q * t, st.get("direction")))
            if t is not None:
                heading[i] = st["direction"]
        elif st["action"] == "move":
            x = q * pos[i]
            steps.extend(Step("move", i, to=(x + heading[i] * j) % (q * m)) for j in range(1, q + 1))
            pos[i] = st["to"]
        else:
            steps.append(Step("stop", i))
    at[len(trace["steps"])] = len(steps)
    return steps, at


def refine(clause: Clause, q: int, n: int, check: bool = False) -> Clause | None:
    """The clause's run on q times its ticks (module docstring), or None when it is not an ASYNC run; with
    ``check``, also None when it does not replay there (the tests replay every refined run; without it a
    refined clause is checked where it matters: a certificate's re-check replays every clause of its core,
    and a table is re-explored, so a wrong fact could cost a verdict, never make one)."""
    tr = clause.trace
    if tr["scheduler"] != "async" or q == 1:
        return clause if q == 1 else None
    m, fm = tr["ticks"], q * tr["ticks"]
    steps, at = _fine_steps(tr, q, m)
    lits = tuple((tuple(q * x for x in key), None if c is None else (q * c[0], c[1])) for key, c in clause.literals)
    alg = Algorithm("table:clause", (), to_table(dict(lits), n, fm))
    spec = DomainSpec("circle", fm)
    sem = Semantics(spec, "async", tr["rigid"], tr["delta"])
    oracle = NaiveOracle(alg, spec)
    start = tuple(q * x for x in tr["initial"])
    states = [initial_state(start)]
    for st in steps:
        states.append(apply_step(sem, states[-1], st))
    prop = tr["property"]
    if prop == "min_sum":  # the run ends at the first fine tick of the last Move that misses D*
        a = at[len(tr["steps"]) - 1]
        for j in range(a, len(steps)):
            if oracle.d_star(positions_of(states[j])) - oracle.d_star(positions_of(states[j + 1])) != 1:
                steps, states = steps[:j + 1], states[:j + 2]
                break
        else:
            return None
    loop = tr.get("loop_start")
    loop = None if loop is None else at[loop]
    detail = real_violation(prop, sem, oracle, start, states, steps, None, loop)
    d_star = [oracle.d_star(positions_of(s)) for s in states]
    fine = trace_dict(sem, alg, prop, start, steps, states, loop, None, d_star, detail)
    fine = clause_trace(fine, lits, n, fm)
    if check:
        try:
            replay(fine)
        except (ReplayError, InputError, ValueError):
            return None
    got = literals_of(fine, fm, dict(lits).get)
    if set(got) != set(lits):
        return None
    return Clause(got, start, prop, fine, tuple(facts_of(fine, fm, dict(got).get)))


def refined(clauses, q: int, n: int, check: bool = False) -> tuple[Clause, ...]:
    """Every clause that refines onto q times the ticks (``refine``), in order, without repeats."""
    out, seen = [], set()
    for c in clauses:
        f = refine(c, q, n, check)
        if f is not None and (f.start, f.literals, f.prop) not in seen:
            seen.add((f.start, f.literals, f.prop))
            out.append(f)
    return tuple(out)

