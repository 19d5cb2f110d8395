"""Static witnesses in the report (issue 16, item 3): the witness line says what fails, the pairs
[x, v] are explained, and the figure shows the polygon, the assignment as arrows and the lines of
symmetry (from ``model.symmetry`` and ``model.costs``, not recomputed)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from fractions import Fraction

from model.algorithms.registry import get_algorithm
from model.classes import classify
from model.costs import anchored_targets, extremal, optimal_polygons
from model.geometry import Ring
from model.symmetry import reflections
from model.verdicts import Verdict
from proofs import enumeration
from proofs.registry import BY_ID
from proofs.verdict import ENUMERATION, Z3, ClaimResult
from scheduler_explorer.loops.explorer import ExploreSettings
from verify.check import CheckResult
from verify.ledger import LedgerRow
from verify.report import _witness_figure, witness_lines, witness_picture, write_report

SVG = "{http://www.w3.org/2000/svg}"
R2_START = Ring(10, (0, 3, 4, 5, 6))  # Z3's witness of r-2 at n = 5 (the issue's)


def with_class(root, cls):
    return [e for e in root.iter() if cls in e.get("class", "").split()]


def r2_enumeration_witness() -> dict:
    w = enumeration.r2_literal(classify(R2_START))
    assert w is not None, "the enumeration no longer refutes r-2 on this start"
    return {"ticks": 10, "positions": list(R2_START.positions), **w}


def test_an_assignment_witness_draws_its_polygon_and_arrows():
    w = r2_enumeration_witness()
    pic = witness_picture(w, "circle")
    assert pic["polygons"] == [w["polygon"]]
    assert pic["targets"] == [t for _, t in w["assignment"]]
    assert pic["lines"] == list(reflections(R2_START))
    root = ET.fromstring(_witness_figure("r-2", w, "circle", w["text"], pic))
    assert len(with_class(root, "robot")) == 5
    assert len(with_class(root, "polygon")) == 1 and len(with_class(root, "polygon-vertex")) == 5
    moved = sum(x != t for x, t in w["assignment"])
    assert moved and len(with_class(root, "arrow")) == moved
    legend = " ".join(e.text or "" for e in root.iter(SVG + "text"))
    assert "assigned vertex" in legend


def test_a_witness_without_polygon_gets_the_optimal_ones_and_its_line_of_symmetry():
    ring = Ring(12, (0, 1, 11))  # one line, through 0 and 6
    w = {"ticks": 12, "positions": [0, 1, 11], "text": "a made-up failure"}
    pic = witness_picture(w, "circle")
    assert pic["lines"] == [0] == list(reflections(ring))
    assert pic["polygons"][0] in [list(p) for p in optimal_polygons(ring)]
    assert pic["targets"] == list(anchored_targets(ring, extremal(ring)[0]))
    root = ET.fromstring(_witness_figure("l-5", w, "circle", w["text"], pic))
    (axis,) = with_class(root, "line-of-symmetry")
    assert axis.get("data-c") == "0"
    xs = [float(v) for v in axis.get("d").replace("M", "").replace("L", "").split()[0::2]]
    assert math.isclose(xs[0], xs[1])  # tick 0 at the top, tick 6 at the bottom: a vertical axis
    lines = witness_lines(w, w["text"], ENUMERATION, pic)
    assert lines[0] == "Witness (enumeration): 12 ticks, robots at [0, 1, 11]: a made-up failure."
    assert "- lines of symmetry: the axis through 0 and 6" in lines


def test_the_moves_of_a_one_step_witness_are_its_arrows():
    ring = Ring(12, (0, 1, 5))
    w = {"ticks": 12, "positions": [0, 1, 5],
         "moves": {"polygon": [0, 4, 8], "movers": [{"robot": 2, "from": 5, "to": 6, "target": 8, "direction": 1}]}}
    pic = witness_picture(w, "circle")
    assert pic["targets"] == [None, None, 8] and pic["directions"] == [None, None, 1]
    root = ET.fromstring(_witness_figure("l-3", w, "circle", "", pic))
    assert len(with_class(root, "arrow")) == 1 and len(with_class(root, "polygon")) == 1
    assert pic["lines"] == list(reflections(ring))


def test_a_segment_witness_shows_the_targets_of_result_r1():
    w = {"ticks": 6, "positions": [0, 2, 5]}
    pic = witness_picture(w, "segment")
    assert pic["targets"] == [1, 3, 5] and pic["lines"] is None
    root = ET.fromstring(_witness_figure("r-1", w, "segment", "", pic))
    assert len(with_class(root, "arrow")) == 2  # the robot at 5 is at its target already


def test_the_report_says_what_a_z3_witness_shows(tmp_path):
    e = r2_enumeration_witness()
    # A Z3 witness has no text of its own; the solver's reason says what it shows (proofs.recheck).
    z3_witness = {"ticks": 10, "positions": [0, 3, 4, 5, 6], "fractions": [], "moves": {},
                  "detail": {"polygon": e["polygon"], "assignment": e["assignment"]}}
    reason = f"an optimal assignment (cost D* = 5) that is none of the n anchored ones: {e['assignment']}"
    res = CheckResult(5, 20, 10, ExploreSettings(get_algorithm("paper")))
    res.claims = [LedgerRow(BY_ID["r-2"], (ClaimResult("r-2", Z3, 5, Verdict.REFUTED, "every real configuration",
                                                       reason, counterexamples=1, examples=(z3_witness,)),))]
    write_report(res, str(tmp_path), ["check"])
    md = (tmp_path / "report.md").read_text()
    (line,) = [ln for ln in md.splitlines() if ln.startswith("Witness")]
    assert line == f"Witness (z3): 10 ticks, robots at [0, 3, 4, 5, 6]: {reason}."
    def tick(q):
        q = Fraction(q)
        return str(q.numerator) if q.denominator == 1 else f"{float(q):g}"

    arrows = ", ".join(f"{x} -> {tick(t)}" for x, t in e["assignment"])
    assert f"robot at x -> vertex v (in ticks): {arrows}" in md
    assert "a pair [x, v] in the text above says the same" in md
    root = ET.fromstring((tmp_path / "figures" / "r-2-witness.svg").read_text())
    assert with_class(root, "polygon") and with_class(root, "arrow")
