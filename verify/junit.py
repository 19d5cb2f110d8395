"""The claims ledger of ``verify check`` as JUnit XML, so that CI systems show it as tests.

One ``<testsuite>`` for the run (its settings as ``<properties>``, the ledger as the terminal
shows it as ``<system-out>``) and one ``<testcase>`` per ledger claim, named by the claim id, so that
a CI system's history follows a claim from run to run:

* HOLDS passes;
* REFUTED is a ``<failure>``: the message names the methods that refuted the claim with their
  counterexample counts, the body describes the first counterexample (the shortest explored
  trace in words, or the enumeration's or Z3's witness);
* UNKNOWN is ``<skipped>`` with the reason: the methods that could not decide, those that did not
  run, or that only a narrower method (one that checks less than the claim) ran.

Each test case's ``<system-out>`` holds the statement and every method's verdict with its scope.
Standard library only (``xml.etree.ElementTree``); ``junit_xml`` returns the document as text.
"""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET

from model.verdicts import Verdict
from proofs.verdict import EXPLORATION
from verify.describe import narrate
from verify.jsonout import exact
from verify.report import ledger_text

# XML 1.0 has no escape for most control characters; a file name in an algorithm (table:FILE) may hold them.
_NOT_XML = re.compile("[^\t\n\r\u0020-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _text(s) -> str:
    return _NOT_XML.sub("\ufffd", str(s))


def _plural(k: int, word: str) -> str:
    return f"{k} {word}{'' if k == 1 else 's'}"


def _label(row, m) -> str:
    # A claim decided by other claims' enumerations (``Claim.parts``: thm-main) has one method per part.
    return m.method if m.id == row.spec.id else f"{m.method} of {m.id}"


def refuted_message(row) -> str:
    """The methods that refuted the claim, each with its counterexample count."""
    return "refuted by " + ", ".join(f"{_label(row, m)} ({_plural(m.counterexamples, 'counterexample')})"
                                     for m in row.methods if m.verdict is Verdict.REFUTED)


def _witness_text(label: str, w) -> str:
    if not isinstance(w, dict):
        return f"{label}: counterexample start {list(w) if isinstance(w, (list, tuple)) else w}"
    where = f"{w['ticks']} ticks, robots at {w['positions']}" if w.get("positions") is not None and w.get("ticks") else ""
    head = ": ".join(x for x in (where, w.get("text", "")) if x)
    return f"{label}: {head}\n{json.dumps(exact(w))}" if head else f"{label}: {json.dumps(exact(w))}"


def first_counterexample(row) -> str:
    """The first refuting method's first counterexample in words; an explored one as the report tells it."""
    for m in row.methods:
        if m.verdict is not Verdict.REFUTED:
            continue
        if m.method == EXPLORATION and row.traces:
            pos, prop, tr = row.traces[0]
            return "\n".join([f"{_label(row, m)}: shortest counterexample from {list(pos)}, property {prop}, "
                              f"{_plural(len(tr['steps']), 'step')}", *narrate(tr)])
        if m.examples:
            return _witness_text(_label(row, m), m.examples[0])
    return ""


def unknown_reason(row) -> str:
    """Why the combined verdict is UNKNOWN (``verify.ledger.row_verdict``)."""
    reasons = [f"{_label(row, m)}: {m.reason or 'not decided'}"
               for m in row.methods if m.exact and m.verdict is Verdict.UNKNOWN]
    ran = {m.method for m in row.methods}
    reasons += [f"{m}: not run" for m in row.spec.methods if m not in ran]
    if not any(m.exact for m in row.methods):
        narrower = [_label(row, m) for m in row.methods]
        only = f" (only {', '.join(narrower)}, which check{'s' if len(narrower) == 1 else ''} less)" if narrower else ""
        reasons.append("no method that checks the claim as written ran" + only)
    return "; ".join(reasons)


def _methods_text(row) -> str:
    lines = [row.spec.statement]
    for m in row.methods:
        lines.append(f"{_label(row, m)}: {m.verdict.word} ({m.scope}{'; ' + m.reason if m.reason else ''})")
    if row.real_circle:
        lines.append(f"{REAL_CIRCLE}: {row.real_circle}")
    return "\n".join(lines)


REAL_CIRCLE = "real circle"  # the label of what an explored verdict covers there (``LedgerRow.real_circle``)


def junit_xml(res) -> str:
    """The ledger of ``res`` (a ``verify.check.CheckResult``) as a JUnit XML document."""
    s = res.settings
    claims = res.claims
    failures = sum(c.verdict is Verdict.REFUTED for c in claims)
    skipped = sum(c.verdict is Verdict.UNKNOWN for c in claims)
    total = f"{res.seconds.get('total', 0.0):.3f}"
    counts = {"tests": str(len(claims)), "failures": str(failures), "errors": "0", "skipped": str(skipped), "time": total}
    root = ET.Element("testsuites", {"name": "minsum-verify check", **counts})
    suite = ET.SubElement(root, "testsuite", {"name": f"claims ledger, n = {res.n}", **counts})
    props = ET.SubElement(suite, "properties")
    for name, value in (("n", res.n), ("ticks", res.ticks), ("segment_length", res.segment_length),
                        ("scheduler", s.scheduler), ("rigid", s.rigid), ("delta", s.delta),
                        ("algorithm", s.algorithm.name), *((f"option {k}", v) for k, v in s.algorithm.options.items()),
                        ("complete", not res.interrupted),
                        ("rungs", ",".join(map(str, res.real_scope().rungs))),
                        ("grid_independent", s.algorithm.grid_independent)):
        shown = str(value).lower() if isinstance(value, bool) else value  # as report.json writes them
        ET.SubElement(props, "property", {"name": _text(name), "value": _text(shown)})
    classname = f"minsum-verify.n{res.n}"
    for c in claims:
        case = ET.SubElement(suite, "testcase", {"name": _text(c.spec.id), "classname": classname,
                                                 "time": f"{sum(m.seconds for m in c.methods):.3f}"})
        real = f"; {REAL_CIRCLE}: {c.real_circle}" if c.real_circle else ""
        if c.verdict is Verdict.REFUTED:
            ET.SubElement(case, "failure", {"message": _text(refuted_message(c) + real), "type": c.verdict.word}).text = \
                _text(first_counterexample(c))
        elif c.verdict is Verdict.UNKNOWN:
            ET.SubElement(case, "skipped", {"message": _text(unknown_reason(c) + real)})
        ET.SubElement(case, "system-out").text = _text(_methods_text(c))
    ET.SubElement(suite, "system-out").text = _text(ledger_text(res))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
