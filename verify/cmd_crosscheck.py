"""``verify crosscheck``: SPIN against the explorer on one start.

Exports the start as Promela, compiles and runs SPIN exhaustively, and
compares with the explorer run without symmetry reduction: the number of
states (one SPIN state per explorer state: no offset), the number of
transitions (pan's count, recomputed from the semantics), the number of
deadlock states, and the verdicts of collision_free, min_sum,
target_invariance, reaches_optimum and the deadlock part of terminates.
SPIN's trail of every violated property is translated into a trace and
replayed.  Exit 0 when everything agrees, 1 when something does not, 2 for
bad input, a missing spin/gcc, or when SPIN cannot check the model at all
(a model too large for its parser, a tool that fails): no comparison was
made, so that is never reported as a disagreement.
"""

from __future__ import annotations

import argparse
import os

from model.geometry import Segment
from scheduler_explorer.loops.explorer import DEFAULT_MAX_STATES
from scheduler_explorer.spin.promela import DEADLOCK, build_model, default_command
from scheduler_explorer.spin.spin import SpinError, crosscheck, require_tools
from verify.args import add_start_arguments, positive_int, start_from_args
from verify.common import add_semantics_arguments, cannot_write, check_output_dir, settings_from_args, trace_filename, write_json
from verify.jsonout import dumps


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "crosscheck", help="check one start with SPIN and compare with the explorer",
        description="Exports the start as a Promela model, runs SPIN exhaustively and compares its stored states, "
                    "transitions, deadlocks and verdicts with the explorer's (without symmetry reduction). "
                    "SPIN's counterexample trails are translated into traces and replayed. Exit 0 when SPIN and "
                    "the explorer agree, 1 when they do not, 2 for bad input, when spin or gcc is missing or when SPIN "
                    "cannot check the model (no comparison made).",
        epilog="example: verify crosscheck --ticks 16 0,1,3,5")
    add_start_arguments(p)
    add_semantics_arguments(p)
    p.add_argument("--max-states", type=positive_int, default=DEFAULT_MAX_STATES, help="bound on the explorer's states (default %(default)s)")
    p.add_argument("--keep", metavar="DIR", help="keep model.pml, pan.c and pan in DIR")
    p.add_argument("--out", metavar="DIR", help="write SPIN's counterexamples as trace JSON files into DIR")
    p.add_argument("--no-trails", action="store_true", help="do not translate and replay SPIN's trails")
    p.add_argument("-O", dest="optimize", choices=("0", "1", "2"), default="0",
                   help="gcc optimisation level for pan.c (default 0: these searches are short, compiling is not)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    return p


def run(args, out, err) -> int:
    require_tools()
    start = start_from_args(args)
    domain = "segment" if isinstance(start, Segment) else "circle"
    ticks = start.length if domain == "segment" else start.ticks
    settings = settings_from_args(args, domain, "none")
    for path, option in ((args.out, "--out"), (args.keep, "--keep")):
        if path is not None:
            check_output_dir(path, option)
    if args.keep is not None:  # before the exploration: a folder that cannot be made fails in a second
        try:
            os.makedirs(args.keep, exist_ok=True)
        except OSError as e:
            raise cannot_write(args.keep, e) from None
    model = build_model(ticks, start.positions, settings, command=default_command(ticks, start.positions, settings))
    try:
        c = crosscheck(model, keep=args.keep, trails=not args.no_trails, optimize=f"-O{args.optimize}")
    except SpinError as e:
        print(f"verify crosscheck: SPIN failed on the exported model (no comparison made): {e}", file=err)
        return 2
    e, r = model.exploration, c.spin
    files = {}
    if args.out:
        for prop, tr in r.traces.items():
            path = os.path.join(args.out, "spin-" + trace_filename(tr))
            write_json(path, tr)
            files[prop] = path
    if args.json:
        print(dumps({
            "domain": domain, "ticks": ticks, "n": len(start.positions), "positions": list(start.positions),
            "scheduler": settings.scheduler, "rigid": settings.rigid, "delta": settings.delta,
            "algorithm": settings.algorithm.name, "options": settings.algorithm.options,
            "spin": {"states": r.states, "transitions": r.transitions, "deadlocks": r.deadlocks,
                     "complete": r.complete, "compile_seconds": round(r.compile_seconds, 3),
                     "search_seconds": round(r.search_seconds, 3)},
            "explorer": {"states": e.n_states, "transitions_expected_by_spin": c.expected_transitions,
                         "deadlocks": e.deadlocks, "terminates": e.verdict("terminates"), "complete": e.complete},
            "verdicts": {name: {"spin": a, "explorer": b} for name, a, b in c.rows},
            "trails": {p: {"replay": v, "file": files.get(p)} for p, v in c.replays.items()},
            "agree": c.agree, "mismatches": c.mismatches,
        }), file=out)
        return 0 if c.agree else 1
    motion = "rigid" if settings.rigid else f"non-rigid (delta={settings.delta})"
    print(f"{domain} of {ticks} ticks, robots at {list(start.positions)}; {settings.scheduler}, {motion}; "
          f"algorithm {settings.algorithm.name}", file=out)
    print(f"states:       SPIN {r.states} stored, explorer {e.n_states} (no symmetry reduction)"
          f"  {'same' if r.states == e.n_states else 'DIFFERENT'}", file=out)
    print(f"transitions:  SPIN {r.transitions}, expected {c.expected_transitions} "
          f"(1 + the semantics' distinct successors{' + null rounds' if settings.scheduler == 'ssync' else ''})"
          f"  {'same' if r.transitions == c.expected_transitions else 'DIFFERENT'}", file=out)
    print(f"deadlocks:    SPIN {r.deadlocks} invalid end states, explorer {e.deadlocks} deadlock states"
          f"  {'same' if r.deadlocks == e.deadlocks else 'DIFFERENT'}", file=out)
    width = max(len(n) for n, _, _ in c.rows)
    print(f"  {'property':<{width}}  {'SPIN':<9} explorer", file=out)
    for name, a, b in c.rows:
        extra = ""
        if name == DEADLOCK:
            extra = f"  (explorer's terminates, fair cycles included: {e.verdict('terminates')})"
        prop = "terminates" if name == DEADLOCK else name
        if prop in c.replays:
            extra += f"  trail replays: {c.replays[prop]}" + (f" [{files[prop]}]" if prop in files else "")
        print(f"  {name:<{width}}  {a:<9} {b}{'' if a == b else '  DIFFERENT'}{extra}", file=out)
    print(f"SPIN: compile {r.compile_seconds:.2f} s, search {r.search_seconds:.2f} s", file=out)
    if c.agree:
        print("SPIN and the explorer agree", file=out)
        return 0
    for m in c.mismatches:
        print(f"mismatch: {m}", file=out)
    return 1

