"""``verify continuous``: verdicts on the real circle by symbolic exploration (docs/continuous.md)."""

from __future__ import annotations

import argparse
import json

from model.algorithms.registry import get_algorithm
from model.errors import InputError
from scheduler_explorer.symbolic.symbolic_verdicts import PROPS, all_starts, decide, gaps_of, point_region


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "continuous", help="decide a start (or every start of n robots) on the real circle, symbolically",
        description="Explores every ASYNC execution with non-rigid stops at any real point (any delta > 0) of the "
                    "paper's algorithm (default options) by symbolic states: a mode and a polyhedron over the real "
                    "gaps. HOLDS is a fixpoint of the whole reach set; REFUTED comes with an exact rational "
                    "execution re-executed with the model's decisions; a bound gives UNKNOWN.",
        epilog="examples: verify continuous 0,3,6,10 --ticks 16    verify continuous --all 3")
    p.add_argument("start", nargs="?", help="start positions in ticks, comma-separated (with --ticks)")
    p.add_argument("--ticks", type=int, help="the grid the start is given on (the search itself has no grid)")
    p.add_argument("--all", type=int, metavar="N", help="every start of N robots at once (one region: the simplex of gaps)")
    p.add_argument("--max-states", type=int, default=5_000, help="symbolic states before UNKNOWN (default 5000)")
    p.add_argument("--seconds", type=float, default=None, help="wall-clock bound before UNKNOWN")
    p.add_argument("--stop-on", default="", help="comma-separated properties whose first violation ends the search")
    p.add_argument("--stop-when-all", default="", metavar="P,P",
                   help="comma-separated properties: the search ends once each of them has a violation")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    return p


def _region(args):
    if args.all is not None:
        if args.start is not None:
            raise InputError("give a start or --all N, not both")
        if args.all < 3:
            raise InputError("--all needs at least 3 robots")
        return args.all, all_starts(args.all), f"every start of {args.all} robots", "global"
    if args.start is None or args.ticks is None:
        raise InputError("give START and --ticks M, or --all N")
    try:
        pos = sorted(int(x) for x in args.start.split(","))
    except ValueError:
        raise InputError(f"START must be comma-separated ticks, got {args.start!r}") from None
    if len(set(pos)) != len(pos) or len(pos) < 3 or not all(0 <= x < args.ticks for x in pos):
        raise InputError(f"START must be at least 3 distinct ticks in [0, {args.ticks})")
    return len(pos), point_region(len(pos), gaps_of(args.ticks, pos)), f"{args.start} @ {args.ticks}", None


def _props(text: str, flag: str) -> tuple:
    out = tuple(x for x in text.split(",") if x)
    for x in out:
        if x not in PROPS:
            raise InputError(f"unknown property {x!r} for {flag} (known: {', '.join(PROPS)})")
    return out


def run(args, out, err) -> int:
    n, region, label, table = _region(args)
    stop_on, stop_all = _props(args.stop_on, "--stop-on"), _props(args.stop_when_all, "--stop-when-all")
    res = decide(get_algorithm("paper"), n, region, label, args.max_states, args.seconds, table, stop_on, stop_all)
    st = res.stats
    if args.json:
        doc = {"start": label, "n": n, "complete": res.search.complete,
               "verdicts": {k: str(v) for k, v in res.verdicts.items()},
               "stats": {k: (round(v, 3) if isinstance(v, float) else v) for k, v in st.items()},
               "witnesses": {k: {"start": [str(x) for x in w.start], "delta": str(w.delta),
                                 "steps": [{"action": s.action, "robot": s.robot,
                                            **({"target": str(s.target), "direction": s.direction}
                                               if s.action == "look" else {}),
                                            **({"to": str(s.to)} if s.action == "move" else {})}
                                           for s in w.steps]}
                             for k, w in res.witnesses.items()}}
        out.write(json.dumps(doc, indent=2) + "\n")
        return 0
    out.write(f"{label}: {'fixpoint' if res.search.complete else 'bounded (incomplete)'}, "
              f"{st['states']} symbolic states, {st['look_pieces']} Look pieces, {st['subsumed']} subsumed, "
              f"{st['checks']} solver checks, {st['seconds']:.1f} s\n")
    for prop in PROPS:
        out.write(f"  {prop:15} {res.verdicts[prop]}\n")
    for prop, w in res.witnesses.items():
        out.write(f"  witness ({prop}, replayed exactly, any delta <= {w.delta} of a turn), "
                  f"start {', '.join(map(str, w.start))}:\n")
        for s in w.steps:
            if s.action == "look":
                out.write(f"    robot {s.robot} looks: target {s.target}, direction {s.direction:+d}\n")
            elif s.action == "move":
                out.write(f"    robot {s.robot} moves to {s.to}\n")
            else:
                out.write(f"    robot {s.robot} stops\n")
    return 0
