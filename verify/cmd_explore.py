"""``verify explore``: every adversarial execution from one start."""

from __future__ import annotations

import argparse
import os

from model.geometry import Segment
from model.scope import scope_of, verdict_text
from model.verdicts import Verdict
from scheduler_explorer.loops.explorer import DEFAULT_MAX_STATES, explore_start, make_oracle
from scheduler_explorer.sweeps.ladder import check_ladder, combined_verdict, explore_ladder, is_stable
from scheduler_explorer.domain.properties import PROPERTIES, PROPERTY_NAMES
from scheduler_explorer.loops.settings import choose_loop, requested_loop
from verify.args import add_start_arguments, positive_int, property_list, start_from_args
from verify.cmd_view import write_page
from verify.common import (
    add_semantics_arguments, cannot_write, check_output_dir, check_output_file, is_trace_filename, run_folder,
    settings_from_args, trace_filename, write_json,
)
from verify.html import explore_html
from verify.itf import itf_filename, itf_trace
from verify.jsonout import dumps
from verify.real_circle import rechecks, reproduces


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "explore", help="explore every adversarial execution from one start and check the properties",
        description="Breadth-first exploration of all executions of the algorithm from one start under an "
                    "adversarial scheduler; a violated property gets a shortest counterexample trace.",
        epilog="exit codes: 0 every property asked (--properties; default all) HOLDS, 1 some is REFUTED or "
               "UNKNOWN (the state bound, an off-grid move), 2 bad input, 130 interrupted.  "
               "example: verify explore --ticks 16 0,1,3,5 --out traces/")
    add_start_arguments(p)
    add_semantics_arguments(p)
    p.add_argument("--no-reduction", action="store_true", help="store every concrete state (no symmetry reduction)")
    p.add_argument("--max-states", type=positive_int, default=DEFAULT_MAX_STATES, help="bound on stored states (default %(default)s); hitting it makes verdicts unknown")
    p.add_argument("--out", default="verify-traces", help="directory for counterexample traces (default ./verify-traces)")
    p.add_argument("--graph", metavar="FILE.graphml", help="write the state graph as GraphML")
    p.add_argument("--itf", metavar="DIR", help="also write each counterexample as an ITF trace (Apalache's Informal "
                                                "Trace Format, NAME.itf.json) into DIR")
    p.add_argument("--ladder", type=positive_int, default=1, metavar="K",
                   help="also explore the start scaled by k onto k*ticks, k = 2..K (the refinement ladder, "
                        "docs/real-circle.md): a verdict per rung, whether it is stable, the combined verdict")
    p.add_argument("--properties", type=property_list, default=PROPERTY_NAMES, metavar="P,P",
                   help=f"only these properties: their verdicts, traces and exit code (default all: "
                        f"{','.join(PROPERTY_NAMES)})")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--continuous", action="store_true",
                   help="decide the start on the real circle instead (every ASYNC execution with stops at any real "
                        "point, any delta): the same as verify continuous START, its exit codes and output")
    return p


def _real_circle(settings, ticks: int, K: int, explorations, prop: str) -> str:
    """What the combined verdict of ``prop`` covers on the real circle (``model.scope``)."""
    vs = [e.verdict(prop) for e in explorations]
    v = combined_verdict(vs, K)
    witness = next((k for k, w in enumerate(vs, 1) if w is Verdict.REFUTED), None)
    reasons = list(dict.fromkeys(r for e in explorations if (r := e.unknown_reason())))
    rechecked = None
    if v is Verdict.REFUTED and witness is not None and rechecks(settings):
        rechecked = reproduces(explorations[witness - 1].trace(prop))
    return verdict_text(v, scope_of(settings.algorithm, ticks, K, settings.delta, settings.rigid, rechecked),
                        witness_ticks=None if witness is None else witness * ticks, reasons=reasons)


def run(args, out, err) -> int:
    if args.continuous:
        from verify.cmd_continuous import explore_route

        return explore_route(args, out, err)
    start = start_from_args(args)
    domain = "segment" if isinstance(start, Segment) else "circle"
    ticks = start.length if domain == "segment" else start.ticks
    settings = settings_from_args(args, domain, "none" if args.no_reduction else "fast", ticks=ticks)
    asked = set(args.properties)
    props = [p for p in PROPERTIES if p.name in asked]
    check_output_dir(args.out, "--out")
    if args.graph:
        check_output_file(args.graph, "--graph")
    if args.itf is not None:  # an empty name is refused, not ignored
        check_output_dir(args.itf, "--itf")
    K = args.ladder
    check_ladder(K, settings)
    # one folder per run (start and settings), so that a second run into --out never sits beside the first's traces
    run_dir = os.path.join(args.out, run_folder(domain, ticks, start.positions, settings, K))
    _remove_old_traces(run_dir)
    def rung_done(m, ek, seconds):
        if K > 1:
            print(f"rung {m} ticks: {ek.n_states:,} states, {seconds:.1f} s", file=err, flush=True)

    explorations = explore_ladder(ticks, start.positions, settings, K, progress=rung_done, explore=_explorer(err))
    e = explorations[0]
    files, texts, itf_files = {}, {}, {}
    shown = []  # (property, trace, file name) for report.html, which sits beside the traces
    rung_files: list[dict] = []
    for k, ek in enumerate(explorations, 1):
        rung_files.append({})
        for prop in ek.violations:
            if prop not in asked:
                continue
            tr = ek.trace(prop)
            if tr is None:  # an off-grid move leaves the recorded violation UNKNOWN
                continue
            path = os.path.join(run_dir, trace_filename(tr))
            write_json(path, tr)
            rung_files[-1][prop] = path
            shown.append((prop, tr, os.path.basename(path)))
            if k > 1:
                continue
            files[prop] = path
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
    real = {p.name: _real_circle(settings, ticks, K, explorations, p.name) for p in props} if domain == "circle" else {}
    combined = {p.name: combined_verdict([x.verdict(p.name) for x in explorations], K) for p in props}
    result = {
        "domain": domain, "ticks": ticks, "n": len(start.positions), "positions": list(start.positions),
        "scheduler": settings.scheduler, "rigid": settings.rigid, "delta": settings.delta,
        "algorithm": settings.algorithm.name, "options": settings.algorithm.options,
        "reduction": settings.reduction, "states": e.n_states, "transitions": e.n_transitions,
        "complete": e.complete, "goal_states": e.goal_states, "deadlocks": e.deadlocks,
        "polygon": list(e.start_polygons[0]) if len(e.start_polygons) == 1 else [list(p) for p in e.start_polygons],
        "properties": {p.name: {"verdict": verdicts[p.name], "trace": files.get(p.name),
                                "violation": texts.get(p.name),
                                **({"itf": itf_files.get(p.name)} if args.itf is not None else {}),
                                **({"real_circle": real[p.name]} if p.name in real and K == 1 else {})}
                       for p in props},
    }
    if K > 1:
        result["rungs"] = [{"ticks": k * ticks, "verdicts": {p: v for p, v in x.verdicts().items() if p in asked}, "states": x.n_states, "transitions": x.n_transitions,
                            "complete": x.complete, "unknown_reason": x.unknown_reason(), "traces": fs}
                           for k, (x, fs) in enumerate(zip(explorations, rung_files), 1)]
        result["ladder"] = {p.name: {"verdicts": [x.verdict(p.name) for x in explorations], "combined": combined[p.name],
                                     "stable": is_stable([x.verdict(p.name) for x in explorations], K),
                                     "real_circle": real.get(p.name)}
                            for p in props}
    if args.graph:
        result["graph"] = args.graph
    result["report"] = os.path.join(run_dir, "report.html")
    write_page(result["report"], explore_html(result, shown))
    if args.json:
        print(dumps(result), file=out)
    else:
        print(f"{domain} of {ticks} ticks, robots at {list(start.positions)}; {settings.scheduler}"
              f"{' rigid' if settings.rigid else f', non-rigid (delta={settings.delta})'}; algorithm {settings.algorithm.name}", file=out)
        steps = len(e.edges)  # crosscheck (SPIN) counts 1 + these; the rest are states with a self-loop
        print(f"states: {e.n_states}, transitions: {e.n_transitions} ({steps} to another state, "
              f"{e.n_transitions - steps} self-loops: {SELF_LOOP})"
              + ("" if e.complete else f" (bound of {settings.max_states} states hit: verdicts are unknown)"), file=out)
        width = max(len(p.name) for p in props)
        for p in props:
            v = verdicts[p.name]
            line = f"  {p.name:<{width}}  {v.word}"
            if p.name in files:
                line += f"  {texts[p.name]}  [{files[p.name]}]"
                if p.name in itf_files:
                    line += f" [{itf_files[p.name]}]"
            print(line, file=out)
        if K > 1:
            _print_ladder(result, explorations, out)
        groups: dict[str, list[str]] = {}
        for prop, text in real.items():
            groups.setdefault(text, []).append(prop)
        if groups:
            print(f"real circle{' (the combined verdicts)' if K > 1 else ''}:", file=out)
        for text, names in groups.items():
            print(f"  {', '.join(names)}: {text}", file=out)
        if args.graph:
            print(f"graph: {args.graph} ({e.n_states} states, {e.n_transitions} transitions)", file=out)
        print(f"report: {result['report']}", file=out)
    return 0 if all(v is Verdict.HOLDS for v in combined.values()) else 1


# what explore's "transitions" adds to the steps between states, which is all verify crosscheck (SPIN) counts
SELF_LOOP = "states where some step changes nothing"


def _explorer(err):
    """``explore_start`` as a sweep's worker runs it: unless a loop is forced (``MINSUM_KERNEL``), the first
    ``sweep.PYTHON_BUDGET`` states in the pure-Python loop, and the kernel (compiled, announced, or loaded)
    only for a start that outgrows them, so that a small run never loads numba."""
    from scheduler_explorer.sweeps.sweep import PYTHON_BUDGET

    def kernel():
        from scheduler_explorer.sweeps.warm_up import COMPILE_NOTICE, warm_up

        warm_up(lambda: print(COMPILE_NOTICE, file=err, flush=True))

    def explore(m, positions, settings):
        if choose_loop(settings, len(positions), m) != "numba":
            return explore_start(m, positions, settings)
        oracle = make_oracle(settings, m)
        if requested_loop(None) == "auto":
            e = explore_start(m, positions, settings, oracle=oracle, loop="python", limit=PYTHON_BUDGET)
            if e.complete or PYTHON_BUDGET >= settings.max_states:
                return e
        kernel()
        return explore_start(m, positions, settings, oracle=oracle)
    return explore


def _remove_old_traces(run_dir: str) -> None:
    """The traces an earlier run with these settings left in ``run_dir`` (another --properties, or a fixed
    algorithm that no longer fails): report.html shows this run's only, and so does the folder."""
    try:
        names = os.listdir(run_dir)
    except FileNotFoundError:
        return
    except OSError as e:
        raise cannot_write(run_dir, e) from None
    for name in names:
        if is_trace_filename(name):
            try:
                os.remove(os.path.join(run_dir, name))
            except OSError as e:
                raise cannot_write(os.path.join(run_dir, name), e) from None


def _print_ladder(result: dict, explorations, out) -> None:
    """The ladder's table: per property the verdict on every rung, the combined one, and whether it is stable."""
    width = max(len(p) for p in result["ladder"])
    ticks = [r["ticks"] for r in result["rungs"]]
    print(f"ladder: the start scaled by k onto k*{result['ticks']} ticks, k = 1..{len(ticks)}: "
          + ", ".join(f"{t} ticks {x.n_states:,} states" + ("" if x.complete else " (bound hit)")
                      for t, x in zip(ticks, explorations)), file=out)
    print(f"  {'property':<{width}}  " + "".join(f"{str(t):<10}" for t in ticks) + "combined  stable", file=out)
    for p, row in result["ladder"].items():
        traces = [r["traces"][p] for r in result["rungs"][1:] if p in r["traces"]]
        print(f"  {p:<{width}}  " + "".join(f"{v.word:<10}" for v in row["verdicts"])
              + f"{row['combined'].word:<10}{'yes' if row['stable'] else 'no'}"
              + (f"  [{traces[0]}]" if traces else ""), file=out)
