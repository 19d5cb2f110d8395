"""The refinement ladder (issue 24, item 3) and the real-circle scope of every verdict (item 4).

The ladder explores the starts of m ticks scaled by k onto k·m ticks; the known flips of 4 @ 16 (min_sum
HOLDS on 16 ticks, REFUTED on 32) are pinned, and every verdict of the ledger, report and JUnit output says
what it covers on the real circle in ``model.scope``'s words.
"""

from __future__ import annotations

import io
import json
import xml.etree.ElementTree as ET

import pytest

from model.algorithms.registry import get_algorithm
from model.algorithms.table import tabulate
from model.scope import GRID_ONLY, Scope, holds_text, off_grid_line, refuted_text, scope_of, unknown_text, verdict_text
from model.verdicts import Verdict
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.ladder import combined_verdict, is_stable, run_ladder, scaled
from scheduler_explorer.domain.properties import PROPERTY_NAMES
from verify.check import run_check
from verify.ledger import CLAIMS
from verify.cli import main

H, R, U = Verdict.HOLDS, Verdict.REFUTED, Verdict.UNKNOWN
PAPER = ExploreSettings(get_algorithm("paper"))
# The starts of 4 @ 16 whose min_sum and target_invariance hold on 16 ticks and are refuted on 32 (0,3,6,10 also
# deadlocks there): measured by exploring every start of 4 @ 16 scaled onto 32 ticks.
FLIPS_4_16 = [(0, 1, 2, 4), (0, 1, 2, 5), (0, 1, 2, 6), (0, 1, 3, 12), (0, 1, 3, 13), (0, 1, 4, 12), (0, 3, 6, 10)]


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(a) for a in argv], out, err)
    return rc, out.getvalue(), err.getvalue()


# --- how rungs combine -------------------------------------------------------------------------------


@pytest.mark.parametrize("verdicts, rungs, combined, stable", [
    ((H, H, H), 3, H, True),
    ((H, R), 2, R, False),
    ((R, H), 2, R, False),
    ((H, U), 2, U, False),
    ((R, U), 2, R, False),
    ((U, U), 2, U, True),
    ((H,), 2, U, False),  # a rung not reached (an interrupt) is not a HOLDS
    ((R,), 2, R, False),
])
def test_rungs_combine_refuted_first_then_unknown(verdicts, rungs, combined, stable):
    assert combined_verdict(verdicts, rungs) is combined
    assert is_stable(verdicts, rungs) is stable


def test_a_flipping_start_and_a_stable_one_at_4_16():
    lad = run_ladder(4, 16, PAPER, 2, [(0, 3, 6, 10), (0, 1, 4, 6)])
    assert lad.rung_ticks() == (16, 32) and not lad.interrupted
    flip, steady = lad.by_positions()[(0, 3, 6, 10)], lad.by_positions()[(0, 1, 4, 6)]
    for prop in ("min_sum", "target_invariance", "terminates"):
        assert flip.verdicts(prop) == (H, R) and flip.verdict(prop) is R and not flip.stable(prop)
        assert flip.witness_rung(prop) == 2
    assert flip.results[1].positions == scaled((0, 3, 6, 10), 2) == (0, 6, 12, 20)
    assert [s.positions for s in lad.changed("min_sum")] == [(0, 3, 6, 10)]
    assert all(steady.stable(p) for p in PROPERTY_NAMES) and steady.verdict("terminates") is R
    assert steady.witness_rung("terminates") == 1
    # the combined start keeps its coarse positions, and its witnesses are those of the rung that refutes
    c = flip.combined()
    assert c.positions == (0, 3, 6, 10) and dict(c.verdicts)["min_sum"] is R and c.states == sum(r.states for r in flip.results)
    assert {p: (t["ticks"], tuple(t["initial"])) for p, t in c.traces} == {
        p: (32, (0, 6, 12, 20)) for p in ("min_sum", "target_invariance", "terminates")}


def test_a_witness_of_the_finer_rung_replays(tmp_path):
    lad = run_ladder(4, 16, PAPER, 2, [(0, 3, 6, 10)])
    trace = dict(lad.starts[0].combined().traces)["min_sum"]
    f = tmp_path / "t.json"
    f.write_text(json.dumps(trace))
    rc, out, err = run("replay", f)
    assert rc == 0 and "reproduces: min_sum violated" in out, (out, err)


def test_n3_at_12_is_stable_on_three_rungs():
    lad = run_ladder(3, 12, PAPER, 3)
    assert len(lad.starts) == 12 and lad.rung_ticks() == (12, 24, 36)
    assert all(s.stable(p) and s.verdict(p) is H for s in lad.starts for p in PROPERTY_NAMES)


@pytest.mark.slow
def test_the_starts_of_4_16_that_change_on_32_ticks_are_the_known_seven():
    lad = run_ladder(4, 16, PAPER, 2, with_traces=False)
    assert len(lad.starts) == 72
    assert [s.positions for s in lad.changed("min_sum")] == FLIPS_4_16
    assert [s.positions for s in lad.changed("target_invariance")] == FLIPS_4_16
    assert [s.positions for s in lad.changed("terminates")] == [(0, 3, 6, 10)]
    assert not lad.changed("collision_free") and not lad.changed("reaches_optimum")
    assert all(s.verdicts("min_sum") == (H, R) for s in lad.changed("min_sum"))


# --- the scope texts ---------------------------------------------------------------------------------


def test_the_scope_texts_of_a_grid_independent_algorithm():
    one = scope_of(get_algorithm("paper"), 16)
    assert holds_text(one) == "every execution whose stops are multiples of 1/16 (its Looks see robots only at such points)"
    assert refuted_text(one) == "an execution of the real circle (stops at multiples of 1/16, any δ ≤ 1/16)"
    assert refuted_text(one, 32) == "an execution of the real circle (stops at multiples of 1/32, any δ ≤ 1/32)"
    assert refuted_text(Scope("paper", True, 16, delta=2), 32).endswith("any δ ≤ 1/16)")
    three = scope_of(get_algorithm("paper"), 16, ladder=3)
    assert three.rungs == (16, 32, 48)
    assert holds_text(three).endswith("on the grid of 16, 32 or 48 ticks (its Looks see robots only at such points); "
                                      "so every execution whose stops are multiples of 1/48")
    assert unknown_text(one, ["2 start(s) hit the state bound"]) == \
        "undecided on the real circle (2 start(s) hit the state bound)"
    assert off_grid_line(3) == "3 starts UNKNOWN: off-grid move" and off_grid_line(1) == "1 start UNKNOWN: off-grid move"


def test_the_simulator_hook_is_claimed_only_when_it_ran():
    base = scope_of(get_algorithm("paper"), 16)
    assert "re-checked" not in refuted_text(base)
    assert refuted_text(scope_of(get_algorithm("paper"), 16, rechecked_real=True)).endswith(", re-checked by the simulator")
    assert refuted_text(scope_of(get_algorithm("paper"), 16, rechecked_real=False)).endswith(GRID_ONLY)


def test_a_grid_dependent_algorithm_says_this_grid_only_on_every_verdict(tmp_path):
    f = tmp_path / "t.json"
    f.write_text(json.dumps(tabulate(get_algorithm("paper").decide_circle, 3, 12).to_json()))
    table = get_algorithm(f"table:{f}")
    assert not table.grid_independent
    for s in (scope_of(table, 12), scope_of(get_algorithm("repaired"), 12, ladder=2)):
        for v in Verdict:
            assert verdict_text(v, s).startswith(GRID_ONLY), (s, v)
    assert holds_text(scope_of(table, 12)) == "this grid only (a decision table belongs to the grid it was made on)"
    assert holds_text(scope_of(get_algorithm("repaired"), 12, ladder=2)) == \
        "this grid only, on each of 12 and 24 ticks alone (repaired is not a function of real positions)"


# --- in the ledger, the reports and JUnit ------------------------------------------------------------


@pytest.fixture(scope="module")
def n4_ladder(tmp_path_factory):
    d = tmp_path_factory.mktemp("n4ladder")
    rc, out, err = run("check", "--n", 4, "--ladder", 2, "--no-proofs", "--out", d, "--junit", d / "j.xml")
    return d, rc, out, err


def test_check_with_a_ladder_reports_every_rung(n4_ladder):
    d, rc, out, err = n4_ladder
    assert rc == 1
    report = json.loads((d / "report.json").read_text())
    circle = [s for s in report["starts"] if s["domain"] == "circle"]
    assert len(circle) == 72
    for s in circle:
        assert [r["ticks"] for r in s["rungs"]] == [16, 32]
        assert all(set(r) == {"ticks", "verdicts"} and list(r["verdicts"]) == list(PROPERTY_NAMES) for r in s["rungs"])
    by = {tuple(s["positions"]): s for s in circle}
    assert by[(0, 1, 2, 4)]["rungs"][0]["verdicts"]["min_sum"] == "HOLDS"
    assert by[(0, 1, 2, 4)]["rungs"][1]["verdicts"]["min_sum"] == "REFUTED"
    assert by[(0, 1, 2, 4)]["verdicts"]["min_sum"] == "REFUTED"  # the combined verdict
    assert [tuple(p) for p in report["ladder"]["changed"]["min_sum"]] == FLIPS_4_16
    assert report["ladder"]["rungs"] == [16, 32]
    # obs-02 (I1'', the flips' class) gains 0,3,6,10, whose deadlock is on 32 ticks only
    assert report["ladder"]["claims"]["obs-02"]["changed"] == [[0, 3, 6, 10]]
    # progress per rung on stderr
    assert "circle@32" in err and "72/72 starts" in err
    # the stability summary in the ledger and report.md, the starts by their coarse positions
    assert "  property min_sum: 7 change: 0,1,2,4 (HOLDS -> REFUTED); 0,1,2,5" in out
    md = (d / "report.md").read_text()
    assert "## The refinement ladder" in md and "0,3,6,10 (HOLDS -> REFUTED)" in md


def test_every_explore_row_says_what_it_covers_on_the_real_circle(n4_ladder):
    d, _, out, _ = n4_ladder
    report = json.loads((d / "report.json").read_text())
    holds = holds_text(scope_of(get_algorithm("paper"), 16, ladder=2))
    by = {c["id"]: c for c in report["claims"]}
    assert by["obs-02"]["verdict"] == "REFUTED"
    # its witness, re-executed by the continuous simulator (``verify.real_circle.recheck_real``)
    assert by["obs-02"]["real_circle"] == ("an execution of the real circle (stops at multiples of 1/16, any δ ≤ 1/16), "
                                           "re-checked by the simulator")
    assert by["lem-correct-symu"]["real_circle"] == holds
    # rows that do not run the algorithm on the circle say what their method covers
    assert by["r-2"]["real_circle"] == "enumeration: the configurations on 16 ticks only"
    assert by["l-1"]["real_circle"] == "the segment [0, 8] on its integer points only, not the circle"
    assert report["real_circle"]["holds"] == holds and report["real_circle"]["rungs"] == [16, 32]
    assert f"  {holds}: " in out
    cases = {c.get("name"): c for c in ET.parse(d / "j.xml").getroot().iter("testcase")}
    assert f"real circle: {holds}" in cases["lem-correct-symu"].find("system-out").text
    assert "real circle: an execution of the real circle" in cases["obs-02"].find("failure").get("message")
    html = (d / "report.html").read_text()
    assert 'id="ladder"' in html and "real circle</b>: an execution of the real circle" in html


def test_a_table_algorithm_is_this_grid_only_in_the_ledger_and_junit(tmp_path):
    f = tmp_path / "t.json"
    f.write_text(json.dumps(tabulate(get_algorithm("paper").decide_circle, 3, 12).to_json()))
    rc, out, err = run("check", "--n", 3, "--algorithm", f"table:{f}", "--no-proofs", "--quiet", "--out", tmp_path / "r",
                       "--junit", tmp_path / "j.xml")
    assert rc == 1 and err == ""  # UNKNOWN: the narrower rows and the segment
    grid_only = holds_text(scope_of(get_algorithm(f"table:{f}"), 12))
    explored = {c.id for c in CLAIMS if c.classes and c.classes != ("segment",)}
    rows = [c for c in json.loads((tmp_path / "r" / "report.json").read_text())["claims"] if c["id"] in explored]
    assert rows and all(c["real_circle"].startswith(grid_only) for c in rows)
    assert f"  {grid_only}: l-3" in out
    systems = [c.find("system-out").text for c in ET.parse(tmp_path / "j.xml").getroot().iter("testcase")]
    assert sum(f"real circle: {grid_only}" in s for s in systems) == len(rows)


def test_an_unknown_row_says_why(tmp_path):
    res = run_check(3, 12, 6, ExploreSettings(get_algorithm("paper"), max_states=3), proofs=False)
    row = next(c for c in res.claims if c.spec.id == "lem-correct-symu")
    assert row.verdict is U
    assert row.real_circle.startswith("undecided on the real circle (") and "hit the state bound" in row.real_circle


# --- the command line --------------------------------------------------------------------------------


@pytest.mark.parametrize("argv, fragment", [
    (["check", "--n", "3", "--ladder", "0"], "must be at least 1, got 0"),
    (["check", "--n", "3", "--ladder", "two"], "'two' is not a whole number"),
    (["check", "--n", "3", "--ladder", "2", "--algorithm", "paper,repaired"], "--ladder takes one algorithm"),
    (["explore", "--ticks", "12", "0,1,5", "--ladder", "-1"], "must be at least 1, got -1"),
    (["explore", "--ticks", "6", "--segment", "0,1,5", "--ladder", "2"], "the segment has none to refine"),
])
def test_bad_ladders_are_one_line_and_exit_2(argv, fragment, tmp_path, no_runs):
    rc, out, err = run(*argv, "--out", tmp_path / "r")
    assert rc == 2 and out == "" and len(err.splitlines()) == 1 and fragment in err, (rc, err)
    assert "Traceback" not in err


def test_a_table_refuses_the_ladder(tmp_path, no_runs):
    f = tmp_path / "t.json"
    f.write_text(json.dumps(tabulate(get_algorithm("paper").decide_circle, 3, 12).to_json()))
    for argv in (["check", "--n", "3"], ["explore", "--ticks", "12", "0,1,5"]):
        rc, out, err = run(*argv, "--algorithm", f"table:{f}", "--ladder", "2", "--out", tmp_path / "r")
        assert rc == 2 and len(err.splitlines()) == 1 and "belongs to the grid it was made on" in err, err


def test_explore_with_a_ladder_text_and_json(tmp_path):
    rc, out, err = run("explore", "--ticks", "16", "0,3,6,10", "--ladder", "2", "--out", tmp_path)
    assert rc == 1
    assert err.splitlines()[0].startswith("rung 16 ticks: 8 states") and err.splitlines()[1].startswith("rung 32 ticks")
    line = next(x for x in out.splitlines() if x.strip().startswith("min_sum") and "combined" not in x and "no" in x)
    assert line.split()[:5] == ["min_sum", "HOLDS", "REFUTED", "REFUTED", "no"]
    assert len(list(tmp_path.glob("*/circle-m32-0_6_12_20-min_sum.json"))) == 1  # in the run's own folder
    rc, out, _ = run("explore", "--ticks", "16", "0,3,6,10", "--ladder", "2", "--out", tmp_path, "--json")
    d = json.loads(out)
    assert [r["ticks"] for r in d["rungs"]] == [16, 32]
    assert d["ladder"]["min_sum"] == {"verdicts": ["HOLDS", "REFUTED"], "combined": "REFUTED", "stable": False,
                                      # the 32-tick witness, re-executed on real positions by the simulator
                                      "real_circle": refuted_text(scope_of(get_algorithm("paper"), 16, 2,
                                                                           rechecked_real=True), 32)}
    assert d["ladder"]["collision_free"]["stable"] is True


def test_an_interrupted_rung_leaves_its_starts_unknown_not_holds():
    def progress(ticks, done, total, r):
        if ticks == 24 and done == 3:
            raise KeyboardInterrupt  # as Ctrl-C would, inside the sweep of the second rung

    lad = run_ladder(3, 12, PAPER, 2, progress=progress)
    assert lad.interrupted and len(lad.starts) == 12
    partial = [s for s in lad.starts if len(s.results) == 1]
    assert len(partial) == 9 and all(s.verdict("min_sum") is U and not s.stable("min_sum") for s in partial)
    assert all(s.verdict("min_sum") is H for s in lad.starts if len(s.results) == 2)
