"""UNSOLVABLE certificates: the learned clauses with their runs, re-checkable from the file alone.

Format ``minsum-verify/synthesis-certificate@1`` (JSON)::

    {"format": ..., "n", "ticks", "scheduler", "delta", "rigid", "starts": [[...], ...],
     "clauses": [{"start": [...], "property": "min_sum",
                  "needs": [{"view": [0, 1, 5, 6], "move": {"target": 15, "direction": -1} | null}, ...],
                  "trace": <a minsum-verify/trace@1 trace>}, ...]}

A clause says: no table that makes every choice of ``needs`` solves ``start``,
because its ``trace`` is then a run of that table violating ``property``.  The
trace carries the smallest such table (only the moves of ``needs``; every other
view stays), so ``verify replay`` replays it as it is.

``recheck`` trusts nothing in the file but the semantics: it checks that every
trace's table is the table of its needs (so that the replay is a run of every
table making those choices, null Looks and fairness included), replays every
trace, derives the needs from the replayed run again (``cegar.literals_of``) and
compares, checks that the run starts where the clause says (a run from a start outside
the certificate's still gives single-step facts, learned while deciding another
problem on the same grid), recomputes every view's candidate moves from the model
(``moves.candidates``), cuts every run into single-step facts about reachable
states (``cegar.facts_of``: runs that pass through the same state, up to
isometry, share it), and asks a SAT solver whether some choice of one candidate
per view reaches no violation and no deadlock through those facts.  UNSAT is the
certificate's claim.
"""

from __future__ import annotations

from dataclasses import dataclass

from model.errors import InputError
from scheduler_explorer.codecs.trace import ReplayError, replay
from scheduler_explorer.domain.semantics import initial_state
from synthesis.cegar import Clause, Encoding, Result, facts_of, literals_of, state_key
from synthesis.moves import choice_from_json, choice_json, to_table

FORMAT = "minsum-verify/synthesis-certificate@1"


def certificate(result: Result) -> dict:
    p = result.problem
    return {"format": FORMAT, "n": p.n, "ticks": p.ticks, "scheduler": p.scheduler, "delta": p.delta,
            "rigid": p.rigid, "scope": p.scope, "starts": [list(s) for s in p.starts],
            "clauses": [clause_json(c) for c in result.clauses]}


def clause_json(c: Clause) -> dict:
    return {"start": list(c.start), "property": c.prop,
            "needs": [{"view": list(k), "move": choice_json(ch)} for k, ch in c.literals], "trace": c.trace}


@dataclass(frozen=True)
class Recheck:
    unsat: bool
    clauses: int
    views: int
    problem: str  # "" when every clause checked out, else what is wrong


def _fail(msg: str, clauses: int = 0) -> Recheck:
    return Recheck(False, clauses, 0, msg)


def recheck(cert) -> Recheck:
    """Re-derive UNSAT from the certificate alone (module docstring)."""
    from pysat.solvers import Solver

    if not isinstance(cert, dict) or cert.get("format") != FORMAT:
        raise InputError(f"not a {FORMAT} file")
    try:
        n, m = int(cert["n"]), int(cert["ticks"])
        sem = (str(cert["scheduler"]), int(cert["delta"]), bool(cert["rigid"]))
        starts = {tuple(int(x) for x in s) for s in cert["starts"]}
        clauses = list(cert["clauses"])
    except (KeyError, TypeError, ValueError):
        raise InputError("a certificate needs n, ticks, scheduler, delta, rigid, starts and clauses") from None
    if sem[0] == "fsync":
        return _fail("under FSYNC the candidate moves are not the only min-sum ones: no certificate can be complete")
    with Solver(name="glucose4") as solver:
        enc = Encoding(m, solver, lambda key: None)
        for st in sorted(starts):
            enc.start(state_key(initial_state(st), m))
        # a run from any start of the grid gives facts about states; only the certificate's starts are reached
        for k, c in enumerate(clauses):
            try:
                tr = c["trace"]
                start = tuple(int(x) for x in c["start"])
                needs = tuple((tuple(int(x) for x in e["view"]), choice_from_json(e["move"])) for e in c["needs"])
            except (KeyError, TypeError, ValueError):
                raise InputError(f"clause {k}: needs 'start', 'needs' and 'trace'") from None
            if (not isinstance(tr, dict) or tuple(tr.get("initial", ())) != start or tr.get("property") != c.get("property")
                    or (tr.get("ticks"), tr.get("n"), tr.get("scheduler"), tr.get("delta"), tr.get("rigid"))
                    != (m, n) + sem or tr.get("domain") != "circle"):
                return _fail(f"clause {k}: its trace is not a run of the certificate's problem from its start", k)
            if tr.get("table") != to_table(dict(needs), n, m).to_json():
                # the run is replayed under its table: that table must make exactly the clause's choices
                return _fail(f"clause {k}: its trace's table is not the table of its needs", k)
            try:
                replay(tr)
            except (ReplayError, InputError) as e:
                return _fail(f"clause {k}: its trace does not replay: {e}", k)
            derived = literals_of(tr, m, dict(needs).get)
            if set(derived) != set(needs):
                return _fail(f"clause {k}: the replayed run needs {[(list(a), b) for a, b in derived]}, "
                             f"not what the clause says", k)
            for key, ch in needs:
                if key not in enc.domains:
                    enc.literal(key, None)
                if ch not in enc.domains[key]:
                    return _fail(f"clause {k}: {ch} is not a candidate move of the view {list(key)}", k)
            enc.add_facts(facts_of(tr, m, dict(needs).get))
        unsat = not solver.solve()
        return Recheck(unsat, len(clauses), len(enc.domains),
                       "" if unsat else "the clauses leave a table open: they do not show that none exists")
