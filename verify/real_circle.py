"""The real-circle scope of the ledger's verdicts and the refinement ladder, as the reports show them.

The texts themselves are ``model.scope``'s (each row's is ``LedgerRow.real_circle``); the ladder is
``scheduler_explorer.sweeps.ladder``'s.  Here they become the ledger's lines, report.md's section and
report.json's objects; ``verify.report``, ``verify.html`` and ``verify.junit`` use them.
"""

from __future__ import annotations

from model.scope import off_grid_line
from model.verdicts import Verdict
from proofs.registry import BY_ID
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from scheduler_explorer.simulation.sim_trace import RecheckError, recheck_witness
from verify.common import trace_filename


def _fmt_start(pos) -> str:
    return ",".join(map(str, pos))


def real_circle_groups(res) -> dict[str, list[str]]:
    """Every row's real-circle scope (``LedgerRow.real_circle``): text -> claim ids, in ledger order."""
    out: dict[str, list[str]] = {}
    for c in res.claims:
        if c.real_circle:
            out.setdefault(c.real_circle, []).append(c.spec.id)
    return out


def algorithm_kind(res) -> str:
    alg = res.settings.algorithm
    return (f"algorithm {alg.name}, " + ("a function of real positions" if alg.grid_independent else
                                         "not claimed to be a function of real positions"))


def off_grid_starts(res) -> list[tuple[int, ...]]:
    """The circle starts left UNKNOWN by an off-grid move (on some rung of the ladder)."""
    sweep = res.decided_circle
    if sweep is None:
        return []
    return [s.positions for s in sweep.starts if s.off_grid and any(Verdict(v) is Verdict.UNKNOWN for _, v in s.verdicts)]


def real_circle_lines(res) -> list[str]:
    """The ledger's lines on the real circle: each row's scope, grouped by text; off-grid starts."""
    lines = [f"real circle ({algorithm_kind(res)}), what each row covers:"]
    lines += [f"  {text}: {', '.join(ids)}" for text, ids in real_circle_groups(res).items()]
    off = off_grid_starts(res)
    if off:
        lines.append(f"  {off_grid_line(len(off))}")
    return lines


def _verdicts_text(vs) -> str:
    return " -> ".join(v.word for v in vs)


def _changes(starts, props, limit: int | None) -> str:
    shown = starts if limit is None else starts[:limit]
    more = "" if limit is None or len(starts) <= limit else f"; ... ({len(starts) - limit} more)"
    return "; ".join(f"{_fmt_start(s.positions)} ({_verdicts_text(s.verdicts(props))})" for s in shown) + more


def ladder_claims(res) -> list[tuple[str, int, list]]:
    """Per explore row of the circle: (claim id, its starts, those whose claim verdict changes between rungs)."""
    out = []
    for c in res.claims:
        if not c.spec.classes or c.spec.classes == ("segment",):
            continue
        among = {p for p, k in res.classifications.items() if k.subclass in c.spec.classes}
        out.append((c.spec.id, len(among), list(res.ladder.changed(c.spec.properties, among))))
    return out


def ladder_lines(res, limit: int | None = 8) -> list[str]:
    """The ladder in the ledger: its rungs, and per claim and per property the starts whose verdict changes."""
    lad = res.ladder
    rungs = ", ".join(f"{t} ticks ({st:,} states, {sec:.1f} s)" for t, st, sec in zip(lad.rung_ticks(), lad.states, lad.seconds))
    lines = [f"ladder: the {len(lad.starts)} circle starts, each also scaled by k onto k*{res.ticks} ticks: {rungs}"
             + (" INTERRUPTED" if lad.interrupted else ""),
             "  starts whose verdict changes between rungs (coarse positions; verdicts per rung):"]
    for cid, total, changed in ladder_claims(res):
        lines.append(f"  {cid}: " + ("no start of its classes" if not total else f"stable on all {total}" if not changed else
                                     f"{len(changed)} of {total} change: {_changes(changed, BY_ID[cid].properties, limit)}"))
    for prop in PROPERTY_NAMES:
        changed = list(lad.changed(prop))
        lines.append(f"  property {prop}: " + ("stable" if not changed else
                                                f"{len(changed)} change: {_changes(changed, prop, limit)}"))
    return lines


def ladder_intro(res) -> str:
    """What the ladder is and how its rungs combine, in report.md's words."""
    return (f"Every circle start of {res.ticks} ticks is also explored scaled by k onto k·{res.ticks} ticks, k = 2..{res.rungs}: "
            "the same start, with every execution whose stops are multiples of 1/(k·m) of a turn (δ the same number "
            "of ticks on every rung). Per start and property the rungs combine as REFUTED when any rung refutes (the "
            "witness is that rung's), HOLDS when every rung holds, else UNKNOWN; the ledger decides each claim by "
            "these combined verdicts. A start is *stable* when every rung gives it the same verdict.")


def ladder_json(res) -> dict:
    lad = res.ladder
    return {"rungs": list(lad.rung_ticks()), "seconds": list(lad.seconds), "states": list(lad.states),
            "interrupted": lad.interrupted,
            "changed": {p: [list(s.positions) for s in lad.changed(p)] for p in PROPERTY_NAMES},
            "claims": {cid: {"starts": total, "changed": [list(s.positions) for s in changed]}
                       for cid, total, changed in ladder_claims(res)}}


def recheck_real(res) -> dict[str, bool]:
    """Every circle witness of a grid-independent algorithm re-executed by the continuous simulator
    (``sim_trace.recheck_witness``): trace file name -> whether the violation showed again on real positions.
    A grid-dependent algorithm's witnesses are not executions of the real circle, so none is re-checked."""
    sweep = res.decided_circle
    if sweep is None or not rechecks(res.settings):
        return {}
    return {trace_filename(tr): reproduces(tr) for s in sweep.starts for _, tr in s.traces}


def rechecks(settings) -> bool:
    """Whether the continuous simulator re-executes witnesses of these settings: a grid-independent algorithm,
    ASYNC and non-rigid on the circle (the semantics it has)."""
    return (settings.algorithm.grid_independent and settings.domain == "circle" and settings.scheduler == "async"
            and not settings.rigid)


def reproduces(trace: dict) -> bool:
    """Whether the continuous simulator finds the witness's violation again on real positions."""
    try:
        recheck_witness(trace)
        return True
    except RecheckError:
        return False
