"""Export one start of the discretised semantics as a self-contained Promela model.

The model is the semantics of ``semantics.py`` written out for SPIN, so that
SPIN's exhaustive search is an independent check of the explorer: the
state vector is the robots' ``pos`` / ``tgt`` / ``dir`` / ``moved`` arrays
(plus ``cfg``, the id of the configuration ``{pos}``, a function of ``pos``),
the adversary is the non-determinism of one ``do`` loop, and the algorithm is
a table.  Only the algorithm's decisions, D*, "is a regular n-gon" and "is
optimal for the start" are precomputed, for every configuration reachable from
the start (collected from the explorer without symmetry reduction); the
scheduling, the moves, collisions, stops, rounds and every property check are
Promela.  ``cfg`` is recomputed after every move from the positions (a
perfect hash: the colex rank of the sorted positions, looked up in a table),
so a configuration the tables do not know fails the ``table_complete``
assertion instead of going unnoticed.

One SPIN state is one explorer state (no symmetry reduction), exactly:

* the initial values of the arrays are the start (array initialisers), so
  SPIN's initial state is the start state, with no initialisation step;
* every adversary action is one ``d_step`` (in an ``atomic`` that also jumps
  to the right label), so no intermediate state is stored;
* after a collision the process jumps to ``end_collision`` and a goal state
  (all idle on a regular n-gon, or the segment's targets) to ``end_goal``:
  both are stored, neither is expanded (as in the explorer), and both are
  valid end states, so SPIN's "invalid end state" is exactly the explorer's
  deadlock (all idle, not the goal, nobody would move);
* null Looks are left out: in the explorer they are self-loops, which store
  no state.  (SSYNC: a round that activates only robots with a null move is
  a self-loop in both.)

So ``states, stored`` (with ``-c0``) equals the explorer's ``n_states``
with ``reduction="none"``, with no offset, and ``transitions`` equals
``expected_counts``: one for the initial state plus the distinct successors
of every expanded state (in SSYNC also the round that activates nobody).

Properties: ``collision_free`` (ASYNC: a move onto a held tick; rounds: two
swept arcs meet), ``min_sum`` (every move of k ticks lowers D* by exactly k),
``target_invariance`` (when the start fixes one polygon: every committed
target is one of its vertices), ``reaches_optimum`` (circle: a reached
regular n-gon is optimal for the start), the deadlock part of ``terminates``
(SPIN's invalid end states); the fair-cycle part of ``terminates`` is not
exported.  Every step prints a ``@@`` line, so a trail replayed with
``spin -t`` gives the steps of a minsum-verify trace (``spin.py``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from math import comb

from model.costs import matching_cost
from model.errors import InputError
from scheduler_explorer.loops.explorer import Exploration, ExploreSettings, explore_start
from scheduler_explorer.domain.goals import is_goal
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.domain.semantics import all_idle, initial_state, positions_of, successors

DEADLOCK = "deadlock"  # SPIN's invalid end state: the deadlock part of terminates
# Values per array initialiser: SPIN 6.5's parser runs out of stack ("memory exhausted") at about 9,996
# values in one initialiser, so a larger table is split into arrays of this many (measured: 9,995 parse).
TABLE_PIECE = 8192


@dataclass
class PromelaModel:
    """An exported model and what it was built from."""

    text: str
    ticks: int
    start: tuple[int, ...]
    settings: ExploreSettings
    exploration: Exploration  # the explorer's run without reduction, whose configurations are tabled
    configs: list[tuple[int, ...]]  # configuration id k + 1 is configs[k]
    checks: tuple[str, ...]  # properties the model asserts, plus "deadlock"
    polygon: tuple[int, ...] | None  # the polygon the start fixes, if exactly one
    expected_states: int  # what pan should report with -c0 (see expected_counts)
    expected_transitions: int


def default_command(ticks: int, positions, settings: ExploreSettings) -> str:
    """The ``verify export-promela`` command line that produces this model."""
    parts = ["verify export-promela", f"--ticks {ticks}", *(["--segment"] if settings.domain == "segment" else []),
             ",".join(str(p) for p in sorted(positions)), f"--scheduler {settings.scheduler}",
             "--rigid" if settings.rigid else f"--delta {settings.delta}", f"--algorithm {settings.algorithm.name}",
             *(f"--option {k}={v}" for k, v in settings.algorithm.option_items)]
    return " ".join(parts)


def export_promela(ticks: int, positions, settings: ExploreSettings, command: str | None = None) -> str:
    """The Promela model of one start (see the module docstring)."""
    return build_model(ticks, positions, settings, command=command).text


def build_model(ticks: int, positions, settings: ExploreSettings, command: str | None = None,
                exploration: Exploration | None = None, oracle=None) -> PromelaModel:
    start = tuple(sorted(int(p) for p in positions))
    spec = DomainSpec(settings.domain, ticks)
    spec.config(start)  # validates (InputError)
    if ticks > 250:
        raise InputError(f"the Promela export keeps positions in bytes: at most 250 ticks, got {ticks}")
    if settings.delta > 250:
        raise InputError(f"delta must be at most 250 for the Promela export, got {settings.delta}")
    full = dataclasses.replace(settings, reduction="none")
    if oracle is None:
        oracle = CachedOracle(settings.algorithm, spec)
    if exploration is None:
        exploration = explore_start(ticks, start, full, oracle=oracle)
    if not exploration.complete:
        raise InputError(f"the start has more than {full.max_states} states without symmetry reduction; "
                         "raise --max-states to export it")
    configs = sorted({tuple(sorted(r[0] for r in s)) for s in exploration.states
                      if len({r[0] for r in s}) == len(s)}, key=_rank)
    states, transitions = expected_counts(exploration, start)
    gen = _Generator(ticks, start, full, oracle, configs, exploration,
                     command or default_command(ticks, start, settings), transitions)
    return PromelaModel(gen.render(), ticks, start, settings, exploration, configs, gen.checks, gen.polygon,
                        states, transitions)


def expected_counts(exploration: Exploration, start) -> tuple[int, int]:
    """(states, transitions) SPIN should report, recomputed from ``semantics.successors``.

    A search of the semantics from the start that expands what the model
    expands (not collision states, not goal states) and counts what pan
    counts: one for the initial state, then one per distinct successor step
    sequence of every expanded state (a Look with the same target and
    direction but another polygon is the same step), plus, in SSYNC, the
    round that activates nobody (a self-loop of every state with a move).
    Collision states are kept apart from ordinary ones, as the model's
    ``end_collision`` label keeps them.
    """
    e = exploration
    sem, oracle = e.sem, e.oracle
    s0 = (initial_state(tuple(start)), False)
    seen = {s0}
    stack = [s0]
    transitions = 1
    while stack:
        s, collided = stack.pop()
        if collided or (all_idle(s) and is_goal(sem.spec, positions_of(s))):
            continue
        distinct = {}
        for t in successors(sem, oracle, s):
            if not t.self_loop:
                distinct.setdefault(t.steps, t)
        transitions += len(distinct) + (1 if sem.scheduler == "ssync" and distinct else 0)
        for t in distinct.values():
            key = (t.next, t.collision is not None)
            if key not in seen:
                seen.add(key)
                stack.append(key)
    return len(seen), transitions


# --- generation --------------------------------------------------------------


def _rank(c) -> int:
    """Colex rank of a sorted combination: sum_k C(c_k, k + 1) (0-based k)."""
    return sum(comb(p, k + 1) for k, p in enumerate(c))


def _toolkit_version() -> str:
    # from the installed distribution, not from ``verify`` (a higher layer)
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("minsum-verify")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree that was never installed
        return "unknown"


def _int_type(lo: int, hi: int) -> str:
    if lo >= 0 and hi < 256:
        return "byte"
    if -32768 <= lo and hi < 32768:
        return "short"
    return "int"


def _array(name: str, values: list[int], per_line: int = 24) -> str:
    """``hidden T name[len] = { ... };`` (hidden: a table, not part of the state vector)."""
    t = _int_type(min(values), max(values))
    rows = [", ".join(str(v) for v in values[i:i + per_line]) for i in range(0, len(values), per_line)]
    body = ",\n    ".join(rows)
    return f"hidden {t} {name}[{len(values)}] = {{\n    {body}\n}};"


class _Generator:
    def __init__(self, ticks, start, settings, oracle, configs, exploration, command, transitions):
        self.transitions = transitions
        self.m = ticks
        self.start = start
        self.n = len(start)
        self.s = settings
        self.oracle = oracle
        self.configs = configs
        self.e = exploration
        self.command = command
        self.circle = settings.domain == "circle"
        self.L = ticks if self.circle else ticks + 1  # ticks a robot can stand on
        self.sync = settings.scheduler != "async"
        polys = exploration.start_polygons
        self.polygon = tuple(polys[0]) if len(polys) == 1 else None
        checks = ["collision_free", "min_sum"]
        if self.polygon is not None:
            checks.append("target_invariance")
        if self.circle:
            checks.append("reaches_optimum")
        checks.append(DEADLOCK)
        self.checks = tuple(checks)
        self.values = self.table_values()

    # expressions ----------------------------------------------------------

    def sidx(self, i: int) -> str:
        return f"SIDX{i}"

    def rank(self) -> str:
        return "RANK"

    def ch(self, i: int, slot) -> str:
        return f"CH({self.sidx(i)}, {slot})"

    def step(self, x: str, d: str) -> str:
        return f"STEP({x}, {d})"

    def macros(self) -> list[str]:
        n = self.n
        out = ["/* ---- expressions (cpp macros) ---- */",
               "/* sorted index of robot i: how many robots stand before it */"]
        for i in range(n):
            terms = [f"(pos[{j}] < pos[{i}] -> 1 : 0)" for j in range(n) if j != i]
            out.append(f"#define SIDX{i} ({' + '.join(terms) if terms else '0'})")
        out += [
            "/* colex rank of the configuration: sum over robots of C(pos, 1 + sorted index) */",
            "#define RANK (" + " + ".join(self.at("binom", f"pos[{i}] * (N + 1) + 1 + SIDX{i}") for i in range(n)) + ")",
            "/* where the answer in slot s of the robot with sorted index si is, in the current configuration */",
            "#define CH(si, s) ((cfg * N + (si)) * 2 + (s))",
            "/* x moved by d ticks (d > -M) */",
            "#define STEP(x, d) ((((x) + (d)) + M) % M)" if self.circle else "#define STEP(x, d) ((x) + (d))",
        ]
        if not self.sync:
            out.append("#define ALL_IDLE (" + " && ".join(f"tgt[{i}] < 0" for i in range(n)) + ")")
        else:
            out.append("/* in a round: robot i's answer (rs[i] != 0), and how far away its target is */")
            for i in range(n):
                c = f"CH(SIDX{i}, rs[{i}] - 1)"
                t, d = self.at("chT", c), self.at("chD", c)
                dist = (f"(((({t} - 1) - pos[{i}]) * ({d} - 1)) % M + M) % M" if self.circle
                        else f"((({t} - 1) - pos[{i}]) * ({d} - 1))")
                out.append(f"#define DIST{i} ({dist})")
        out.append("")
        return out

    def lookup(self) -> list[str]:
        mid, lo = self.at("ranks", "mid"), self.at("ranks", "lo")
        return [
            "/* newcfg = the id of the configuration {pos}, 0 when it is not tabled:",
            "   binary search of its rank among the ranks of the tabled configurations */",
            "inline lookup_cfg() {",
            "  r = RANK; lo = 0; hi = NCFG;",
            "  do",
            f"  :: lo < hi -> mid = (lo + hi) / 2; if :: {mid} < r -> lo = mid + 1 :: else -> hi = mid fi",
            "  :: else -> break",
            "  od;",
            f"  newcfg = ({lo} == r -> lo + 1 : 0)  /* ranks[NCFG] is a sentinel above every rank */",
            "}",
            "",
        ]

    def goal_test(self) -> str:
        # Between rounds every robot is idle.
        goal = self.at("goal", "cfg")
        return f"cfg != 0 && {goal}" if self.sync else f"cfg != 0 && ALL_IDLE && {goal}"

    # tables ---------------------------------------------------------------

    def table_values(self) -> dict[str, list[int]]:
        """Every table of the model, by name (see ``tables`` for what each holds)."""
        n, L = self.n, self.L
        k_of = {c: k + 1 for k, c in enumerate(self.configs)}
        binom = [comb(p, k) for p in range(L) for k in range(n + 1)]
        ranks = [_rank(c) for c in self.configs] + [comb(L, n)]  # a sentinel no rank reaches
        ch_t = [0] * ((len(self.configs) + 1) * n * 2)  # target + 1; 0: none (initialisers take no negatives)
        ch_d = [1] * len(ch_t)  # direction + 1
        dstar, goal, optimal = [0], [0], [0]  # configuration id 0: none (after a collision)
        d0 = self.oracle.d_star(self.start)
        for c, k in k_of.items():
            choices = self.oracle.choices(c)
            for si in range(n):
                moves = []
                for ch in choices[si]:
                    if ch is not None and (ch[0], ch[1]) not in moves:
                        moves.append((ch[0], ch[1]))
                if len(moves) > 2:  # pragma: no cover - two orientations give at most two answers
                    raise AssertionError("more than two decisions for one robot")
                for slot, (t, d) in enumerate(moves):
                    ch_t[(k * n + si) * 2 + slot] = t + 1
                    ch_d[(k * n + si) * 2 + slot] = d + 1
            dstar.append(self.oracle.d_star(c))
            goal.append(int(g := is_goal(self.oracle.spec, c)))
            optimal.append(int(not (g and self.circle and matching_cost(self.start, c, self.m) != d0)))
        allowed = [int(p in set(self.polygon)) for p in range(L)] if self.polygon is not None else [1] * L
        return {"binom": binom, "ranks": ranks, "chT": ch_t, "chD": ch_d, "dstar": dstar, "goal": goal,
                "optimal": optimal, "allowed": allowed}

    def at(self, name: str, index: str) -> str:
        """The expression reading table ``name`` at ``index``: ``name[index]``, or through ``name_at`` when
        the table is split into pieces (``TABLE_PIECE``)."""
        if len(self.values[name]) <= TABLE_PIECE:
            return f"{name}[{index}]"
        return f"{name}_at({index})"

    def table(self, name: str) -> list[str]:
        """The declaration of one table: one array, or pieces of at most ``TABLE_PIECE`` values and a macro that
        picks the piece (SPIN's parser takes at most about 10,000 values in one initialiser)."""
        values = self.values[name]
        if len(values) <= TABLE_PIECE:
            return [_array(name, values)]
        pieces = [values[i:i + TABLE_PIECE] for i in range(0, len(values), TABLE_PIECE)]
        out = [_array(f"{name}_{k}", piece) for k, piece in enumerate(pieces)]
        pick = f"{name}_{len(pieces) - 1}[(x) - {(len(pieces) - 1) * TABLE_PIECE}]"
        for k in range(len(pieces) - 2, -1, -1):
            pick = f"((x) < {(k + 1) * TABLE_PIECE} -> {name}_{k}[(x) - {k * TABLE_PIECE}] : {pick})"
        out.append(f"#define {name}_at(x) {pick}")
        return out

    def tables(self) -> list[str]:
        out = []
        for comment, names in (
            ("/* C(p, k) at binom[p * (N + 1) + k]: the colex rank of sorted positions c_1 < ... < c_n is sum_k C(c_k, k). */",
             ("binom",)),
            (f"/* the ranks of the {len(self.configs)} tabled configurations, increasing: configuration id k + 1 has rank "
             "ranks[k] */", ("ranks",)),
            ("/* the algorithm's decisions: the robot with sorted index s in configuration c commits, in slot 0 or 1\n"
             "   (the distinct answers over its two frame orientations), to target chT[(c * N + s) * 2 + slot] - 1\n"
             "   travelling in direction chD[...] - 1 (+1 clockwise / increasing); chT = 0: no such answer (a null\n"
             "   move).  Stored plus one because Promela initialisers take no negative numbers. */", ("chT", "chD")),
            ("/* D* of each configuration */", ("dstar",)),
            ("/* 1: a regular n-gon (circle) / the targets (segment) */", ("goal",)),
            ("/* 0: a regular n-gon that is not optimal for the start (reaches_optimum) */", ("optimal",)),
            ("/* 1: a vertex of the polygon the start fixes (target_invariance) */", ("allowed",)),
        ):
            out.append(comment)
            for name in names:
                out += self.table(name)
        return out

    # process --------------------------------------------------------------

    def goal_exit(self, indent: str) -> list[str]:
        """After an action: a collision or a goal state leaves the loop for an end label."""
        return [
            f"{indent}if",
            f"{indent}:: cfg == 0 -> goto end_collision",
            f"{indent}:: {self.goal_test()} ->",
            f"{indent}     reaches_optimum = {self.at('optimal', 'cfg')}; assert(reaches_optimum); goto end_goal",
            f"{indent}:: else -> skip",
            f"{indent}fi",
        ]

    def new_cfg(self, indent: str, moved: str) -> list[str]:
        """Inside a d_step after the positions changed without a collision."""
        return [
            f"{indent}lookup_cfg();",
            f"{indent}table_complete = (newcfg > 0); assert(table_complete);",
            f"{indent}min_sum = ({self.at('dstar', 'cfg')} - {self.at('dstar', 'newcfg')} == {moved}); assert(min_sum);",
            f"{indent}cfg = newcfg",
        ]

    def async_options(self) -> list[str]:
        out = []
        n = self.n
        for i in range(n):
            out.append(f"  /* ---- robot {i} ---- */")
            for slot in (0, 1):
                c = self.ch(i, slot)
                out += [
                    f"  :: d_step {{ /* robot {i} Looks and commits to its answer in slot {slot} */",
                    f"       tgt[{i}] < 0 && {self.at('chT', c)} > 0 ->",
                    f"       idx = {c};",
                    f"       tgt[{i}] = {self.at('chT', 'idx')} - 1; dir[{i}] = {self.at('chD', 'idx')} - 1; moved[{i}] = 0;",
                    f'       printf("@@ look {i} %d %d\\n", tgt[{i}], dir[{i}]);',
                    f"       target_invariance = {self.at('allowed', f'tgt[{i}]')}; assert(target_invariance)",
                    "     }",
                ]
            others = " && ".join(f"y != pos[{j}]" for j in range(n) if j != i) or "true"
            out += [
                f"  :: atomic {{ d_step {{ /* robot {i} moves one tick */",
                f"       tgt[{i}] >= 0 ->",
                f"       y = {self.step(f'pos[{i}]', f'dir[{i}]')};",
                f"       collision_free = ({others});",
                f"       pos[{i}] = y;",
                f"       if",
                f"       :: y == tgt[{i}] -> tgt[{i}] = -1; dir[{i}] = 0; moved[{i}] = 0",
                f"       :: else -> moved[{i}] = (moved[{i}] < DELTA -> moved[{i}] + 1 : DELTA)",
                f"       fi;",
                f'       printf("@@ move {i} %d\\n", y);',
                f"       if",
                f"       :: collision_free ->",
            ]
            out += self.new_cfg("            ", "1")
            out += [
                f"       :: else -> cfg = 0; assert(collision_free)",
                f"       fi",
                f"     }};",
            ]
            out += self.goal_exit("     ")
            out.append("     }")
            if not self.s.rigid:
                out += [
                    f"  :: atomic {{ d_step {{ /* the adversary stops robot {i} (it has moved at least DELTA ticks) */",
                    f"       tgt[{i}] >= 0 && moved[{i}] >= DELTA ->",
                    f"       tgt[{i}] = -1; dir[{i}] = 0; moved[{i}] = 0;",
                    f'       printf("@@ stop {i}\\n")',
                    f"     }};",
                ]
                out += self.goal_exit("     ")
                out.append("     }")
        return out

    def round_option(self) -> list[str]:
        n = self.n
        ssync = self.s.scheduler == "ssync"
        has_move = " || ".join(f"{self.at('chT', self.ch(i, 0))} > 0" for i in range(n))
        out = [
            f"  :: atomic {{ /* one {'SSYNC' if ssync else 'FSYNC'} round: "
            f"{'a subset of' if ssync else 'all'} the robots with a move Look at this configuration */",
            f"       cfg != 0 && ({has_move}) ->",
        ]
        for i in range(n):
            out += [
                f"       if /* robot {i}: which answer{', or not activated' if ssync else ''} */",
                f"       :: {self.at('chT', self.ch(i, 0))} > 0 -> rs[{i}] = 1",
                f"       :: {self.at('chT', self.ch(i, 1))} > 0 -> rs[{i}] = 2",
                f"       :: {'true' if ssync else self.at('chT', self.ch(i, 0)) + ' == 0'} -> skip",
                f"       fi;",
            ]
        for i in range(n):
            dist = f"DIST{i}"
            lo = dist if self.s.rigid else f"({dist} < DELTA -> {dist} : DELTA)"
            out += [
                f"       if /* robot {i}: how far (DELTA <= k <= d, k = d when rigid) */",
                f"       :: rs[{i}] != 0 ->",
                f"          rk[{i}] = {lo};",
                f"          do",
                f"          :: rk[{i}] < {dist} -> rk[{i}]++",
                f"          :: break",
                f"          od",
                f"       :: else -> skip",
                f"       fi;",
            ]
        out += [
            "       skip; /* SPIN: the breaks above may not jump straight into the d_step */",
            "       d_step { /* the round: sweep, move, check */",
            "         t = 0;",
            "         do :: t < L -> swept[t] = 0; t++ :: else -> break od;",
            "         collision_free = 1; ticks = 0; target_invariance = 1;",
        ]
        for i in range(n):
            c = f"CH(SIDX{i}, rs[{i}] - 1)"
            out += [
                f"         if",
                f"         :: rs[{i}] != 0 ->",
                f"            idx = {c};",
                f'            printf("@@ look {i} %d %d\\n", {self.at("chT", "idx")} - 1, {self.at("chD", "idx")} - 1);',
                f"            target_invariance = target_invariance && {self.at('allowed', self.at('chT', 'idx') + ' - 1')}",
                f"         :: else -> skip",
                f"         fi;",
            ]
        for i in range(n):
            c = f"CH(SIDX{i}, rs[{i}] - 1)"
            out += [
                f"         if /* robot {i} sweeps its arc (or its point) */",
                f"         :: rs[{i}] != 0 ->",
                f"            idx = {c}; y = pos[{i}]; j = 0; dirs[{i}] = {self.at('chD', 'idx')} - 1;",
                f"            do",
                f"            :: true ->",
                f"               if :: swept[y] -> collision_free = 0 :: else -> swept[y] = 1 fi;",
                f"               if :: j == rk[{i}] -> break :: else fi;",
                f"               y = {self.step('y', f'dirs[{i}]')}; j++;",
                f'               printf("@@ move {i} %d\\n", y)',
                f"            od;",
                f'            if :: y != {self.at("chT", "idx")} - 1 -> printf("@@ stop {i}\\n") :: else fi',
                f"         :: else -> if :: swept[pos[{i}]] -> collision_free = 0 :: else -> swept[pos[{i}]] = 1 fi",
                f"         fi;",
            ]
        # New positions only after every robot swept: SIDX and CH read the round's start positions.
        for i in range(n):
            out += [
                f"         if",
                f"         :: rs[{i}] != 0 ->",
                f"            pos[{i}] = {self.step(f'pos[{i}]', f'dirs[{i}] * rk[{i}]')}; ticks = ticks + rk[{i}]",
                f"         :: else -> skip",
                f"         fi;",
            ]
        out += [
            "         " + "; ".join(f"rs[{i}] = 0; rk[{i}] = 0" for i in range(n)) + ";",
            "         if",
            "         :: collision_free ->",
        ]
        out += self.new_cfg("              ", "ticks")
        out += [
            "              ; assert(target_invariance)",
            "         :: else -> cfg = 0; assert(collision_free)",
            "         fi",
            "       };",
        ]
        out += self.goal_exit("       ")
        out.append("     }")
        return out

    def render(self) -> str:
        s, n, m = self.s, self.n, self.m
        e = self.e
        alg = s.algorithm
        opts = ", ".join(f"{k}={v}" for k, v in alg.option_items) or "defaults"
        motion = "rigid" if s.rigid else f"non-rigid, delta = {s.delta}"
        start_cfg = self.configs.index(self.start) + 1
        goal_start = is_goal(self.oracle.spec, self.start)
        head = [
            "/*",
            f" * Promela model generated by minsum-verify {_toolkit_version()} (scheduler_explorer/spin/promela.py):",
            f" *   {self.command}",
            f" * {s.domain} of {m} ticks, robots 0..{n - 1} at {list(self.start)}; {s.scheduler.upper()}, {motion};",
            f" * algorithm {alg.name} (options: {opts}).",
            f" * Tables: {len(self.configs)} configurations reachable from the start (explorer, no symmetry reduction).",
            " *",
            " * Run:  spin -a model.pml && gcc -O2 -DSAFETY -o pan pan.c && ./pan -m100000",
            " *   pan stops at the first violation; add -c0 to search on and report every kind (pan",
            " *   prints an error only when it differs from the previous one), -cK to stop at the K-th",
            " *   error and write its trail, which spin -t model.pml replays (its @@ lines are the steps).",
            f" * Expected with -c0: {e.n_states} states stored, {self.transitions} transitions: the explorer's states",
            " *   without symmetry reduction, one SPIN state per explorer state (collision and goal",
            " *   states included, no initial or end state added).",
            " * Checks: " + ", ".join(c if c != DEADLOCK else "deadlock (invalid end state)" for c in self.checks) + ".",
            " *   'table_complete' failing would mean the tables miss a reachable configuration.",
            " */",
            "",
            f"#define N {n}",
            f"#define M {m}",
            f"#define L {self.L}",
            f"#define DELTA {s.delta}",
            f"#define NCFG {len(self.configs)}",
            "",
        ]
        state = [
            "/* ---- the state: one entry per robot (robot i starts at the i-th position) ---- */",
            f"byte pos[N] = {{{', '.join(str(p) for p in self.start)}}};",
        ]
        if not self.sync:
            state += [
                "short tgt[N] = -1;   /* pending destination; -1: idle */",
                "short dir[N] = 0;    /* +1 or -1 while committed */",
                "byte moved[N] = 0;   /* ticks moved since the Look, at most DELTA */",
            ]
        else:
            state += [
                "/* between rounds every robot is idle: the state is pos; rs/rk are zero in every stored state */",
                "byte rs[N] = 0;      /* in a round: 0 not activated, else 1 + the answer taken */",
                "byte rk[N] = 0;      /* in a round: ticks it travels */",
            ]
        state += [
            f"{_int_type(0, len(self.configs))} cfg = {start_cfg};   /* id of the configuration {{pos}} (a function of pos); 0 after a collision */",
            "",
            "/* ---- scratch: hidden (not in the state vector), always written before it is read within one action ---- */",
            "hidden byte y, j, t;",
            "hidden int idx, newcfg, ticks;",
            "hidden byte collision_free, min_sum, target_invariance, reaches_optimum, table_complete;",
            "hidden int r, lo, hi, mid;",
        ]
        if self.sync:
            state += ["hidden byte swept[L];", "hidden short dirs[N];"]
        state.append("")
        body = ["active proctype adversary()", "{"]
        if goal_start:
            body += ["  /* the start is already the goal: nothing moves (the explorer stores just the start) */",
                     "end_goal: false", "}"]
        else:
            body += ["  do"]
            body += self.async_options() if not self.sync else self.round_option()
            body += [
                "  od;",
                "  /* reached only by goto: terminal, stored, valid end states */",
                "end_collision: false;",
                "end_goal: false",
                "}",
            ]
        return "\n".join(head + self.macros() + state + self.tables() + [""] + self.lookup() + body) + "\n"
