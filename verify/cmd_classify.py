"""``verify classify``: the paper's notions for one start, as JSON or a summary."""

from __future__ import annotations

import argparse

from model.classes import classification_dict, classify
from model.geometry import Segment
from model.segment import assignment, brute_force_cost, cost, targets
from verify.args import add_start_arguments, start_from_args
from verify.jsonout import dumps, exact


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "classify", help="classify one start (class I1..I6, D*, extremal robots, optimal polygons, symmetry)",
        description="Classify one start configuration as the paper does, with exact arithmetic.  A rational is "
                    "written as an integer or \"p/q\" (verify.jsonout).  Solvability is not decided here: "
                    "verify synthesize decides it, on a stated grid.",
        epilog="exit codes: 0 classified, 2 bad input.  example: verify classify --ticks 16 0,1,5,6 --json")
    add_start_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return p


def segment_dict(seg: Segment) -> dict:
    return {
        "domain": "segment",
        "ticks": seg.length,
        "n": seg.n,
        "positions": list(seg.positions),
        "targets": list(targets(seg)),
        "assignment": [[x, t] for x, t in zip(seg.positions, assignment(seg))],
        "cost": cost(seg),
        "brute_force_cost": brute_force_cost(seg) if seg.n <= 8 else None,
        "done": seg.positions == targets(seg),
    }


def run(args, out, err) -> int:
    start = start_from_args(args)
    if isinstance(start, Segment):
        d = segment_dict(start)
        if args.json:
            print(dumps(d), file=out)
        else:
            print(f"segment [0, {d['ticks']}], n = {d['n']}, robots at {d['positions']}", file=out)
            print(f"targets (Result r-1): {d['targets']}", file=out)
            print(f"optimal cost: {d['cost']}" + ("" if d["done"] else ""), file=out)
        return 0
    c = classify(start)
    d = classification_dict(c)
    if args.json:
        print(dumps(d), file=out)
        return 0
    print(f"circle of {d['ticks']} ticks, n = {d['n']}, robots at {d['positions']}", file=out)
    print(f"class {d['subclass']}: {d['lines_of_symmetry']} line(s) of symmetry, rotation order {d['rotation_order']}"
          + (", already uniform" if d["uniform"] else ""), file=out)
    print(f"D* = {d['d_star']}, extremal robots at {d['extremal']} ({'unique' if d['unique_optimum'] else 'multiple'} optimal assignment)", file=out)
    print(f"anchored optimal polygons (through an extremal robot): {_polygons(d['anchored_optimal_polygons'])}", file=out)
    print(f"optimal polygons invariant under the symmetry group (any rotation): "
          f"{_polygons(d['invariant_optimal_polygons'])}", file=out)
    print(f"invariant optimal polygon (the paper's premise, not solvability): "
          f"{'yes' if d['has_invariant_optimal_polygon'] else 'no'}", file=out)
    print(f"solvability: not decided here; verify synthesize --n {d['n']} --ticks {d['ticks']} "
          f"--starts {','.join(map(str, d['positions']))} decides it on {d['ticks']} and {2 * d['ticks']} ticks", file=out)
    return 0


def _polygons(polys) -> str:
    """Polygons with their vertices in the JSON's exact form, unquoted: [[5/2, 13/2, ...]]."""
    return "[" + ", ".join("[" + ", ".join(str(exact(v)) for v in p) + "]" for p in polys) + "]"
