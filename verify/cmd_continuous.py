"""``verify continuous`` (and ``verify explore --continuous``): verdicts on the real circle by symbolic exploration.

docs/continuous.md.  One start is one search; ``--all N`` decides every start of N robots region by region
(``symbolic_regions``).  Exit codes as ``verify explore``: 0 every property HOLDS, 1 some is REFUTED or
UNKNOWN, 2 bad input.
"""

from __future__ import annotations

import argparse
import json

from model.algorithms.registry import get_algorithm
from model.errors import InputError
from model.geometry import parse_numbers, ring_from_numbers
from model.verdicts import Verdict

# the symbolic explorer loads z3: imported where a command needs it, so that the parser (and `verify explore`) never does

EXIT_CODES = ("exit codes: 0 every property HOLDS on the real circle, 1 some is REFUTED or UNKNOWN (a bound), "
              "2 bad input.")


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "continuous", help="decide a start (or every start of n robots) on the real circle, symbolically",
        description="Explores every ASYNC execution with non-rigid stops at any real point (any delta > 0) of the "
                    "paper's algorithm (default options) by symbolic states: a mode and a polyhedron over the real "
                    "gaps. HOLDS is a fixpoint of the whole reach set; REFUTED comes with an exact rational "
                    "execution re-executed with the model's decisions; a bound gives UNKNOWN. --all N cuts the "
                    "starts (up to rotation and reflection) into polyhedra over the gaps and decides each.",
        epilog=f"{EXIT_CODES}  examples: verify continuous 0,3,6,10 --ticks 16    verify continuous 0,1/5,1/2    "
               "verify continuous --all 3")
    p.add_argument("start", nargs="?", help="start positions, comma-separated: ticks with --ticks, else fractions "
                                            "of a turn")
    p.add_argument("--ticks", type=int, help="the grid the start is given on (the search itself has no grid)")
    p.add_argument("--all", type=int, metavar="N", help="every start of N robots, region by region")
    p.add_argument("--max-states", type=int, default=5_000,
                   help="symbolic states before UNKNOWN (default 5000; with --all: per region)")
    p.add_argument("--seconds", type=float, default=None,
                   help="wall-clock bound before UNKNOWN (with --all: per region)")
    p.add_argument("--stop-on", default="", help="comma-separated properties whose first violation ends the search")
    p.add_argument("--stop-when-all", default="", metavar="P,P",
                   help="comma-separated properties: the search ends once each of them has a violation")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    return p


def parse_start(text: str, ticks: int | None) -> tuple[int, list, str]:
    """(n, the start's gaps in turns, its label) from START and --ticks (InputError if bad)."""
    from scheduler_explorer.symbolic.symbolic_verdicts import gaps_of
    if ticks is not None and ticks < 3:
        raise InputError(f"--ticks must be at least 3, got {ticks}")
    ring = ring_from_numbers(parse_numbers(text), ticks)
    if ring.n < 3:
        raise InputError(f"START needs at least 3 robots, got {ring.n}")
    label = f"{text} @ {ticks}" if ticks is not None else text
    return ring.n, gaps_of(ring.ticks, ring.positions), label


def _props(text: str, flag: str) -> tuple:
    from scheduler_explorer.symbolic.symbolic_verdicts import PROPS
    out = tuple(x for x in text.split(",") if x)
    for x in out:
        if x not in PROPS:
            raise InputError(f"unknown property {x!r} for {flag} (known: {', '.join(PROPS)})")
    return out


def run(args, out, err) -> int:
    stop_on, stop_all = _props(args.stop_on, "--stop-on"), _props(args.stop_when_all, "--stop-when-all")
    if args.max_states < 1:
        raise InputError(f"--max-states must be positive, got {args.max_states}")
    if args.all is not None:
        if args.start is not None or args.ticks is not None:
            raise InputError("give START (with --ticks) or --all N, not both")
        if args.all < 3:
            raise InputError("--all needs at least 3 robots")
        if stop_on or stop_all:
            raise InputError("--stop-on and --stop-when-all are for one start, not --all")
        return run_all(args.all, args.max_states, args.seconds, args.json, out, err)
    if args.start is None:
        raise InputError("give START (ticks with --ticks, else fractions of a turn), or --all N")
    n, gaps, label = parse_start(args.start, args.ticks)
    return run_start(n, gaps, label, args.max_states, args.seconds, stop_on, stop_all, args.json, out)


def run_start(n, gaps, label, max_states, seconds, stop_on, stop_all, as_json, out) -> int:
    from scheduler_explorer.symbolic.symbolic_verdicts import decide, point_region
    res = decide(get_algorithm("paper"), n, point_region(n, gaps), label, max_states, seconds, None, stop_on, stop_all)
    if as_json:
        out.write(json.dumps(_result_doc(res, label), indent=2) + "\n")
    else:
        _write_result(res, label, out, "")
    return 0 if all(v is Verdict.HOLDS for v in res.verdicts.values()) else 1


def run_all(n, max_states, seconds, as_json, out, err) -> int:
    from scheduler_explorer.symbolic.symbolic_regions import combine, decide_regions, region_text
    from scheduler_explorer.symbolic.symbolic_verdicts import PROPS
    def progress(rv):
        err.write(f"{rv.result.region}: {rv.result.stats['states']} states, {rv.seconds:.1f} s\n")
        err.flush()

    rvs = decide_regions(get_algorithm("paper"), n, seconds, max_states, progress=None if as_json else progress)
    combined = {p: combine(rv.verdicts[p] for rv in rvs) for p in PROPS}
    if as_json:
        doc = {"n": n, "regions": [dict(_result_doc(rv.result, rv.result.region),
                                        polyhedron=region_text(rv.region.poly, n), dimension=rv.region.dimension,
                                        seconds=round(rv.seconds, 3))
                                   for rv in rvs],
               "verdicts": {k: str(v) for k, v in combined.items()}}
        out.write(json.dumps(doc, indent=2) + "\n")
    else:
        out.write(f"every start of {n} robots, up to rotation and reflection, in {len(rvs)} regions "
                  f"(polyhedra over the start gaps a0..a{n - 1}, a_k from robot k to robot k+1 clockwise; "
                  f"homogeneous, so the same in ticks or in turns):\n")
        for rv in rvs:
            out.write(f"{rv.result.region} (dimension {rv.region.dimension}): {region_text(rv.region.poly, n)}\n")
            _write_result(rv.result, "", out, "  ")
        out.write(f"every start of {n} robots:\n")
        for prop in PROPS:
            out.write(f"  {prop:15} {combined[prop]}\n")
    return 0 if all(v is Verdict.HOLDS for v in combined.values()) else 1


def explore_route(args, out, err) -> int:
    """``verify explore --continuous START``: ``verify continuous START`` with explore's start arguments.

    Explore's options that the real circle has no use for are refused when given, not ignored."""
    from scheduler_explorer.symbolic.symbolic_verdicts import PROPS
    from scheduler_explorer.loops.settings import DEFAULT_MAX_STATES
    from scheduler_explorer.domain.properties import PROPERTY_NAMES

    unused = [("--segment", args.segment), ("--scheduler", args.scheduler != "async"), ("--rigid", args.rigid),
              ("--delta", args.delta != 1), ("--algorithm", args.algorithm != "paper"), ("--option", bool(args.option)),
              ("--no-reduction", args.no_reduction), ("--graph", args.graph is not None),
              ("--itf", args.itf is not None), ("--ladder", args.ladder != 1), ("--out", args.out != "verify-traces")]
    given = [flag for flag, on in unused if on]
    if given:
        raise InputError(f"--continuous decides the paper's algorithm under ASYNC with stops at any real point "
                         f"(every delta) and writes no trace: {', '.join(given)} cannot apply")
    if tuple(args.properties) != tuple(PROPERTY_NAMES) and not set(args.properties) <= set(PROPS):
        raise InputError(f"--continuous decides {', '.join(PROPS)} only")
    max_states = 5_000 if args.max_states == DEFAULT_MAX_STATES else args.max_states
    n, gaps, label = parse_start(",".join(args.positions), args.ticks)
    return run_start(n, gaps, label, max_states, None, (), (), args.json, out)


def _result_doc(res, label) -> dict:
    return {"start": label, "n": res.n, "complete": res.search.complete,
            "verdicts": {k: str(v) for k, v in res.verdicts.items()},
            "stats": {k: (round(v, 3) if isinstance(v, float) else v) for k, v in res.stats.items()},
            "witnesses": {k: {"start": [str(x) for x in w.start], "delta": str(w.delta),
                              "steps": [{"action": s.action, "robot": s.robot,
                                         **({"target": str(s.target), "direction": s.direction}
                                            if s.action == "look" else {}),
                                         **({"to": str(s.to)} if s.action == "move" else {})}
                                        for s in w.steps]}
                          for k, w in res.witnesses.items()}}


def _write_result(res, label, out, indent) -> None:
    from scheduler_explorer.symbolic.symbolic_verdicts import PROPS
    st = res.stats
    head = f"{label}: " if label else ""
    out.write(f"{indent}{head}{'fixpoint' if res.search.complete else 'bounded (incomplete)'}, "
              f"{st['states']} symbolic states, {st['look_pieces']} Look pieces, {st['subsumed']} subsumed, "
              f"{st['checks']} solver checks, {st['seconds']:.1f} s\n")
    for prop in PROPS:
        out.write(f"{indent}  {prop:15} {res.verdicts[prop]}\n")
    for prop, w in res.witnesses.items():
        out.write(f"{indent}  witness ({prop}, replayed exactly, any delta <= {w.delta} of a turn), "
                  f"start {', '.join(map(str, w.start))}:\n")
        for s in w.steps:
            if s.action == "look":
                out.write(f"{indent}    robot {s.robot} looks: target {s.target}, direction {s.direction:+d}\n")
            elif s.action == "move":
                out.write(f"{indent}    robot {s.robot} moves to {s.to}\n")
            else:
                out.write(f"{indent}    robot {s.robot} stops\n")
