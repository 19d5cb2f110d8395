"""The files and text of a solvability decision: ``verify synthesize`` and ``verify check --solvability``.

``DIR/synthesis.json`` holds the verdicts (the format of ``verify synthesize --json``), ``DIR/tables/`` every
found algorithm (``minsum-verify/algorithm-table@1``, for ``--algorithm table:FILE``), ``DIR/certificates/``
every UNSOLVABLE certificate (``minsum-verify/synthesis-certificate@1``, for ``--recheck``).
"""

from __future__ import annotations

import os

from model.verdicts import Solvability
from synthesis.certificate import certificate
from verify.common import write_json

SCOPE_NOTE = ("discretised model: robots sit on ticks and are stopped only on ticks; SOLVABLE = a decision table "
              "solves every start in scope (re-verified by the explorer), UNSOLVABLE = no decision table does "
              "(certificate re-checked); neither is a statement about the continuous circle (docs/synthesis.md)")


def _name(r) -> str:
    return f"m{r.problem.ticks}-" + r.problem.scope.replace(" ", "-").replace("'", "p").replace(",", "_")


def write_decision(d, out_dir: str) -> dict:
    """Write the decision's tables, certificates and ``synthesis.json`` into ``out_dir``; return the JSON."""
    doc = decision_json(d)
    for r, row in zip(d.results, doc["results"]):
        if row["table"]:
            write_json(os.path.join(out_dir, row["table"]), r.table().to_json())
        elif row["certificate"]:
            write_json(os.path.join(out_dir, row["certificate"]), certificate(r))
    write_json(os.path.join(out_dir, "synthesis.json"), doc)
    return doc


def decision_json(d) -> dict:
    """The decision as ``verify synthesize --json`` prints it (file names relative to its directory)."""
    sc = d.scope
    rows = []
    for r in d.results:
        name = _name(r)
        row = {"scope": r.problem.scope, "ticks": r.problem.ticks, "starts": [list(s) for s in r.problem.starts],
               "verdict": str(r.verdict), "table": None, "certificate": None, "iterations": r.iterations,
               "clauses": len(r.clauses) if r.verdict == Solvability.UNSOLVABLE else r.new_clauses,
               "table_entries": len(r.choices), "explorations": r.explorations, "states": r.states,
               "seconds": round(r.seconds, 2), "reason": r.reason}
        if r.verdict == Solvability.SOLVABLE:
            row["table"] = f"tables/{name}.json"
        elif r.verdict == Solvability.UNSOLVABLE:
            row["certificate"] = f"certificates/{name}.json"
        rows.append(row)
    per_start = [{"start": list(v.start), "class": v.cls, "verdict": str(v.verdict),
                  "finer": None if v.finer is None else str(v.finer), "differs": v.differs} for v in d.starts]
    return {"n": sc.n, "ticks": sc.ticks, "scheduler": sc.scheduler, "delta": sc.delta, "rigid": sc.rigid,
            "scope": SCOPE_NOTE, "results": rows, "starts": per_start}


def text(doc) -> str:
    lines = [f"n = {doc['n']}, {doc['ticks']} ticks, {doc['scheduler']}, delta = {doc['delta']}, "
             f"{'rigid' if doc['rigid'] else 'non-rigid'}", ""]
    w = max(len(r["scope"]) for r in doc["results"]) + 2
    lines.append(f"{'scope':{w}}{'ticks':>6}  {'verdict':11}{'iter':>6}{'clauses':>9}{'entries':>9}{'seconds':>9}  evidence")
    for r in doc["results"]:
        ev = r["table"] or r["certificate"] or r["reason"]
        lines.append(f"{r['scope']:{w}}{r['ticks']:>6}  {r['verdict']:11}{r['iterations']:>6}{r['clauses']:>9}"
                     f"{r['table_entries']:>9}{r['seconds']:>9.2f}  {ev}")
    lines.append("")
    counts: dict[str, dict[str, int]] = {}
    for s in doc["starts"]:
        c = counts.setdefault(s["class"], {})
        c[s["verdict"]] = c.get(s["verdict"], 0) + 1
    lines.append("per class, on " + str(doc["ticks"]) + " ticks: " + "; ".join(
        f"{cls}: " + ", ".join(f"{k} {v}" for k, v in sorted(c.items())) for cls, c in sorted(counts.items())))
    differ = [s for s in doc["starts"] if s["differs"]]
    if any(s["finer"] is not None for s in doc["starts"]):
        lines.append(f"starts whose verdict on {2 * doc['ticks']} ticks differs: "
                     + (", ".join(f"{s['start']} ({s['verdict']} -> {s['finer']})" for s in differ) or "none"))
    lines.append("")
    lines.append("scope: " + doc["scope"])
    return "\n".join(lines)
