"""``verify synthesize``: find an oblivious algorithm for a set of starts, or prove that none exists."""

from __future__ import annotations

import argparse
import dataclasses
import time

from model.classes import SUBCLASSES
from model.errors import InputError
from model.geometry import parse_numbers, ring_from_numbers
from model.verdicts import Solvability
from scheduler_explorer.domain.semantics import SCHEDULERS
from scheduler_explorer.sweeps.sweep import starts_for
from synthesis.cegar import Budget
from synthesis.certificate import recheck
from synthesis.ladder import decide_ladder
from synthesis.plan import Scope, classes_of, decide
from verify.args import option_defaults, positive_int, positive_seconds, refuse_given, robot_count
from verify.check import MAX_STARTS, default_ticks, estimate_work
from verify.counts import Count
from verify.common import check_output_dir, load_json
from verify.jsonout import dumps
from verify.synthesis_files import ladder_text, text, write_decision, write_ladder

# How often the line of the classification of the starts is printed (the other lines: one per problem).
CLASSIFIED_EVERY = 5.0


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "synthesize", help="find an algorithm that solves a set of starts, or prove that none exists",
        description="Counterexample-guided synthesis of an oblivious, disoriented algorithm (a decision table: "
                    "one move per view) against the adversarial scheduler: SOLVABLE with the table, UNSOLVABLE "
                    "with a certificate that 'verify synthesize --recheck' re-derives, or UNKNOWN when a budget ran "
                    "out.  Each class is decided jointly, then start by start where no joint table exists; every "
                    "start is also decided scaled by two on twice the ticks.",
        epilog="exit codes: 0 when it ran (the verdicts say what was decided), 2 for bad input; with --recheck, 0 "
               "when the certificate re-derives UNSOLVABLE and 1 when it does not.  "
               "example: verify synthesize --n 4 --classes I3 --out synth4/; verify synthesize --n 4 --ladder 3")
    p.add_argument("--n", type=robot_count, help="number of robots (at least 2)")
    p.add_argument("--ticks", type=positive_int, help="ticks of the circle (default 4n)")
    p.add_argument("--classes", metavar="C,C", help="only the starts of these classes (I1',I1'',I2,I3,I4,I5,I6)")
    p.add_argument("--starts", metavar="P;P", help="only these starts, ticks separated by commas, starts by ';'")
    p.add_argument("--scheduler", choices=SCHEDULERS, default="async", help="adversarial scheduler (default async)")
    p.add_argument("--delta", type=positive_int, default=1, help="rigidity δ in ticks (default 1)")
    p.add_argument("--rigid", action="store_true", help="moves are rigid: no robot is stopped before its destination")
    p.add_argument("--timeout", type=positive_seconds, default=120.0, metavar="S",
                   help="time budget of each problem (a class jointly, or one start), in seconds (default 120)")
    p.add_argument("--no-finer", action="store_true", help="do not also decide every start on twice the ticks")
    p.add_argument("--ladder", type=positive_int, metavar="K",
                   help="decide every start scaled by k onto k*M ticks for k = 1..K (the ladder of grids), and sort "
                        "each start by its verdicts along the chains of divisibility (docs/synthesis.md)")
    p.add_argument("--out", default="synthesis", help="directory for the tables and certificates (default ./synthesis)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--recheck", metavar="CERT", help="re-derive UNSOLVABLE from a certificate file alone, and exit")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.add_argument("--force", action="store_true",
                   help=f"run even when the estimate says it is too big (more than {MAX_STARTS:,} starts, or more "
                        "memory than the machine has), as verify check --force")
    # --recheck reads the certificate alone: every other option but --json and --quiet would be ignored
    p.set_defaults(recheck_ignores=option_defaults(p, "recheck", "json", "quiet"))
    return p


def estimate(n: int, m: int, given: int | None):
    """``verify.check.estimate_work`` for the starts in scope (the circle's, or ``given`` --starts), so that
    synthesize refuses what ``verify check`` refuses."""
    w = estimate_work(n, m, 0, Budget().max_states, proofs=False)  # segment length 0: no segment starts
    return w if given is None else dataclasses.replace(w, circle_starts=Count.of(given))


def refuse_if_too_big(w, n: int, m: int, args) -> None:
    """InputError with the estimate ``w`` when the starts in scope are too many to enumerate, classify and decide."""
    over = w.over()
    if not over:
        return
    ladder = getattr(args, "ladder", None)
    grids = (f"{m} and {2 * m} ticks" if not args.no_finer else f"{m} ticks") if not ladder else \
        f"{ladder} rungs up to {ladder * m} ticks"
    raise InputError(
        f"n = {n} at {m} ticks is too big to synthesize: {w.circle_starts.text()} starts to classify and to decide "
        f"by class and one by one (each problem up to {args.timeout:g} s, on {grids}), up to "
        f"{w.bound_bytes / 2 ** 30:.1f} GiB for one exploration at the state bound; that is {' and '.join(over)} "
        "(--force runs it anyway)")


class Notes:
    """The progress lines on stderr: the seconds since the start, what is being decided, and every
    ``CLASSIFIED_EVERY`` seconds how far the classification of the starts is."""

    def __init__(self, err, clock=time.monotonic):
        self.err, self.clock = err, clock
        self.t0 = self.last = clock()

    def __call__(self, what: str) -> None:
        print(f"synthesize: {self.clock() - self.t0:.0f} s: {what}", file=self.err, flush=True)

    def classified(self, done: int, total: int) -> None:
        now = self.clock()
        if done == total or now - self.last >= CLASSIFIED_EVERY:
            self.last = now
            self(f"classified {done:,}/{total:,} starts")


def _given(args, n: int, m: int) -> tuple[tuple[int, ...], ...] | None:
    """The starts of --starts, each as the sweep's representative of its class (``all_rings`` lists canonical
    forms); None without --starts."""
    if not args.starts:
        return None
    chosen = []
    for part in (p.strip() for p in args.starts.split(";")):
        if not part:
            continue
        values = parse_numbers(part)
        if len(values) != n:
            raise InputError(f"--starts: {part} places {len(values)} robots, not {n}")
        chosen.append(ring_from_numbers(values, m).canonical().positions)
    return tuple(dict.fromkeys(chosen))


def _wanted(args) -> list[str] | None:
    """The classes of --classes, checked; None without --classes."""
    if not args.classes:
        return None
    want = [c.strip() for c in args.classes.split(",") if c.strip()]
    for c in want:
        if c not in SUBCLASSES:
            raise InputError(f"--classes: unknown class {c!r} (known: {', '.join(SUBCLASSES)})")
    return want


def _enumerated(n: int, m: int, want, note) -> tuple[tuple[int, ...], ...]:
    """Every start of n robots on m ticks, or those of the classes ``want``."""
    starts = tuple(starts_for("circle", n, m))
    if want is None:
        return starts
    by = classes_of(starts, m, note and note.classified)
    return tuple(s for c in want for s in by.get(c, []))


def run(args, out, err) -> int:
    if args.recheck:
        refuse_given(args, args.recheck_ignores, "--recheck re-derives UNSOLVABLE from the certificate alone")
        rc = recheck(load_json(args.recheck))
        word = Solvability.UNSOLVABLE if rc.unsat else Solvability.UNKNOWN
        print(f"{word}: {rc.clauses} clause(s) over {rc.views} view(s) re-checked"
              + ("" if rc.unsat else f"; {rc.problem}"), file=out)
        return 0 if rc.unsat else 1
    if args.n is None:
        raise InputError("--n is required (the number of robots)")
    if args.starts and args.classes:
        raise InputError("give --starts or --classes, not both")
    n = args.n
    m = args.ticks or default_ticks(n)
    if m < n:
        raise InputError(f"--ticks {m} is fewer than the {n} robots")
    if m % n:
        raise InputError(f"n = {n} does not divide the tick count {m}")
    if args.ladder is not None and args.no_finer:
        raise InputError("--ladder K decides the rungs 1..K; --no-finer would be ignored")
    check_output_dir(args.out, "--out")
    given, want = _given(args, n, m), _wanted(args)
    work = estimate(n, m, None if given is None else len(given))
    if not args.force:
        refuse_if_too_big(work, n, m, args)
    note = None if args.quiet else Notes(err)
    if note:
        note(f"n = {n} on {m} ticks: {work.circle_starts.text()} start(s) " + ("given" if given else "to enumerate"))
    starts = given if given is not None else _enumerated(n, m, want, note)
    if not starts:
        raise InputError("no start is in scope (--classes names no class that exists at this n and ticks)")
    scope = Scope(n, m, starts, args.scheduler, args.delta, args.rigid, not args.no_finer)
    if args.ladder is not None:
        d = decide_ladder(scope, args.ladder, Budget(seconds=args.timeout), progress=note,
                          classified=note and note.classified)
        doc = write_ladder(d, args.out)
        print(dumps(doc) if args.json else ladder_text(doc), file=out)
        return 0
    d = decide(scope, Budget(seconds=args.timeout), progress=note, classified=note and note.classified)
    doc = write_decision(d, args.out)
    print(dumps(doc) if args.json else text(doc), file=out)
    return 0
