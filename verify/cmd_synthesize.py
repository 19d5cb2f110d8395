"""``verify synthesize``: find an oblivious algorithm for a set of starts, or prove that none exists."""

from __future__ import annotations

import argparse

from model.classes import SUBCLASSES
from model.errors import InputError
from model.geometry import parse_numbers, ring_from_numbers
from model.verdicts import Solvability
from scheduler_explorer.semantics import SCHEDULERS
from scheduler_explorer.sweep import starts_for
from synthesis.cegar import Budget
from synthesis.certificate import recheck
from synthesis.plan import Scope, classes_of, decide
from verify.args import positive_int, positive_seconds, robot_count
from verify.check import default_ticks
from verify.common import check_output_dir, load_json
from verify.jsonout import dumps
from verify.synthesis_files import text, write_decision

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
               "example: verify synthesize --n 4 --classes I3 --out synth4/")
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
    p.add_argument("--out", default="synthesis", help="directory for the tables and certificates (default ./synthesis)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--recheck", metavar="CERT", help="re-derive UNSOLVABLE from a certificate file alone, and exit")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    return p


def _starts(args, n: int, m: int):
    if args.starts:
        chosen = []
        for part in args.starts.split(";"):
            if not part.strip():
                continue
            values = parse_numbers(part.strip())
            if len(values) != n:
                raise InputError(f"--starts: {part.strip()} places {len(values)} robots, not {n}")
            # the sweep's representative of the start's class (``all_rings`` lists canonical forms)
            chosen.append(ring_from_numbers(values, m).canonical().positions)
        return tuple(dict.fromkeys(chosen))
    if args.classes:
        want = [c.strip() for c in args.classes.split(",") if c.strip()]
        for c in want:
            if c not in SUBCLASSES:
                raise InputError(f"--classes: unknown class {c!r} (known: {', '.join(SUBCLASSES)})")
        by = classes_of(starts_for("circle", n, m), m)
        return tuple(s for c in want for s in by.get(c, []))
    return tuple(starts_for("circle", n, m))


def run(args, out, err) -> int:
    if args.recheck:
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
    starts = _starts(args, n, m)
    if not starts:
        raise InputError("no start is in scope (--classes names no class that exists at this n and ticks)")
    check_output_dir(args.out, "--out")
    scope = Scope(n, m, starts, args.scheduler, args.delta, args.rigid, not args.no_finer)
    note = None if args.quiet else (lambda text: print(f"synthesize: {text}", file=err, flush=True))
    d = decide(scope, Budget(seconds=args.timeout), progress=note)
    doc = write_decision(d, args.out)
    if args.json:
        print(dumps(doc), file=out)
    else:
        print(text(doc), file=out)
    return 0
