"""``verify simulate``: seeded adversarial runs on the real circle (exact fractions, docs/simulator.md)."""

from __future__ import annotations

import argparse
import os
import time

from model.errors import InputError
from model.geometry import parse_numbers, ring_from_numbers
from scheduler_explorer.simulation.adversary import STRATEGIES
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.simulation.sim_trace import trace_of
from scheduler_explorer.simulation.simulator import DEFAULT_MAX_STEPS, SimSettings, default_delta, simulate
from verify.args import add_algorithm_argument, algorithm_from_args, positive_int
from verify.common import check_output_file, write_json
from verify.jsonout import dumps

PROGRESS_SECONDS = 2.0  # a progress line on stderr at most this often


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "simulate", help="simulate adversarial runs on the real circle (exact rational stops) and check the properties",
        description="Seeded runs of a grid-independent algorithm on the real circle: the adversary picks activations, "
                    "frame orientations and stops at rational points at least delta into a move (docs/simulator.md). "
                    "Each violated property gets a trace that verify replay re-executes. "
                    "Exit 0 without violation, 1 with one, 2 for bad input.",
        epilog="example: verify simulate --ticks 16 0,1,2,4 --runs 500 --seed 1")
    p.add_argument("positions", nargs="+", help="robot positions, comma separated: ticks with --ticks, else fractions "
                                                "of a turn (0,1/16,5/16,3/8)")
    p.add_argument("--ticks", type=positive_int, help="the start's grid; positions are then ticks")
    add_algorithm_argument(p, "a grid-independent algorithm: paper, a bug-* variant, repaired-real, or one of yours "
                              "(MODULE:NAME, or an entry point of minsum_verify.algorithms) that declares "
                              "grid_independent = True (docs/your-algorithm.md); default paper")
    p.add_argument("--delta", help="δ as a fraction of a turn (e.g. 1/64); default 1/(4m), m the start's grid")
    p.add_argument("--strategy", action="append", choices=STRATEGIES,
                   help="adversary strategy (repeatable; default all, taken in turn)")
    p.add_argument("--runs", type=positive_int, default=200, help="number of runs (default %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="seed of the runs (default %(default)s)")
    p.add_argument("--max-steps", type=positive_int, default=DEFAULT_MAX_STEPS,
                   help="steps after which a run counts as unfinished (default %(default)s)")
    p.add_argument("--stop-at-first", action="store_true",
                   help="end a run at its first violation (default: only a collision ends it early)")
    p.add_argument("--out", help="trace file of the first violation (default "
                                 "verify-traces/simulate-mM-POSITIONS.json); other violated properties go beside "
                                 "it as NAME-PROPERTY.json")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    return p


def _delta(text: str | None, m: int):
    if text is None:
        return default_delta(m)
    vals = parse_numbers(text)
    if len(vals) != 1 or not 0 < vals[0] < 1:
        raise InputError(f"--delta takes one fraction of a turn in (0, 1), got '{text}'")
    return vals[0]


def found_by(v, seed: int) -> dict:
    """The trace's note on who found it (the format's one note, ``trace.VIOLATION_NOTES``)."""
    return {"found_by": f"verify simulate, strategy {v.strategy}, run {v.run}, seed {seed}"}


def _paths(out: str, props) -> dict[str, str]:
    stem, ext = os.path.splitext(out)
    return {p: out if k == 0 else f"{stem}-{p}{ext or '.json'}" for k, p in enumerate(props)}


def run(args, out, err) -> int:
    ring = ring_from_numbers(parse_numbers(args.positions), args.ticks)
    m = ring.ticks
    alg = algorithm_from_args(args)
    delta = _delta(args.delta, m)
    strategies = tuple(dict.fromkeys(args.strategy)) if args.strategy else STRATEGIES
    settings = SimSettings(strategies, args.runs, args.seed, delta, args.max_steps, stop_at_first=args.stop_at_first)
    path = args.out or os.path.join("verify-traces", f"simulate-m{m}-{'_'.join(map(str, ring.positions))}.json")
    check_output_file(path, "--out")
    t0 = last = time.monotonic()

    def progress(rep):
        nonlocal last
        now = time.monotonic()
        if now - last >= PROGRESS_SECONDS:
            last = now
            print(f"simulate: {rep.runs}/{args.runs} runs, {rep.steps} steps, "
                  f"{sum(rep.counts.values())} violation(s), {now - t0:.0f} s", file=err, flush=True)

    rep = simulate(alg, ring.positions, m, settings, progress)
    # per property, the violation of the earliest run (the start's own comes first)
    first: dict = {}
    for v in sorted(rep.violations, key=lambda v: (v.strategy != "start", v.run)):
        first.setdefault(v.prop, v)
    props = sorted(first, key=lambda p: (first[p].strategy != "start", first[p].run, PROPERTY_NAMES.index(p)))
    files = _paths(path, props)
    found = []
    for p in props:
        v = first[p]
        tr = trace_of(alg, rep.ctx, v, found_by(v, args.seed))
        write_json(files[p], tr)
        found.append({"property": p, "trace": files[p], "strategy": v.strategy, "text": tr["violation"]["text"],
                      "runs_violating": rep.counts[p]})
    result = {"ticks": m, "positions": list(ring.positions), "algorithm": alg.name, "delta": delta,
              "strategies": list(strategies), "seed": args.seed, "runs": rep.runs, "steps": rep.steps,
              "runs_by_strategy": rep.runs_by_strategy, "ends": rep.ends, "violations": found}
    if args.json:
        print(dumps(result), file=out)
    else:
        print(f"circle of {m} ticks, robots at {list(ring.positions)}; real-circle ASYNC, non-rigid (delta = {delta} "
              f"of a turn); algorithm {alg.name}", file=out)
        by = ", ".join(f"{s} {k}" for s, k in rep.runs_by_strategy.items())
        print(f"runs: {rep.runs} ({by}), steps: {rep.steps}; "
              f"ends: {', '.join(f'{k} {v}' for k, v in rep.ends.items() if v)}", file=out)
        if not found:
            print("no violation found", file=out)
        for f in found:
            print(f"  {f['property']}  violated in {f['runs_violating']} run(s), first by {f['strategy']}: "
                  f"{f['text']}  [{f['trace']}]", file=out)
    return 1 if found else 0
