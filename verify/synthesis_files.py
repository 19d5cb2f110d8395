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
    """Write the decision's tables, certificates and ``synthesis.json`` into ``out_dir``; return the JSON.  A
    ladder (``synthesis.ladder.LadderDecision``) is written by ``write_ladder``."""
    if hasattr(d, "rungs"):
        return write_ladder(d, out_dir)
    doc = decision_json(d)
    return _write(d.results, doc, out_dir)


def _write(results, doc: dict, out_dir: str) -> dict:
    for r, row in zip(results, doc["results"]):
        if row["table"]:
            write_json(os.path.join(out_dir, row["table"]), r.table().to_json())
        elif row["certificate"]:
            write_json(os.path.join(out_dir, row["certificate"]), certificate(r))
    write_json(os.path.join(out_dir, "synthesis.json"), doc)
    return doc


def decision_json(d) -> dict:
    """The decision as ``verify synthesize --json`` prints it (file names relative to its directory); a
    ladder's as ``ladder_json``."""
    if hasattr(d, "rungs"):
        return ladder_json(d)
    sc = d.scope
    rows = [_row(r) for r in d.results]
    per_start = [{"start": list(v.start), "class": v.cls, "verdict": str(v.verdict),
                  "finer": None if v.finer is None else str(v.finer), "differs": v.differs} for v in d.starts]
    return {"n": sc.n, "ticks": sc.ticks, "scheduler": sc.scheduler, "delta": sc.delta, "rigid": sc.rigid,
            "scope": SCOPE_NOTE, "results": rows, "starts": per_start}


def text(doc) -> str:
    if "ladder" in doc:
        return ladder_text(doc)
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


def write_ladder(d, out_dir: str) -> dict:
    """``write_decision`` for a ladder (``synthesis.ladder.LadderDecision``): every rung's tables and
    certificates, and ``synthesis.json`` in the format of ``verify synthesize --ladder K --json``."""
    doc = ladder_json(d)
    return _write(d.results, doc, out_dir)


def ladder_json(d) -> dict:
    """The ladder as ``verify synthesize --ladder K --json`` prints it: the rungs (ticks, seconds), the chains
    of divisibility (as tick counts), every problem, and per start its verdict and evidence on every rung, its
    sorting chain and group."""
    sc, m = d.scope, d.scope.ticks
    rows = [_row(r) for r in d.results]
    evidence: dict = {}  # (ticks, scaled start) -> the row that decided it
    for row in rows:
        for s in row["starts"]:
            evidence[(row["ticks"], tuple(s))] = row
    starts = []
    for v in d.starts:
        per = []
        for k, verdict in enumerate(v.verdicts, 1):
            row = evidence[(k * m, tuple(k * x for x in v.start))]
            per.append({"ticks": k * m, "verdict": str(verdict),
                        "evidence": row["table"] or row["certificate"] or row["reason"]})
        starts.append({"start": list(v.start), "class": v.cls, "needs_ticks": v.need * m, "rungs": per,
                       "chain": [f * m for f in v.chain], "group": str(v.group),
                       "since": None if v.since is None else v.since * m})
    return {"n": sc.n, "ticks": m, "ladder": d.K, "scheduler": sc.scheduler, "delta": sc.delta, "rigid": sc.rigid,
            "scope": SCOPE_NOTE, "rungs": [{"ticks": r.ticks, "seconds": round(r.seconds, 2),
                                            "problems": len(r.results), "shared_clauses": r.shared}
                                           for r in d.rungs],
            "chains": [[f * m for f in c] for c in d.chains], "results": rows, "starts": starts}


def _row(r) -> dict:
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
    return row


_SHORT = {"SOLVABLE": "S", "UNSOLVABLE": "U", "UNKNOWN": "?"}


def ladder_text(doc) -> str:
    """The ladder's text: the rungs with their seconds, the chains, per start its verdicts (S, U, ? for
    UNKNOWN) on every rung and its group, per class the groups counted."""
    m = doc["ticks"]
    lines = [f"n = {doc['n']}, {m} ticks, ladder of {doc['ladder']} rungs, {doc['scheduler']}, delta = "
             f"{doc['delta']}, {'rigid' if doc['rigid'] else 'non-rigid'}",
             "rungs: " + ", ".join(f"{r['ticks']} ticks ({r['seconds']:.1f} s, {r['problems']} problems)"
                                   for r in doc["rungs"]),
             "chains of divisibility: " + "; ".join(" -> ".join(map(str, c)) for c in doc["chains"]), ""]
    ticks = [r["ticks"] for r in doc["rungs"]]
    w = max(len(",".join(map(str, s["start"]))) for s in doc["starts"]) + 2
    lines.append(f"{'start':{w}}{'class':6}" + "".join(f"{t:>6}" for t in ticks) + "  group (chain)")
    for s in doc["starts"]:
        since = f" from {s['since']}" if s["since"] is not None else ""
        lines.append(f"{','.join(map(str, s['start'])):{w}}{s['class']:6}"
                     + "".join(f"{_SHORT[r['verdict']]:>6}" for r in s["rungs"])
                     + f"  {s['group']}{since} ({' -> '.join(map(str, s['chain']))})")
    lines.append("")
    counts: dict = {}
    for s in doc["starts"]:
        c = counts.setdefault(s["class"], {})
        c[s["group"]] = c.get(s["group"], 0) + 1
    lines.append("per class: " + "; ".join(f"{cls}: " + ", ".join(f"{g} {k}" for g, k in sorted(c.items()))
                                           for cls, c in sorted(counts.items())))
    lines.append("evidence per rung (tables, certificates) in synthesis.json; scope: " + doc["scope"])
    return "\n".join(lines)
