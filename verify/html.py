"""The HTML pages: ``report.html`` of ``verify check`` and ``verify explore``, and ``verify view``'s trace viewer.

A page is one file that needs nothing else: its style sheet and script are the
package's ``verify/assets/viewer.css`` and ``viewer.js``, inlined, and a
Content-Security-Policy forbids every fetch, so a page that would reach the
network fails in the browser instead of leaking.  What the page shows is one
JSON object in a ``<script type="application/json" id="minsum-data">`` element
(the traces as ``minsum-verify/trace@1`` dicts); the script draws it as SVG.
Every number a picture needs beyond the trace (optimal polygons, lines of
symmetry, classes, the direction of each committed move) is computed here by
``model``, so the script only draws.

Nothing here writes a file or prints: each function returns the page's text.
"""

from __future__ import annotations

import json
from fractions import Fraction
from html import escape
from importlib import resources

from model.classes import classify
from model.costs import optimal_polygons
from model.errors import InputError
from model.geometry import Ring, Segment
from model.segment import targets as segment_targets
from model.symmetry import reflections
from model.verdicts import WORDS, Verdict
from proofs.enumeration import reached
from proofs.verdict import STARTS_AS_EXAMPLES, Z3
from verify.common import trace_filename
from verify.describe import header, narrate
from verify.jsonout import exact
from verify.real_circle import algorithm_kind, ladder_intro, ladder_lines, real_circle_lines

PAGE_FORMAT = "minsum-verify/html-data@1"
# Inline style and script only: no fetch of any kind, not even of an image.
CSP = ("default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:; "
       "base-uri 'none'; form-action 'none'")


def asset(name: str) -> str:
    """The text of a file of ``verify/assets`` (shipped as package data)."""
    return resources.files("verify").joinpath("assets", name).read_text(encoding="utf-8")


def _script_json(obj) -> str:
    # No raw "<" at all, so nothing in the data ("</script>", "<!--") can end or change the element.
    return json.dumps(exact(obj), ensure_ascii=False, separators=(",", ":")).replace("<", "\\u003c")


def _e(x) -> str:
    return escape(str(x), quote=True)


def page(title: str, body: str, data: dict) -> str:
    """A complete page: ``body`` (HTML) with ``data`` for the script, the assets inlined."""
    data = {"format": PAGE_FORMAT, "verdicts": list(WORDS), **data}
    return "\n".join([
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        f'<meta http-equiv="Content-Security-Policy" content="{CSP}">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_e(title)}</title>",
        f"<style>\n{asset('viewer.css')}</style>",
        "</head>",
        "<body>",
        '<noscript><p class="noscript">The pictures and the trace viewer need JavaScript.</p></noscript>',
        body,
        f'<script type="application/json" id="minsum-data">{_script_json(data)}</script>',
        f"<script>\n{asset('viewer.js')}</script>",
        "</body>",
        "</html>",
        "",
    ])


# --- what the script draws ----------------------------------------------------------------------


def _axes(ring: Ring) -> list[list[Fraction]]:
    """Each line of symmetry as the two points of the circle it passes through, in ticks."""
    half = Fraction(ring.ticks, 2)
    return [[Fraction(c, 2), Fraction(c, 2) + half] for c in reflections(ring)]


def _shorter_way(x, t, m: int) -> int:
    """+1 (clockwise) or -1: the direction of the shorter arc from x to t, clockwise on a tie."""
    return 1 if (Fraction(t) - Fraction(x)) % m <= (Fraction(x) - Fraction(t)) % m else -1


def _directions(trace: dict) -> list[list[int | None]]:
    """Per state, per robot: the direction of its committed move (from the Look that committed it), else None."""
    n = len(trace["states"][0])
    cur: list[int | None] = [None] * n
    out = [[None] * n]
    for st, state in zip(trace["steps"], trace["states"][1:]):
        if st["action"] == "look":
            cur[st["robot"]] = st["direction"] if st["target"] is not None else None
        cur = [d if state[i]["target"] is not None else None for i, d in enumerate(cur)]
        out.append(list(cur))
    return out


def _check_positions(trace: dict) -> None:
    m, circle = trace["ticks"], trace["domain"] == "circle"
    for k, state in enumerate(trace["states"]):
        for i, r in enumerate(state):
            for what in ("pos", "target"):
                p = r[what]
                if p is not None and not (0 <= p < m if circle else 0 <= p <= m):
                    where = f"the ring [0, {m})" if circle else f"the segment [0, {m}]"
                    raise InputError(f"states[{k}][{i}].{what} is {p}, outside {where}")


def trace_data(trace: dict) -> dict:
    """What the viewer draws for one trace: the trace itself and what ``model`` says about its states."""
    _check_positions(trace)
    m = trace["ticks"]
    states = [[r["pos"] for r in s] for s in trace["states"]]
    out = {"trace": trace, "narration": narrate(trace)[: len(states)], "directions": _directions(trace)}
    if trace["domain"] == "circle":
        out["optimal_polygons"] = [list(p) for p in optimal_polygons(Ring(m, tuple(trace["initial"])))]
        # A collision leaves two robots on one tick: no configuration of the model, nothing to say about it.
        rings = [Ring(m, tuple(p)) if len(set(p)) == len(p) else None for p in states]
        out["axes"] = [_axes(r) if r else [] for r in rings]
        cls = [classify(r) if r else None for r in rings]
        out["classes"] = [c.subclass if c else None for c in cls]  # I1' / I1'', as the reports list them
        out["state_optimal_polygons"] = [[list(p) for p in c.optimal_polygons] if c else [] for c in cls]
    else:
        out["segment_targets"] = list(segment_targets(Segment(m, tuple(trace["initial"]))))
    return out


def configuration_view(title: str, domain: str, ticks: int, positions, *, polygon=None, polygon_label: str = "",
                       assignment=(), movers=(), text: str = "", facts: dict | None = None) -> dict:
    """A static picture: one configuration, its lines of symmetry and optimal polygons, and optionally a
    polygon, an assignment (robot -> vertex, drawn the shorter way) and moves (from -> target, direction)."""
    view = {"kind": "config", "title": title, "domain": domain, "ticks": ticks, "positions": list(positions),
            "polygon": list(polygon) if polygon else None, "polygon_label": polygon_label, "text": text, "facts": facts or {}, "arrows": []}
    if domain == "circle":
        ring = Ring(ticks, tuple(positions))
        view["axes"] = _axes(ring)
        view["optimal_polygons"] = [list(p) for p in optimal_polygons(ring)]
        view["class"] = classify(ring).subclass
        view["arrows"] = [{"from": x, "to": t, "direction": _shorter_way(x, t, ticks)} for x, t in assignment]
        view["arrows"] += [{"from": mv["from"], "to": mv["target"], "direction": mv["direction"]} for mv in movers]
    else:
        view["segment_targets"] = list(segment_targets(Segment(ticks, tuple(positions))))
        view["arrows"] = [{"from": x, "to": t, "direction": 1 if t >= x else -1} for x, t in assignment]
    return view


def witness_view(claim_id: str, method: str, witness: dict, text: str, domain: str) -> dict | None:
    """A Z3 or enumeration witness as a picture; None when it names no configuration."""
    pos, m = witness.get("positions"), witness.get("ticks")
    if not pos or not m:
        return None
    detail = witness.get("detail") or {}
    moves = witness.get("moves") or {}
    polygon = witness.get("polygon") or detail.get("polygon") or moves.get("polygon")
    assignment = witness.get("assignment") or detail.get("assignment") or ()
    drawn = {"positions", "ticks", "polygon", "assignment", "text"}
    facts = {k: v for k, v in witness.items() if k not in drawn | {"detail"} and v not in ({}, [], None)}
    facts |= {k: v for k, v in detail.items() if k not in drawn and v not in ({}, [], None)}
    return configuration_view(f"{claim_id}: {method} witness", domain, m, pos, polygon=polygon,
                              polygon_label="the witness's polygon", assignment=assignment,
                              movers=moves.get("movers") or (), text=text, facts=facts)


# --- the pieces of a page -----------------------------------------------------------------------


class _Views:
    """The page's views in order, and the traces they show (each trace stored once)."""

    def __init__(self):
        self.views: list[dict] = []
        self.traces: dict[str, dict] = {}

    def trace(self, trace: dict, title: str, file: str | None, key: str | None = None) -> str:
        key = key or file or trace_filename(trace)
        if key not in self.traces:
            self.traces[key] = trace_data(trace)
        self.views.append({"kind": "trace", "trace": key, "title": title, "file": file})
        return self._element("trace-viewer", len(self.views) - 1)

    def config(self, view: dict | None) -> str:
        if view is None:
            return ""
        self.views.append(view)
        return self._element("config-view", len(self.views) - 1)

    @staticmethod
    def _element(kind: str, index: int) -> str:
        return f'<div class="{kind}" data-view="{index}" tabindex="0"></div>'

    def data(self) -> dict:
        return {"views": self.views, "traces": self.traces}


def _verdict_badge(v: Verdict) -> str:
    return f'<span class="verdict verdict-{v.name.lower()}">{_e(v.word)}</span>'


def _method_flags(m) -> str:
    flags = []
    if m.vacuous:
        flags.append('<span class="flag" title="nothing in the claim\'s class">vacuous</span>')
    if not m.exact:
        flags.append('<span class="flag" title="checks less than the claim: its FAIL refutes, its ok does not count">'
                     'narrower</span>')
    if not reached(m):  # as the text ledger marks it
        flags.append('<span class="flag not-reached" title="an interrupt stopped the run before the method got to the '
                     'claim">(not reached)</span>')
    return " ".join(flags)


def ledger_table(res) -> str:
    """The claims ledger as a table the script makes sortable and filterable."""
    options = "".join(f'<option value="{_e(w)}">{_e(w)}</option>' for w in WORDS)
    rows = []
    for k, c in enumerate(res.claims):
        v = c.verdict
        methods = "".join(f'<li>{_e(m.method)}: {_verdict_badge(m.verdict)}'
                          f'{f" ({m.counterexamples})" if m.counterexamples else ""} {_method_flags(m)}</li>'
                          for m in c.methods)
        scopes = "".join(f"<li><b>{_e(m.method)}</b>: {_e(m.scope)}"
                         f"{f' <i>({_e(m.reason)})</i>' if m.reason else ''}</li>" for m in c.methods)
        if c.real_circle:
            scopes += f'<li class="real-circle"><b>real circle</b>: {_e(c.real_circle)}</li>'
        cid = _e(c.spec.id)
        name = f'<a href="#claim-{cid}">{cid}</a>' if v is Verdict.REFUTED else cid
        rows.append(f'<tr data-claim="{cid}" data-verdict="{_e(v.word)}">'
                    f'<td class="num" data-sort="{k + 1}">{k + 1}</td><td><code>{name}</code></td>'
                    f'<td data-sort="{_e(v.word)}">{_verdict_badge(v)}</td>'
                    f'<td><ul class="methods">{methods}</ul></td>'
                    f'<td class="scope"><ul>{scopes}</ul></td>'
                    f'<td class="num" data-sort="{c.counterexamples}">{c.counterexamples or ""}</td>'
                    f"<td>{_e(c.spec.statement)}</td></tr>")
    return "\n".join([
        '<div class="ledger-controls">',
        '<label>filter <input type="search" id="ledger-filter" placeholder="claim, method, scope, statement"></label>',
        f'<label>verdict <select id="ledger-verdict"><option value="">all</option>{options}</select></label>',
        '<span id="ledger-count"></span>',
        "</div>",
        '<table id="ledger-table" class="sortable">',
        ("<thead><tr>"
         '<th data-type="num" title="order of the registry">#</th><th>claim</th><th>verdict</th><th>methods</th><th>scope</th>'
         '<th data-type="num" title="counterexample starts">counterexample starts</th><th>statement</th>'
         "</tr></thead>"),
        "<tbody>", *rows, "</tbody>", "</table>",
    ])


def class_table(res) -> str:
    t = res.class_table()
    rows = [f"<tr><td>{_e(k)}</td><td class=num>{row['starts']}</td><td class=num>{row['invariant_optimal_polygon']}</td></tr>"
            for k, row in t.items()]
    total = (f"<tr class=total><td>all</td><td class=num>{sum(r['starts'] for r in t.values())}</td>"
             f"<td class=num>{sum(r['invariant_optimal_polygon'] for r in t.values())}</td></tr>")
    return "\n".join(['<table id="class-table"><thead><tr><th>class</th><th>starts</th><th title="starts with an optimal polygon invariant under their symmetries (the premise of the paper, not solvability)">sym.opt.</th></tr></thead>',
                      "<tbody>", *rows, total, "</tbody></table>"])


def _claim_section(c, files: list[str], views: _Views) -> str:
    cid = _e(c.spec.id)
    out = [f'<article class="claim" id="claim-{cid}">', f"<h3><code>{cid}</code> is {_verdict_badge(c.verdict)}</h3>",
           f"<p class=statement>{_e(c.spec.statement)}.</p>", "<ul>"]
    for m in c.methods:
        if m.verdict is Verdict.REFUTED:
            out.append(f"<li>{_e(m.method)}: {m.counterexamples} counterexample(s); scope: {_e(m.scope)}</li>")
    out.append("</ul>")
    domain = "segment" if c.spec.enumeration == "segment" or c.spec.classes == ("segment",) else "circle"
    for m in c.methods:
        if m.verdict is Verdict.REFUTED and m.method not in STARTS_AS_EXAMPLES and m.examples:
            w = m.examples[0]
            text = m.reason if m.method == Z3 else w.get("text", "")
            out.append(views.config(witness_view(c.spec.id, m.method, w, text, domain)))
    traces = list(zip(c.traces, files))
    for k, ((pos, prop, tr), f) in enumerate(traces):
        title = f"{c.spec.id}: counterexample from {list(pos)} ({prop}, {len(tr['steps'])} steps)"
        viewer = views.trace(tr, title, f)
        if k == 0:
            out.append(viewer)
        else:
            out.append(f"<details class=more-traces><summary>{_e(title)}</summary>{viewer}</details>")
    out.append("</article>")
    return "\n".join(out)


def report_html(res, report: dict) -> str:
    """``report.html`` of ``verify check``: ``res`` a CheckResult, ``report`` the report.json object written
    beside it (its trace files, in the order of each claim's traces)."""
    views = _Views()
    refuted = [(c, cj["counterexamples"]) for c, cj in zip(res.claims, report["claims"]) if c.verdict is Verdict.REFUTED]
    body = [f"<header><h1>minsum-verify report: n = {res.n}</h1><pre class=run-header>{_e(header(res))}</pre></header>"]
    if res.interrupted:
        body.append('<p class="warning"><b>INCOMPLETE</b>: the run was interrupted; what finished is reported, the rest '
                    f"is {_e(Verdict.UNKNOWN.word)}.</p>")
    body += ['<nav><a href="#ledger">claims ledger</a> · <a href="#real-circle">real circle</a>'
             + (' · <a href="#ladder">ladder</a>' if res.ladder is not None else "") + ' · <a href="#classes">classes</a>'
             + (' · <a href="#refuted">refuted claims</a>' if refuted else "") + "</nav>",
             '<section id="ledger"><h2>Claims ledger</h2>', ledger_table(res), "</section>",
             f'<section id="real-circle"><h2>On the real circle</h2><p>What each explore row covers ({_e(algorithm_kind(res))}).</p>'
             f'<pre>{_e(chr(10).join(real_circle_lines(res)[1:]))}</pre></section>']
    if res.ladder is not None:
        body.append(f'<section id="ladder"><h2>Refinement ladder</h2><p>{_e(ladder_intro(res))}</p>'
                    f'<pre>{_e(chr(10).join(ladder_lines(res, limit=None)))}</pre></section>')
    body += ['<section id="classes"><h2>Classes</h2>', class_table(res), "</section>"]
    if refuted:
        body.append('<section id="refuted"><h2>Refuted claims</h2>')
        body += [_claim_section(c, files, views) for c, files in refuted]
        body.append("</section>")
    return page(f"minsum-verify report: n = {res.n}", "\n".join(body), views.data())


def explore_html(result: dict, traces: list[tuple[str, dict, str]]) -> str:
    """``report.html`` of ``verify explore``: ``result`` its JSON object, ``traces`` (property, trace, file name)."""
    views = _Views()
    where = f"{result['domain']} of {result['ticks']} ticks, robots at {result['positions']}"
    sched = result["scheduler"] + (" rigid" if result["rigid"] else f", non-rigid (delta={result['delta']})")
    opts = ", ".join(f"{k}={v}" for k, v in result["options"].items())
    names = {prop: name for prop, tr, name in traces if tr["ticks"] == result["ticks"]}  # the start's own grid
    rows = []
    for prop, info in result["properties"].items():
        v = info["verdict"]  # a Verdict: the result before it is written as JSON
        link = f'<a href="{_e(names[prop])}">{_e(names[prop])}</a>' if prop in names else ""
        rows.append(f'<tr data-property="{_e(prop)}"><td><code>{_e(prop)}</code></td><td>{_verdict_badge(v)}</td>'
                    f"<td>{_e(info.get('violation') or '')}</td><td>{link}</td></tr>")
    polygon = result["polygon"] if result["polygon"] and not isinstance(result["polygon"][0], list) else None
    start = views.config(configuration_view("the start", result["domain"], result["ticks"], result["positions"],
                                            polygon=polygon, polygon_label="the polygon the algorithm fixes at the start"))
    body = [f"<header><h1>minsum-verify explore: {_e(where)}</h1>",
            (f"<pre class=run-header>{_e(sched)}; algorithm {_e(result['algorithm'])}\noptions: {_e(opts)}\n"
             f"states: {result['states']}, transitions: {result['transitions']}"
             f"{'' if result['complete'] else ' (state bound hit: verdicts are unknown)'}</pre></header>"),
            '<section id="properties"><h2>Properties</h2>',
            ('<table id="property-table"><thead><tr><th>property</th><th>verdict</th><th>violation</th><th>trace</th>'
             "</tr></thead><tbody>"), *rows, "</tbody></table>", start, "</section>"]
    if traces:
        body.append('<section id="counterexamples"><h2>Counterexamples</h2>')
        for prop, tr, name in traces:
            body.append(views.trace(tr, f"{prop}: {len(tr['steps'])} steps", name))
        body.append("</section>")
    return page(f"minsum-verify explore: {where}", "\n".join(body), views.data())


def trace_html(trace: dict, name: str) -> str:
    """``verify view``'s page: the viewer of one trace (already checked against the format)."""
    views = _Views()
    title = f"{trace['property']} violated: {trace['domain']} of {trace['ticks']} ticks from {trace['initial']}"
    viewer = views.trace(trace, title, name)
    body = (f"<header><h1>{_e(name)}</h1><pre class=run-header>{_e(trace['scheduler'])}, "
            f"{'rigid' if trace['rigid'] else 'non-rigid delta=' + str(trace['delta'])}; algorithm {_e(trace['algorithm'])}"
            f"\noptions: {_e(', '.join(f'{k}={v}' for k, v in trace['options'].items()))}</pre></header>\n{viewer}")
    return page(f"minsum-verify trace: {name}", body, views.data())
