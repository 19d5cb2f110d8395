"""Counterexample-guided synthesis of an oblivious algorithm for a set of starts.

The unknown is a decision table: one choice per view key among its candidates
(``moves``).  A SAT solver (PySAT's Glucose) proposes a table; the explorer
checks it on every start of the problem, with the semantics of ``verify
explore``; each violation's trace is learned, and the loop ends with a table the
explorer verified (SOLVABLE), with unsatisfiable facts (UNSOLVABLE;
``certificate`` re-derives it), or when a budget runs out (UNKNOWN, saying
which).

What a run "needs" of a table (``literals_of``): the choice of every Look that
committed to a move, and for a deadlock the null choice of every robot of the
final configuration, for a fair cycle every Look of the lasso and the choice of
every idle robot on the cycle.  A null Look before a safety violation is left
out: dropping it leaves every state of the run as it was, so the run is a run of
every table that makes the same moves.  The run is learned as single-step facts
about states up to isometry (``facts_of``), with one Boolean "reached" per state:
a start is reached; if S is reached and the table makes a Look's choice, the
next state is reached (a Move or a Stop needs no choice); if S is reached and the
table makes the last step's choices, a goal is violated; if an all-idle non-goal
S is reached, some robot of S must not stay.  Every fact holds for every table
(with "reached" read as reachable from the starts under that table), so UNSAT
means no table solves the problem; and runs through a common state share it, so
one learned violation forbids every path into its state.

Goals.  A table solves a start when every run is collision-free and min-sum and
ends on a regular n-gon (the properties collision_free, min_sum, terminates and
reaches_optimum of ``verify explore``).  ``target_invariance`` is not asked
for: it is a property of the paper's algorithm (one polygon fixed at the
start), not of the problem.

Keys the solver has not met yet take a default choice, the repaired algorithm's
decision when it is a candidate, else the paper's when it is one, else "stay"
(``Defaults``); the solver prefers the default for the keys it has met too.  Only
the speed, never the verdict, depends on this heuristic.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from model.algorithms.frame import CircleView
from model.algorithms.registry import Algorithm, get_algorithm
from model.verdicts import Solvability
from scheduler_explorer.loops.explorer import DEFAULT_MAX_STATES, ExploreSettings, explore_start, make_oracle
from scheduler_explorer.domain.semantics import initial_state
from scheduler_explorer.loops.settings import numba_available
from synthesis.moves import Choice, Key, candidates, decision, keys_of, normal, to_table, view_key, world_choice

GOALS = ("collision_free", "min_sum", "terminates", "reaches_optimum")
# A failing table usually fails within the first states of a breadth-first search, and a run found
# there is as good a counterexample as any: so a start is first explored up to these many states (the
# pure-Python loop stops there), and completely only if no violation shows up (None: no limit).
PROBES = (1_000, 10_000, 100_000, None)


@dataclass(frozen=True)
class Problem:
    """Which starts one table must solve, and under which semantics."""

    n: int
    ticks: int
    starts: tuple[tuple[int, ...], ...]
    scope: str = "starts"
    scheduler: str = "async"
    delta: int = 1
    rigid: bool = False


@dataclass(frozen=True)
class Budget:
    seconds: float | None = None
    iterations: int | None = None
    max_states: int = DEFAULT_MAX_STATES  # per exploration; hitting it leaves the table unverified


@dataclass(frozen=True)
class Clause:
    """Choices that one run needs all at once (``literals``); the run violates ``prop`` from ``start``."""

    literals: tuple[tuple[Key, Choice], ...]
    start: tuple[int, ...]
    prop: str
    trace: dict
    facts: tuple = ()  # ``facts_of(trace)``, computed once


@dataclass(frozen=True)
class Result:
    problem: Problem
    verdict: Solvability
    choices: tuple[tuple[Key, Choice], ...] = ()  # SOLVABLE: the table, on every view its runs look at
    clauses: tuple[Clause, ...] = ()
    iterations: int = 0
    seconds: float = 0.0
    explorations: int = 0
    states: int = 0  # states stored by all explorations together
    reason: str = ""  # UNKNOWN: which budget ran out; UNSOLVABLE under fsync: why it is not a proof
    learned: tuple[Clause, ...] = ()  # every clause the run knew (``clauses`` may be a core of them)
    prior: int = 0  # how many of ``learned`` it was given

    @property
    def new_clauses(self) -> int:
        return len(self.learned) - self.prior

    def table(self):
        """SOLVABLE: the found algorithm (every view its runs look at; no entry: stay)."""
        return to_table(dict(self.choices), self.problem.n, self.problem.ticks)


class ChoiceTable:
    """A proposed algorithm as the explorer's ``Algorithm.table``: the solver's choices, defaults elsewhere."""

    def __init__(self, n: int, m: int, chosen: dict[Key, Choice], default):
        self.n, self.ticks, self.chosen, self.default = n, m, chosen, default

    def choice(self, key: Key) -> Choice:
        c = self.chosen.get(key, _MISSING)
        return self.default(key) if c is _MISSING else c

    def check_grid(self, n: int, ticks: int) -> None:
        assert (n, ticks) == (self.n, self.ticks)

    def decide(self, view: CircleView):
        key = view_key(view.offsets, self.ticks)
        return decision(view.offsets, key, self.choice(key), self.n, self.ticks)

    decide_circle = decide  # the name of model.algorithms.protocol

    def to_json(self) -> dict:  # a trace's table; clauses replace it by the table of their literals
        return to_table(self.chosen, self.n, self.ticks).to_json()


_MISSING = object()


# Whose decisions the solver tries first, in this order, where they are candidates: the repaired algorithm
# solves every start synthesis found SOLVABLE on the default grids and many on finer ones
# (docs/repaired-algorithm.md), so its table is often the first proposal and the last.
DEFAULT_ALGORITHMS = ("repaired", "paper")


class Defaults:
    """The default choice of a key: the ``hint``'s when it is a candidate, else the first decision of
    ``DEFAULT_ALGORITHMS`` that is one, else stay (cached)."""

    def __init__(self, n: int, m: int, hint: dict[Key, Choice] | None = None):
        self.n, self.m = n, m
        self.algorithms = [get_algorithm(a) for a in DEFAULT_ALGORITHMS]
        self.hint = hint or {}
        self.cache: dict[Key, Choice] = {}

    def __call__(self, key: Key) -> Choice:
        got = self.cache.get(key, _MISSING)
        if got is _MISSING:
            dom = candidates(key, self.m)
            got = self.hint.get(key, _MISSING)
            for alg in self.algorithms:
                if got in dom:
                    break
                d = alg.decide_circle(CircleView(self.m, key))
                got = None if d is None else normal(key, (d.target, d.direction), self.m)
            got = self.cache[key] = got if got in dom else None
        return got


class Encoding:
    """One Boolean variable per (key, candidate choice); exactly one choice per key."""

    def __init__(self, m: int, solver, default):
        self.m, self.solver, self.default = m, solver, default
        self.var: dict[tuple[Key, Choice], int] = {}
        self.domains: dict[Key, tuple[Choice, ...]] = {}
        self.reached: dict[tuple, int] = {}  # state up to isometry -> "some run of the table reaches it"
        self.top = 0

    def _new(self) -> int:
        self.top += 1
        return self.top

    def literal(self, key: Key, choice: Choice) -> int:
        if key not in self.domains:
            self._declare(key)
        return self.var[(key, choice)]

    def _declare(self, key: Key) -> None:
        dom = candidates(key, self.m)
        self.domains[key] = dom
        vs = []
        for c in dom:
            v = self.var[(key, c)] = self._new()
            vs.append(v)
        self.solver.add_clause(vs)
        for i in range(len(vs)):
            for j in range(i + 1, len(vs)):
                self.solver.add_clause([-vs[i], -vs[j]])
        want = self.default(key)
        self.solver.set_phases([v if c == want else -v for v, c in zip(vs, dom)])

    def reach(self, state) -> int:
        v = self.reached.get(state)
        if v is None:
            v = self.reached[state] = self._new()
        return v

    def add_facts(self, facts, guard: int | None = None) -> None:
        """The facts as clauses; with ``guard``, each holds only when that variable is assumed true (so
        that an unsatisfiable core names the runs a proof needs)."""
        g = [] if guard is None else [-guard]
        for f in facts:
            if f[0] == "step":
                _, pre, needs, post = f
                if pre != post:
                    self.solver.add_clause(g + [-self.reach(pre)] + [-self.literal(k, c) for k, c in needs]
                                           + [self.reach(post)])
            elif f[0] == "bad":
                _, pre, needs = f
                self.solver.add_clause(g + [-self.reach(pre)] + [-self.literal(k, c) for k, c in needs])
            else:
                _, s, keys = f
                self.solver.add_clause(g + [-self.reach(s)] + [-self.literal(k, None) for k in keys])

    def guard(self) -> int:
        return self._new()

    def start(self, state) -> None:
        self.solver.add_clause([self.reach(state)])

    def decode(self, model) -> dict[Key, Choice]:
        true = {v for v in model if v > 0}
        return {k: c for (k, c), v in self.var.items() if v in true}


def literals_of(trace: dict, m: int, choice) -> tuple[tuple[Key, Choice], ...]:
    """What the run of ``trace`` needs of a table (module docstring), in the order the run meets it;
    ``choice(key)`` is the table's choice, asked for the idle robots of a deadlock or a cycle."""
    steps, states = trace["steps"], trace["states"]
    loop = trace.get("loop_start") if trace["property"] == "terminates" else None
    out: dict[Key, Choice] = {}

    def need(key, c):
        if out.setdefault(key, c) != c:
            raise AssertionError(f"one run gives the view {list(key)} two answers")

    for k, st in enumerate(steps):
        if st["action"] != "look" or (st["target"] is None and loop is None):
            continue
        pos = tuple(r["pos"] for r in states[k])
        need(*world_choice(tuple(sorted(pos)), pos[st["robot"]], st["target"], st["direction"], m))
    if trace["property"] == "terminates":
        for s in (states[-1:] if loop is None else states[loop:]):
            pos = tuple(sorted(r["pos"] for r in s))
            for key, r in zip(keys_of(pos, m), sorted(s, key=lambda r: r["pos"])):
                if r["target"] is None:
                    need(key, choice(key))
    return tuple(out.items())


def _full_states(trace: dict):
    """The run's states as the semantics holds them (direction and ticks moved included), by re-execution."""
    from scheduler_explorer.domain.oracle import DomainSpec
    from scheduler_explorer.domain.semantics import Semantics, Step, apply_step, initial_state

    sem = Semantics(DomainSpec("circle", trace["ticks"]), trace["scheduler"], trace["rigid"], trace["delta"])
    state = initial_state(tuple(trace["initial"]))
    out = [state]
    for st in trace["steps"]:
        state = apply_step(sem, state, Step(st["action"], st["robot"], st.get("target"), st.get("direction"),
                                            st.get("to")))
        out.append(state)
    return out


def state_key(state, m: int) -> tuple:
    """A state up to isometry and robot names: every table treats isometric states alike."""
    best = None
    for sign in (1, -1):
        for b in range(m):
            img = tuple(sorted(((sign * x + b) % m, (sign * t + b) % m if t >= 0 else -1, sign * d, mv)
                               for x, t, d, mv in state))
            if best is None or img < best:
                best = img
    return best


def facts_of(trace: dict, m: int, choice) -> list[tuple]:
    """The run of ``trace`` as single-step facts about the states every table reaches (module docstring):
    ("step", pre, needs, post): if ``pre`` is reached and the table makes the choices ``needs``, ``post``
    is reached; ("bad", pre, needs): then a goal is violated; ("deadlock", s, keys): if ``s`` is reached,
    some robot of it must not stay.  A synchronous round is one step."""
    states = _full_states(trace)
    steps = trace["steps"]
    keyed = [state_key(s, m) for s in states]
    sync = trace["scheduler"] != "async"
    loop = trace.get("loop_start") if trace["property"] == "terminates" else None

    def need(k):
        st = steps[k]
        pos = tuple(r[0] for r in states[k])
        return world_choice(tuple(sorted(pos)), pos[st["robot"]], st["target"], st["direction"], m)

    # transitions: (first step, last step + 1); a round runs from its first Look to its last Move
    spans, k = [], 0
    while k < len(steps):
        j = k + 1
        if sync:
            while j < len(steps) and not (steps[j]["action"] == "look" and steps[j - 1]["action"] != "look"):
                j += 1
        spans.append((k, j))
        k = j
    facts = []
    last = len(spans) - 1 if trace["property"] in ("collision_free", "min_sum") else len(spans)
    if loop is not None:
        last = next(i for i, (a, _) in enumerate(spans) if a >= loop) if loop < len(steps) else len(spans)
    for a, b in spans[:last]:
        needs = tuple(need(k) for k in range(a, b) if steps[k]["action"] == "look" and steps[k]["target"] is not None)
        facts.append(("step", keyed[a], needs, keyed[b]))
    prop = trace["property"]
    if prop in ("collision_free", "min_sum"):
        a, b = spans[-1]
        needs = tuple(need(k) for k in range(a, b) if steps[k]["action"] == "look" and steps[k]["target"] is not None)
        facts.append(("bad", keyed[a], needs))
    elif prop == "reaches_optimum":
        facts.append(("bad", keyed[-1], ()))
    elif loop is None:
        pos = tuple(sorted(r[0] for r in states[-1]))
        facts.append(("deadlock", keyed[-1], keys_of(pos, m)))
    else:
        facts.append(("bad", keyed[loop], literals_of(dict(trace, steps=steps[loop:], states=trace["states"][loop:],
                                                           loop_start=0), m, choice)))
    return facts


def clause_trace(trace: dict, literals, n: int, m: int) -> dict:
    """``trace`` made a run of the smallest table with these choices (every other view stays), so that
    ``verify replay`` replays it without the table it was found with."""
    from scheduler_explorer.domain.oracle import DomainSpec, NaiveOracle

    table = to_table(dict(literals), n, m)
    alg = Algorithm("table:clause", (), table)
    polys = sorted({c[2] for cs in NaiveOracle(alg, DomainSpec("circle", m)).choices(tuple(trace["initial"]))
                    for c in cs if c is not None})
    return dict(trace, algorithm=alg.name, table=table.to_json(), polygon=list(polys[0]) if len(polys) == 1 else None)


@dataclass
class _Seen:
    used: dict[Key, Choice] = field(default_factory=dict)


def synthesize(problem: Problem, budget: Budget = Budget(), progress=None, clock=time.monotonic,
               prior: tuple[Clause, ...] = (), hint: dict[Key, Choice] | None = None) -> Result:
    """Run the loop (module docstring).  ``progress(iteration, clauses, keys)``, if given, is called once an
    iteration.  ``prior``: clauses learned before, on the same grid and semantics (from other starts: a
    run's single-step facts hold whatever the starts).  ``hint``: choices to try first (a coarser rung's
    table, scaled); like the defaults it changes the speed only, never the verdict.  An UNSOLVABLE result
    keeps only the clauses of an unsatisfiable core, so its certificate holds the runs the proof needs."""
    from pysat.solvers import Solver

    n, m = problem.n, problem.ticks
    t0 = clock()
    default = Defaults(n, m, hint)
    clauses: list[Clause] = []
    passed: dict[tuple[int, ...], _Seen] = {}
    count = {"explorations": 0, "states": 0, "iterations": 0}

    def out_of_time() -> bool:
        return budget.seconds is not None and clock() - t0 > budget.seconds

    def done(verdict, choices=(), kept=None, reason=""):
        return Result(problem, verdict, choices, tuple(clauses if kept is None else kept), count["iterations"],
                      clock() - t0, count["explorations"], count["states"], reason, tuple(clauses), len(prior))

    # the complete exploration is the long one: the compiled loop when there is one
    full = "numba" if problem.scheduler == "async" and numba_available() else None
    with Solver(name="glucose4", incr=True) as solver:
        enc = Encoding(m, solver, default)
        for st in problem.starts:
            enc.start(state_key(initial_state(st), m))
        guards: list[int] = []

        def learn(found):
            for c in found:
                g = enc.guard()
                enc.add_facts(c.facts, g)
                guards.append(g)
            clauses.extend(found)

        learn(prior)
        while True:
            if out_of_time():
                return done(Solvability.UNKNOWN, reason=f"the time budget of {budget.seconds:g} s ran out")
            if budget.iterations is not None and count["iterations"] >= budget.iterations:
                return done(Solvability.UNKNOWN, reason=f"the budget of {budget.iterations} iterations ran out")
            if not solver.solve(assumptions=guards):
                core = set(solver.get_core() or ())
                kept = [c for c, g in zip(clauses, guards) if g in core]
                if problem.scheduler == "fsync":
                    return done(Solvability.UNKNOWN, kept=kept, reason="no table of candidate moves works, but "
                                "under FSYNC the candidate moves are not shown to be the only min-sum ones")
                return done(Solvability.UNSOLVABLE, kept=kept)
            count["iterations"] += 1
            table = ChoiceTable(n, m, enc.decode(solver.get_model()), default)
            settings = ExploreSettings(Algorithm("table:synthesis", (), table), "circle", problem.scheduler,
                                       problem.rigid, problem.delta, max_states=budget.max_states)
            found: list[Clause] = []
            unverified = []
            for s in problem.starts:
                if out_of_time():  # one iteration over many starts can be long
                    return done(Solvability.UNKNOWN, reason=f"the time budget of {budget.seconds:g} s ran out")
                seen = passed.get(s)
                if seen is not None and all(table.choice(k) == c for k, c in seen.used.items()):
                    continue
                oracle = make_oracle(settings, m)
                for limit in PROBES:
                    e = explore_start(m, s, settings, oracle, loop="python" if limit else full, limit=limit)
                    count["explorations"] += 1
                    count["states"] += e.n_states
                    if e.complete or any(p in e.violations for p in GOALS):
                        break
                bad = [p for p in GOALS if p in e.violations]
                if not bad:
                    if e.complete:
                        passed[s] = _Seen({k: table.choice(k) for canon in oracle.classes() for k in keys_of(canon, m)})
                    else:
                        unverified.append(s)
                    continue
                passed.pop(s, None)
                for p in bad:
                    tr = e.trace(p)
                    lits = literals_of(tr, m, table.choice)
                    ctr = clause_trace(tr, lits, n, m)
                    found.append(Clause(lits, s, p, ctr, tuple(facts_of(ctr, m, dict(lits).get))))
            if progress is not None:
                progress(count["iterations"], len(clauses) + len(found), len(enc.domains))
            if not found:
                if unverified:
                    return done(Solvability.UNKNOWN, reason=f"{len(unverified)} start(s) reached the bound of "
                                f"{budget.max_states:,} states (first: {list(unverified[0])})")
                used = {}
                for seen in passed.values():
                    used.update(seen.used)
                return done(Solvability.SOLVABLE, tuple(sorted(used.items(), key=_order)))
            learn(found)


def _order(item):
    key, c = item
    return (key, (0, 0) if c is None else c)
