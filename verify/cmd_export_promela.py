"""``verify export-promela``: one start as a self-contained Promela model for SPIN."""

from __future__ import annotations

import argparse
import os

from model.geometry import Segment
from scheduler_explorer.loops.explorer import DEFAULT_MAX_STATES
from scheduler_explorer.spin.promela import build_model, default_command
from verify.args import add_start_arguments, positive_int, start_from_args
from verify.common import add_semantics_arguments, cannot_write, check_output_file, settings_from_args


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "export-promela", help="write one start as a Promela model for SPIN",
        description="Writes the discretised Look-Compute-Move semantics of one start as a Promela model: "
                    "the robots' positions and pending moves are global arrays, the adversary is "
                    "non-determinism, the algorithm's decisions and D* are tables over every configuration "
                    "reachable from the start. SPIN then checks collision_free, min_sum, target_invariance, "
                    "reaches_optimum and deadlocks; its number of stored states equals the explorer's "
                    "without symmetry reduction. Run: spin -a model.pml && gcc -O2 -DSAFETY -o pan pan.c "
                    "&& ./pan -m100000",
        epilog="example: verify export-promela --ticks 16 0,1,3,5 -o model.pml")
    add_start_arguments(p)
    add_semantics_arguments(p)
    p.add_argument("--max-states", type=positive_int, default=DEFAULT_MAX_STATES,
                   help="bound on the explorer's states when tabling the reachable configurations (default %(default)s)")
    p.add_argument("-o", "--output", metavar="FILE.pml", help="where to write the model (default: standard output)")
    return p


def run(args, out, err) -> int:
    start = start_from_args(args)
    domain = "segment" if isinstance(start, Segment) else "circle"
    ticks = start.length if domain == "segment" else start.ticks
    settings = settings_from_args(args, domain, "none", ticks=ticks)
    command = default_command(ticks, start.positions, settings)
    if args.output:
        check_output_file(args.output, "--output")
        command += f" -o {args.output}"
    model = build_model(ticks, start.positions, settings, command=command)
    if not args.output:
        out.write(model.text)
        return 0
    try:
        os.makedirs(os.path.dirname(args.output) or ".", exist_ok=True)
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(model.text)
    except OSError as e:
        raise cannot_write(args.output, e) from None
    print(f"wrote {args.output}: {domain} of {ticks} ticks, robots at {list(start.positions)}, {settings.scheduler}; "
          f"{len(model.configs)} configurations tabled; SPIN should store {model.exploration.n_states} states", file=out)
    print(f"run: spin -a {args.output} && gcc -O2 -DSAFETY -o pan pan.c && ./pan -m100000", file=out)
    return 0
