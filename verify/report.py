"""Turning a CheckResult into the ledger on screen and the report directory.

``ledger_text`` is the one-screen summary; ``write_report`` writes
report.md, report.html (``verify.html``), report.json, counterexamples/*.json,
figures/*.svg and run.txt.  What the renderings say alike (the run's header,
a trace in words) is ``verify.describe``'s.
"""

from __future__ import annotations

import glob
import json
import os
import platform
import shlex
import sys
from fractions import Fraction

from model.costs import anchored_targets, extremal, optimal_polygons, polygon_through
from model.errors import InputError
from model.scope import holds_text, off_grid_line
from model.geometry import Ring, Segment
from model.segment import assignment as segment_assignment
from model.symmetry import reflections
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from verify import __version__
from verify.common import trace_file_patterns, trace_filename
from verify.describe import header, narrate, options_text, scope_line, start_counts
from verify.figures import circle_svg, contact_sheet, segment_svg, trace_frames
from verify.html import report_html
from verify.jsonout import exact
from verify.real_circle import (
    algorithm_kind, ladder_intro, ladder_json, ladder_lines, off_grid_starts, real_circle_lines,
)
from verify.synthesis_files import decision_json, text as synthesis_text
from model.verdicts import Verdict
from proofs.enumeration import reached
from proofs.verdict import ENUMERATION, EXPLORATION, STARTS_AS_EXAMPLES, SYNTHESIS, Z3

# The class table's count of starts with a symmetric optimal polygon: the premise of the paper's
# argument, which is not solvability (verify check --solvability decides that).
SYM_OPT = ("sym.opt. = starts with an optimal polygon invariant under their symmetries (the paper's premise; "
           "not solvability)")
SHORT = {ENUMERATION: "enum", EXPLORATION: "explore", Z3: "z3", SYNTHESIS: "synth"}


def _how(c) -> str:
    # "(v)": the method holds vacuously (no start / configuration of the class).  "(w)": it checks less
    # than the claim (the registry's ``narrower``), so its ok is shown but not counted.  "(not reached)":
    # an interrupt stopped the run before the method got to the claim.
    return " ".join(f"{SHORT[m.method]}:{m.verdict.symbol}{'(v)' if m.vacuous else ''}{'' if m.exact else '(w)'}"
                    f"{'' if reached(m) else '(not reached)'}" for m in c.methods)


def ledger_text(res) -> str:
    lines = [header(res), ""]
    w = max(len(c.spec.id) for c in res.claims)
    hw = max(30, *(len(_how(c)) + 1 for c in res.claims))  # the widest "decided by" keeps a space before the statement
    lines.append(f"{'claim':<{w}}  {'verdict':<8} {'starts':>6}  {'decided by':<{hw}} statement")
    for c in res.claims:
        cex = c.counterexamples
        lines.append(f"{c.spec.id:<{w}}  {c.verdict.word:<8} {cex if cex else '':>6}  {_how(c):<{hw}} {c.spec.statement}")
    lines.append("")
    lines.append("scopes: enum = every start of the sweep; explore = every adversarial execution of every start of "
                 "the claim's classes; z3 = every real configuration of n robots; synth = every algorithm, as a decision\n"
                 "table on the tick grid (m and 2m ticks, verify synthesize); (v) = vacuous, nothing in the claim's class;\n"
                 "(w) = a weaker check than the claim: its FAIL refutes, its ok does not count.\n"
                 "'starts' = counterexample starts.")
    lines.append("")
    lines += real_circle_lines(res)
    if res.ladder is not None:
        lines.append("")
        lines += ladder_lines(res)
    lines.append("")
    lines.append(class_table_text(res))
    if res.interrupted:
        lines.append("")
        lines.append("INCOMPLETE: interrupted; unfinished parts are UNKNOWN, and (not reached) marks the methods "
                     "the run stopped before")
    return "\n".join(lines)


def class_table_text(res) -> str:
    t = res.class_table()
    lines = ["class   starts  sym.opt."]
    for k, row in t.items():
        lines.append(f"{k:<6} {row['starts']:>7} {row['invariant_optimal_polygon']:>9}")
    lines.append(f"{'all':<6} {sum(r['starts'] for r in t.values()):>7} {sum(r['invariant_optimal_polygon'] for r in t.values()):>9}")
    lines.append(SYM_OPT)
    return "\n".join(lines)


def _write(path: str, text: str) -> None:
    """Writes ``path`` whole or not at all: the run may be ended at any moment after Ctrl-C (``verify.cli``)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    partial = os.path.join(os.path.dirname(path), f".{os.path.basename(path)}.partial")
    with open(partial, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(partial, path)


# A report is written in an order in which every file names only files written before it, report.md
# last: whenever the run ends, what is there is consistent, and report.md is there only when all is.
# What an earlier run left in the folder goes first (in the reverse order), so that it is never taken
# for this run's; only files by the names a report gives them, since --out may be a folder of the user's.
_TOP_FILES = ("report.md", "report.html", "report.json", "run.txt")


def _clear(out_dir: str, claim_ids) -> None:
    for name in _TOP_FILES:
        if os.path.isfile(os.path.join(out_dir, name)):
            os.remove(os.path.join(out_dir, name))
    d = glob.escape(out_dir)
    patterns = [os.path.join(d, "counterexamples", p) for p in trace_file_patterns()]
    for slug in sorted({_slug(cid) for cid in claim_ids}):
        s = glob.escape(slug)
        patterns += [os.path.join(d, "figures", name) for name in (f"{s}.svg", f"{s}-step[0-9][0-9][0-9].svg", f"{s}-witness.svg")]
    for pattern in patterns:
        for path in glob.glob(pattern):
            os.remove(path)


def replay_command(path: str) -> str:
    """``verify replay`` of the trace file at ``path`` (relative to the current folder, where check runs)."""
    try:
        rel = os.path.relpath(path)
    except ValueError:  # another drive than the current folder's
        rel = path
    return f"verify replay {shlex.quote(rel)}"


def _slug(s: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in s)


def _tick(q) -> str:
    q = Fraction(q)
    return str(q.numerator) if q.denominator == 1 else (f"{float(q):g}" if q.denominator == 2 else f"{q.numerator}/{q.denominator}")


def witness_picture(w: dict, domain: str) -> dict:
    """What a witness figure shows besides the robots: {"polygons", "targets", "directions", "lines",
    "target_label" (the legend's), "targets_are" (in words)}, from the witness where it says and from
    ``model`` where it does not.

    The polygon and assignment are the witness's own (the assignment claims, r-02 and r-2); a Z3 witness
    of one step shows its movers' moves.  Otherwise the optimal polygons and the assignment anchored at
    the first extremal robot (Result r-2).  ``lines`` are the start's lines of symmetry.
    """
    pos, m = [int(x) for x in w.get("positions") or ()], w.get("ticks")
    detail, moves = w.get("detail") or {}, w.get("moves") or {}
    out = {"polygons": [], "targets": None, "directions": None, "lines": None, "target_label": "assigned vertex",
           "targets_are": "the witness's assignment"}
    try:
        if domain == "segment":
            seg = Segment(m, tuple(pos))
            out["targets"] = [segment_assignment(seg)[seg.positions.index(x)] for x in pos]
            out["target_label"] = out["targets_are"] = "target of Result r-1"
            return out
        ring = Ring(m, tuple(pos))
    except (InputError, TypeError, ValueError):
        return out  # not a start model/ takes: robots only
    out["lines"] = list(reflections(ring))
    given = w.get("assignment") or detail.get("assignment")
    polygon = w.get("polygon") or detail.get("polygon") or moves.get("polygon")
    if given:
        goes = {int(x): t for x, t in given}
        out["targets"] = [goes.get(x) for x in pos]
    elif moves.get("movers"):
        targets, dirs = [None] * len(pos), [None] * len(pos)
        for mv in moves["movers"]:
            i = pos.index(mv["from"]) if mv["from"] in pos else mv["robot"]
            targets[i], dirs[i] = mv["target"], mv["direction"]
        out["targets"], out["directions"] = targets, dirs
        out["target_label"], out["targets_are"] = "move", "the moves of the witness's movers"
    if polygon:
        out["polygons"] = [list(polygon)]
    else:
        out["polygons"] = [list(p) for p in optimal_polygons(ring)]
        if out["targets"] is None:
            e = extremal(ring)[0]
            out["targets"] = list(anchored_targets(ring, e))
            out["target_label"] = f"assignment anchored at r{e}"
            out["targets_are"] = f"the assignment anchored at r{e}, an optimal one (Result r-2)"
            if len(out["polygons"]) > 1:  # the anchored assignment's polygon first
                own = list(polygon_through(ring, ring.positions[e]))
                out["polygons"] = [own] + [p for p in out["polygons"] if p != own]
    return out


def witness_lines(w: dict, text: str, method: str, picture: dict) -> list[str]:
    """The witness in words for report.md: where the robots are, what fails, the polygon, assignment and lines."""
    m, pos = w.get("ticks"), w.get("positions")
    out = [f"Witness ({method}): {m} ticks, robots at {pos}: {text or 'no description given'}."]
    for k, poly in enumerate(picture["polygons"]):
        out.append(f"- {'polygon' if k == 0 else 'also optimal'}: vertices at {', '.join(_tick(v) for v in poly)}")
    if picture["targets"] is not None:
        pairs = ", ".join(f"{_tick(x)} -> {_tick(t)}" for x, t in zip(pos, picture["targets"]) if t is not None)
        out.append(f"- {picture['targets_are']}, robot at x -> vertex v (in ticks): {pairs}"
                   + ("; a pair [x, v] in the text above says the same" if "[[" in (text or "") else ""))
    if picture["lines"] is not None:
        axes = [f"the axis through {_tick(Fraction(c, 2))} and {_tick(Fraction(c, 2) + Fraction(m, 2))}"
                for c in picture["lines"]]
        out.append(f"- lines of symmetry: {'; '.join(axes) if axes else 'none'}")
    return out


def _witness_figure(claim_id: str, w: dict, domain: str, text: str, picture: dict) -> str:
    pos = w.get("positions", [])
    m = w.get("ticks")
    title = f"{claim_id}: counterexample start"
    sub = f"{m} ticks, robots at {pos}"
    if domain == "segment":
        return segment_svg(m, pos, targets=picture["targets"], title=title, subtitle=sub, note=text,
                           target_label=picture["target_label"])
    return circle_svg(m, pos, targets=picture["targets"], directions=picture["directions"], polygon=picture["polygons"],
                      lines=picture["lines"] or (), title=title, subtitle=sub, note=text, target_label=picture["target_label"])


def write_report(res, out_dir: str, argv: list[str]) -> dict:
    """Write the report directory; return the report.json object."""
    os.makedirs(out_dir, exist_ok=True)
    _clear(out_dir, [c.spec.id for c in res.claims])
    cex_dir = os.path.join(out_dir, "counterexamples")
    fig_dir = os.path.join(out_dir, "figures")
    claims_json = []
    md = [f"# minsum-verify report: n = {res.n}", "", "```", header(res), "```", ""]
    if res.interrupted:
        md += ["**INCOMPLETE**: the run was interrupted; what finished is reported, the rest is UNKNOWN.", ""]
    md += ["## Claims ledger", "", f"*real circle*: what the explore row's verdict covers on the real circle ({algorithm_kind(res)}).", "",
           "| claim | verdict | counterexample starts | method: verdict (scope) | real circle | statement |",
           "|---|---|---|---|---|---|"]
    for c in res.claims:
        how = "<br>".join(f"{m.method}: {m.verdict.word} ({m.scope}{'; ' + m.reason if m.reason else ''})" for m in c.methods)
        md.append(f"| `{c.spec.id}` | **{c.verdict.word}** | {c.counterexamples or ''} | {how} | {c.real_circle or ''} | "
                  f"{c.spec.statement} |")
    off = off_grid_starts(res)
    if off:
        md += ["", f"{off_grid_line(len(off))}: " + "; ".join(_fmt_start(p) for p in off[:MAX_LISTED])
               + (" ..." if len(off) > MAX_LISTED else "")]
    if res.ladder is not None:
        md += ["", "## The refinement ladder", "", ladder_intro(res), "", "```", *ladder_lines(res, limit=None), "```"]
    md += ["", "## Classes", "", SYM_OPT, "", "| class | starts | sym.opt. |", "|---|---|---|"]
    for k, row in res.class_table().items():
        md.append(f"| {k} | {row['starts']} | {row['invariant_optimal_polygon']} |")
    md.append("")
    if res.solvability is not None:
        md += ["## Solvability by any algorithm (`verify synthesize`)", "",
               "Each class jointly, then each start alone where no joint table exists; every start also scaled "
               "by two on twice the ticks. Tables (`--algorithm table:FILE`) and certificates (`verify synthesize "
               "--recheck FILE`) are in `synthesis/`.", "", "```", synthesis_text(decision_json(res.solvability)), "```", ""]
    written_traces: dict[str, str] = {}

    def _trace_file(tr: dict) -> str:
        """The trace's file in counterexamples/ (written once), relative to the report."""
        name = trace_filename(tr)  # a ladder's witness is on its rung's ticks, from the scaled start
        if name not in written_traces:
            _write(os.path.join(cex_dir, name), json.dumps(tr, indent=1) + "\n")
            written_traces[name] = os.path.relpath(os.path.join(cex_dir, name), out_dir)
        return written_traces[name]

    for c in res.claims:
        # every (start, property) the claim's exploration refutes has its trace
        files = list(dict.fromkeys(_trace_file(tr) for (pos, prop, tr) in c.traces))
        witness = witnessed_by = None
        for m in c.methods:
            if m.verdict is Verdict.REFUTED and m.examples and m.method not in STARTS_AS_EXAMPLES:
                witness, witnessed_by = m.examples[0], m
                break
        claims_json.append({
            "id": c.spec.id, "statement": c.spec.statement, "verdict": c.verdict.word,
            "method": [m.method for m in c.methods],
            "scope": {m.method: m.scope for m in c.methods},
            "methods": [{"method": m.method, "verdict": m.verdict.word, "scope": m.scope, "counterexample_starts": m.counterexamples,
                         "note": m.reason, "reached": reached(m), "examples": exact(m.examples)} for m in c.methods],
            "counterexample_starts": c.counterexamples,
            "counterexamples": files,
            "witness": exact(witness),
            "real_circle": c.real_circle,
        })
        if c.verdict is not Verdict.REFUTED:
            continue
        md += [f"## `{c.spec.id}` is refuted", "", c.spec.statement + ".", ""]
        for m in c.methods:
            if m.verdict is Verdict.REFUTED:
                md.append(f"- {m.method}: {m.counterexamples} counterexample(s); scope: {m.scope}")
        md.append("")
        if c.traces:
            pos, prop, tr = c.traces[0]
            sheet = contact_sheet(trace_frames(tr), columns=4, title=f"{c.spec.id}: shortest counterexample ({prop})")
            fig = os.path.join(fig_dir, f"{_slug(c.spec.id)}.svg")
            _write(fig, sheet)
            for k, frame in enumerate(trace_frames(tr)):
                _write(os.path.join(fig_dir, f"{_slug(c.spec.id)}-step{k:03d}.svg"), frame)
            trace_file = os.path.join(cex_dir, trace_filename(tr))
            rung = "" if tr["ticks"] == res.ticks else f" scaled by {tr['ticks'] // res.ticks} onto {tr['ticks']} ticks"
            md += [f"Shortest counterexample: start {list(pos)}{rung}, property `{prop}`, {len(tr['steps'])} steps "
                   f"(`{replay_command(trace_file)}` in the folder where `verify check` ran):", ""]
            md += ["    " + line for line in narrate(tr)]
            md += ["", f"![{c.spec.id}](figures/{_slug(c.spec.id)}.svg)", ""]
        elif witness is not None:
            domain = "segment" if c.spec.enumeration == "segment" else "circle"
            if witness.get("positions") is not None and witness.get("ticks"):
                # Z3's witness has no words of its own: the solver's run says what it shows.
                text = witness.get("text") or (witnessed_by.reason if witnessed_by.method == Z3 else "")
                picture = witness_picture(witness, domain)
                fig = os.path.join(fig_dir, f"{_slug(c.spec.id)}-witness.svg")
                _write(fig, _witness_figure(c.spec.id, witness, domain, text, picture))
                md += [*witness_lines(witness, text, witnessed_by.method, picture), "",
                       f"![{c.spec.id}](figures/{_slug(c.spec.id)}-witness.svg)", ""]
            else:
                md += [f"Witness: `{json.dumps(exact(witness))}`", ""]
    per_start = []
    rungs = {} if res.ladder is None else res.ladder.by_positions()
    for sweep, domain in ((res.decided_circle, "circle"), (res.segment, "segment")):
        if sweep is None:
            continue
        for s in sweep.starts:
            cls = res.classifications[s.positions].subclass if domain == "circle" else "segment"
            entry = {"domain": domain, "positions": list(s.positions), "class": cls, "states": s.states,
                     "transitions": s.transitions, "complete": s.complete, "verdicts": dict(s.verdicts),
                     # one trace per violated property (a ladder's: its witness rung's), beside the report
                     "traces": {prop: _trace_file(tr) for prop, tr in s.traces}}
            if domain == "circle":
                # one entry per rung, the first included: without a ladder, the one grid
                explored = rungs[s.positions].results if s.positions in rungs else (s,)
                entry["rungs"] = [{"ticks": k * res.ticks, "verdicts": dict(r.verdicts)} for k, r in enumerate(explored, 1)]
                entry["off_grid"] = s.off_grid
            per_start.append(entry)
    report = {
        "format": "minsum-verify/report@1",
        "n": res.n, "ticks": res.ticks, "segment_length": res.segment_length,
        "scheduler": res.settings.scheduler, "rigid": res.settings.rigid, "delta": res.settings.delta,
        "algorithm": res.settings.algorithm.name, "options": res.settings.algorithm.options,
        "complete": not res.interrupted,
        "start_counts": start_counts(res),
        "claims": claims_json,
        "classes": res.class_table(),
        "property_violations": {
            "circle": res.circle.counts() if res.circle else None,
            "segment": res.segment.counts() if res.segment else None,
        },
        "totals": {
            "circle_states": res.circle.total_states if res.circle else None,
            "circle_transitions": res.circle.total_transitions if res.circle else None,
            "segment_states": res.segment.total_states if res.segment else None,
        },
        "starts": per_start,
        "real_circle": {"algorithm": res.settings.algorithm.name, "grid_independent": res.settings.algorithm.grid_independent,
                        "rungs": list(res.real_scope().rungs), "holds": holds_text(res.real_scope()),
                        "off_grid_starts": [list(p) for p in off]},
        "ladder": None if res.ladder is None else ladder_json(res),
        "z3": [{"id": r.id, "n": r.n, "verdict": r.verdict.word, "seconds": r.seconds,
                "witness": exact(r.witness), "reason": r.reason} for r in res.z3],
        "seconds": res.seconds,
    }
    _write(os.path.join(out_dir, "run.txt"), run_text(argv))
    _write(os.path.join(out_dir, "report.json"), json.dumps(exact(report), indent=1) + "\n")
    _write(os.path.join(out_dir, "report.html"), report_html(res, report))
    _write(os.path.join(out_dir, "report.md"), "\n".join(md) + "\n")  # last: see _TOP_FILES
    return report


def run_text(argv: list[str]) -> str:
    try:
        import z3

        z3v = z3.get_version_string()
    except Exception:  # z3 missing is reported, not fatal, in this file
        z3v = "not installed"
    try:
        import networkx

        nxv = networkx.__version__
    except Exception:
        nxv = "not installed"
    return (f"command: verify {' '.join(argv)}\n"
            f"minsum-verify: {__version__}\n"
            f"python: {sys.version.split()[0]} ({platform.python_implementation()})\n"
            f"z3: {z3v}\nnetworkx: {nxv}\n"
            f"platform: {platform.system()} {platform.machine()}\n")


# --- several algorithms side by side (``verify check --algorithm paper,repaired``) ----------------

MAX_LISTED = 30  # starts listed per difference in report.md; report.json lists them all


def compare_header(cmp) -> str:
    first = cmp.results[0]
    lines = [f"{scope_line(first)}; algorithms {', '.join(cmp.names)}"]
    lines += [f"options ({r.settings.algorithm.name}): {options_text(r) or 'none'}" for r in cmp.results]
    return "\n".join(lines)


def compare_text(cmp) -> str:
    """The ledger of every algorithm, one verdict column each, and the starts each solves per class."""
    lines = [compare_header(cmp), ""]
    rows = list(zip(*[r.claims for r in cmp.results]))
    w = max(len(c.spec.id) for c in cmp.results[0].claims)
    cols = [max(len(name), 16) for name in cmp.names]
    lines.append(f"{'claim':<{w}}  " + "  ".join(f"{name:<{k}}" for name, k in zip(cmp.names, cols)) + "  statement")
    for row in rows:
        cells = [f"{c.verdict.word}{f' ({c.counterexamples})' if c.counterexamples else ''}" for c in row]
        lines.append(f"{row[0].spec.id:<{w}}  " + "  ".join(f"{x:<{k}}" for x, k in zip(cells, cols)) + f"  {row[0].spec.statement}")
    lines.append("")
    lines.append("(k) = counterexample starts. Only the explore rows run the algorithm named; enumeration, Z3 and synthesis\n"
                 "rows are the same for every column (Z3 encodes the paper's steps).")
    lines.append("")
    lines.append(solved_table_text(cmp))
    no_tick = cmp.unsolved_without_tick_polygon()
    worse = [sum(1 for _, _, bad in no_tick if "collision_free" in bad[k] or "min_sum" in bad[k]) for k in range(len(cmp.names))]
    lines.append(f"{len(no_tick)} start(s) with no invariant optimal polygon on ticks (presumably unsolvable on this grid: verify synthesize decides it); "
                 "of these, with a collision or a min_sum violation: " + ", ".join(f"{name} {k}" for name, k in zip(cmp.names, worse)))
    if cmp.interrupted:
        lines.append("")
        lines.append("INCOMPLETE: interrupted; the algorithms after the interrupted one were not run")
    return "\n".join(lines)


def solved_table_text(cmp) -> str:
    t = cmp.solved_table()
    head = ["starts", "sym.opt.", "on ticks", *cmp.names]
    widths = [max(len(h), 6) for h in head]
    lines = ["solved: every property holds on every execution; on ticks: an invariant optimal polygon with tick vertices",
             "class  " + "  ".join(f"{h:>{k}}" for h, k in zip(head, widths))]
    keys = ["starts", "invariant_optimal_polygon", "on_ticks", *cmp.names]
    for cls, row in [*t.items(), ("all", {k: sum(r[k] for r in t.values()) for k in keys})]:
        lines.append(f"{cls:<5}  " + "  ".join(f"{row[k]:>{w}}" for k, w in zip(keys, widths)))
    return "\n".join(lines)


def _fmt_start(pos) -> str:
    return ",".join(map(str, pos))


def write_compare_report(cmp, out_dir: str, argv: list[str]) -> dict:
    """One full report per algorithm in ``out_dir/<name>/``; report.md, report.json and run.txt of
    ``out_dir`` compare them.  Returns the comparison's report.json object."""
    os.makedirs(out_dir, exist_ok=True)
    for name in _TOP_FILES:
        if os.path.isfile(os.path.join(out_dir, name)):
            os.remove(os.path.join(out_dir, name))
    subs = {}
    for r in cmp.results:
        name = r.settings.algorithm.name
        sub = _slug(name)
        write_report(r, os.path.join(out_dir, sub), argv)
        subs[name] = f"{sub}/report.md"
    first = cmp.results[0]
    rows = list(zip(*[r.claims for r in cmp.results]))
    md = [f"# minsum-verify report: n = {first.n}, {' vs '.join(cmp.names)}", "", "```", compare_header(cmp), "```", ""]
    if cmp.interrupted:
        md += ["**INCOMPLETE**: the run was interrupted; what finished is reported, the rest is UNKNOWN.", ""]
    md += ["Each algorithm's own report, with its counterexamples: "
           + ", ".join(f"[{name}]({path})" for name, path in subs.items()) + ".", ""]
    md += ["## Claims ledger, side by side", "",
           "| claim | " + " | ".join(cmp.names) + " | statement |", "|---|" + "---|" * len(cmp.names) + "---|"]
    for row in rows:
        cells = [f"**{c.verdict.word}**" + (f" ({c.counterexamples})" if c.counterexamples else "") for c in row]
        md.append(f"| `{row[0].spec.id}` | " + " | ".join(cells) + f" | {row[0].spec.statement} |")
    md += ["", "(k): counterexample starts. Only the explore rows run the algorithm of their column; enumeration, Z3 and "
           "synthesis rows are the same in every column (Z3 encodes the paper's steps).", ""]
    md += [f"## Starts solved, per class ({' vs '.join(cmp.names)})", "",
           "A start is solved when every property (" + ", ".join(PROPERTY_NAMES) + ") holds on every execution. "
           "*sym.opt.*: some optimal polygon is invariant under the start's symmetries; *on ticks*: one of them has "
           "every vertex on a tick, which is what a run on this grid can reach (the adversary can keep a symmetric "
           "start symmetric at every Look).", ""]
    t = cmp.solved_table()
    keys = ["starts", "invariant_optimal_polygon", "on_ticks", *cmp.names]
    md += ["| class | starts | sym.opt. | on ticks | " + " | ".join(cmp.names) + " |", "|---|" + "---|" * len(keys)]
    for cls, row in [*t.items(), ("all", {k: sum(r[k] for r in t.values()) for k in keys})]:
        md.append(f"| {cls} | " + " | ".join(str(row[k]) for k in keys) + " |")
    md.append("")
    diffs = cmp.differences()
    for label, starts in diffs.items():
        md.append(f"Solved by {label}: {len(starts)}" + (": " + "; ".join(_fmt_start(p) for p in starts[:MAX_LISTED])
                                                         + (" ..." if len(starts) > MAX_LISTED else "") if starts else ""))
        md.append("")
    no_tick = cmp.unsolved_without_tick_polygon()
    md += ["## Starts with no invariant optimal polygon on this grid", "",
           f"{len(no_tick)} start(s) have no invariant optimal polygon with tick vertices: presumably no algorithm "
           "solves them on this grid (`verify synthesize` decides it; at n = 4 it proves each of them unsolvable). An "
           "algorithm must not make them worse: no collision, no min_sum violation. Properties violated there, per "
           "algorithm:", ""]
    if no_tick:
        md += ["| start | class | " + " | ".join(cmp.names) + " |", "|---|---|" + "---|" * len(cmp.names)]
        md += [f"| {_fmt_start(p)} | {cls} | " + " | ".join(bad) + " |" for p, cls, bad in no_tick]
        md.append("")
    report = {
        "format": "minsum-verify/comparison@1",
        "n": first.n, "ticks": first.ticks, "segment_length": first.segment_length,
        "scheduler": first.settings.scheduler, "rigid": first.settings.rigid, "delta": first.settings.delta,
        "algorithms": cmp.names, "complete": not cmp.interrupted, "reports": subs,
        "claims": [{"id": row[0].spec.id, "statement": row[0].spec.statement,
                    "verdicts": {name: c.verdict.word for name, c in zip(cmp.names, row)},
                    "counterexample_starts": {name: c.counterexamples for name, c in zip(cmp.names, row)}} for row in rows],
        "solved": t,
        "differences": {k: [list(p) for p in v] for k, v in diffs.items()},
        "no_tick_polygon": [{"positions": list(p), "class": cls, "violated": dict(zip(cmp.names, bad))} for p, cls, bad in no_tick],
        "seconds": {name: r.seconds for name, r in zip(cmp.names, cmp.results)},
    }
    _write(os.path.join(out_dir, "run.txt"), run_text(argv))
    _write(os.path.join(out_dir, "report.json"), json.dumps(exact(report), indent=1) + "\n")
    _write(os.path.join(out_dir, "report.md"), "\n".join(md) + "\n")
    return report
