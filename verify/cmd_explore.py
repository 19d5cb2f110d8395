"""``verify explore``: every adversarial execution from one start."""

from __future__ import annotations

import argparse
import os

from model.geometry import Segment
from scheduler_explorer.explorer import DEFAULT_MAX_STATES, explore_start
from scheduler_explorer.properties import PROPERTIES
from scheduler_explorer.settings import choose_loop
from verify.args import add_start_arguments, positive_int, start_from_args
from verify.cmd_view import write_page
from verify.common import (
    add_semantics_arguments, cannot_write, check_output_dir, check_output_file, settings_from_args, trace_filename,
    write_json,
)
from verify.html import explore_html
from verify.itf import itf_filename, itf_trace
from verify.jsonout import dumps


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "explore", help="explore every adversarial execution from one start and check the properties",
        description="Breadth-first exploration of all executions of the algorithm from one start under an "
                    "adversarial scheduler; a violated property gets a shortest counterexample trace.",
        epilog="example: verify explore --ticks 16 0,1,3,5 --out traces/")
    add_start_arguments(p)
    add_semantics_arguments(p)
    p.add_argument("--no-reduction", action="store_true", help="store every concrete state (no symmetry reduction)")
    p.add_argument("--max-states", type=positive_int, default=DEFAULT_MAX_STATES, help="bound on stored states (default %(default)s); hitting it makes verdicts unknown")
    p.add_argument("--out", default="verify-traces", help="directory for counterexample traces (default ./verify-traces)")
    p.add_argument("--graph", metavar="FILE.graphml", help="write the state graph as GraphML")
    p.add_argument("--itf", metavar="DIR", help="also write each counterexample as an ITF trace (Apalache's Informal "
                                                "Trace Format, NAME.itf.json) into DIR")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    return p


def run(args, out, err) -> int:
    start = start_from_args(args)
    domain = "segment" if isinstance(start, Segment) else "circle"
    ticks = start.length if domain == "segment" else start.ticks
    settings = settings_from_args(args, domain, "none" if args.no_reduction else "fast")
    check_output_dir(args.out, "--out")
    if args.graph:
        check_output_file(args.graph, "--graph")
    if args.itf is not None:  # an empty name is refused, not ignored
        check_output_dir(args.itf, "--itf")
    if choose_loop(settings, len(start.positions), ticks) == "numba":  # compiled (announced) or loaded now
        from scheduler_explorer.loop_compiled import COMPILE_NOTICE, warm_up

        warm_up(lambda: print(COMPILE_NOTICE, file=err, flush=True))
    e = explore_start(ticks, start.positions, settings)
    files, texts, itf_files = {}, {}, {}
    shown = []  # (property, trace, file name) for report.html, which sits beside the traces
    for prop in e.violations:
        tr = e.trace(prop)
        path = os.path.join(args.out, trace_filename(tr))
        write_json(path, tr)
        files[prop] = path
        shown.append((prop, tr, os.path.basename(path)))
        if args.itf is not None:
            itf_files[prop] = os.path.join(args.itf, itf_filename(tr))
            write_json(itf_files[prop], itf_trace(tr, source=os.path.basename(path)))
        texts[prop] = tr["violation"].get("text")  # in the trace's frame, not a reduced state's
    if args.graph:
        import networkx as nx

        try:
            os.makedirs(os.path.dirname(args.graph) or ".", exist_ok=True)
            nx.write_graphml(e.to_networkx(), args.graph)
        except OSError as ex:
            raise cannot_write(args.graph, ex) from None
    verdicts = e.verdicts()
    result = {
        "domain": domain, "ticks": ticks, "n": len(start.positions), "positions": list(start.positions),
        "scheduler": settings.scheduler, "rigid": settings.rigid, "delta": settings.delta,
        "algorithm": settings.algorithm.name, "options": settings.algorithm.options,
        "reduction": settings.reduction, "states": e.n_states, "transitions": e.n_transitions,
        "complete": e.complete, "goal_states": e.goal_states, "deadlocks": e.deadlocks,
        "polygon": list(e.start_polygons[0]) if len(e.start_polygons) == 1 else [list(p) for p in e.start_polygons],
        "properties": {p.name: {"verdict": verdicts[p.name], "trace": files.get(p.name),
                                "violation": texts.get(p.name),
                                **({"itf": itf_files.get(p.name)} if args.itf is not None else {})}
                       for p in PROPERTIES},
    }
    result["report"] = os.path.join(args.out, "report.html")
    write_page(result["report"], explore_html(result, shown))
    if args.json:
        print(dumps(result), file=out)
    else:
        print(f"{domain} of {ticks} ticks, robots at {list(start.positions)}; {settings.scheduler}"
              f"{' rigid' if settings.rigid else f', non-rigid (delta={settings.delta})'}; algorithm {settings.algorithm.name}", file=out)
        print(f"states: {e.n_states}, transitions: {e.n_transitions}"
              + ("" if e.complete else f" (bound of {settings.max_states} states hit: verdicts are unknown)"), file=out)
        width = max(len(p.name) for p in PROPERTIES)
        for p in PROPERTIES:
            v = verdicts[p.name]
            line = f"  {p.name:<{width}}  {v}"
            if p.name in files:
                line += f"  {texts[p.name]}  [{files[p.name]}]"
                if p.name in itf_files:
                    line += f" [{itf_files[p.name]}]"
            print(line, file=out)
        print(f"report: {result['report']}", file=out)
    return 0 if all(v == "holds" for v in verdicts.values()) else 1
