"""``verify prove --cross cvc5``: cvc5 re-decides every query Z3 decided, from the ``--smt2`` text (issue 28)."""

from __future__ import annotations

import dataclasses
import io
import json

import pytest
import z3

from model.verdicts import Verdict
from proofs import cross
from proofs.cross import CVC5, Decision, cross_check, decide_cvc5, standard_smt2
from proofs.registry import Z3_IDS
from proofs.runner import run_claim
from verify.cli import main


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main(["prove", *argv], out, err)
    return rc, out.getvalue(), err.getvalue()


def _assert_agreement(n):
    results = cross_check(n)
    assert [r.id for r in results] == list(Z3_IDS)
    for r in results:
        assert r.agreement is Verdict.HOLDS, (r.id, [c.to_json() for c in r.cases])
        assert r.cvc5_verdict is r.z3.verdict, r.id
        assert all(c.z3 is c.cvc5.verdict for c in r.cases)
        if r.z3.verdict is Verdict.HOLDS:  # every case of a proved claim was decided by both
            assert len(r.cases) == r.z3.statistics["cases"], r.id
        else:  # Z3 stopped at the first sat case: exactly the cases before it and that one
            assert [c.z3 for c in r.cases][-1] is Verdict.REFUTED
            assert all(c.z3 is Verdict.HOLDS for c in r.cases[:-1])
    return results


def test_agreement_n3():
    assert all(r.z3.verdict is Verdict.HOLDS for r in _assert_agreement(3))


def test_agreement_n4():
    # n = 4 refutes some claims: their sat cases are re-decided too
    assert any(r.z3.verdict is Verdict.REFUTED for r in _assert_agreement(4))


@pytest.mark.slow
@pytest.mark.parametrize("n", [5, 6])
def test_agreement_slow(n):
    _assert_agreement(n)


# ---- Z3's printer -> SMT-LIB 2.6 ---------------------------------------------------------------------

def _smt2(*formulas):
    s = z3.Solver()
    s.add(*formulas)
    return s.to_smt2()


def _formula(text):
    return z3.And(list(z3.parse_smt2_string(text)))


def test_standard_smt2_rewrites_pseudo_booleans_and_empty_connectives_to_equivalent_terms():
    a, b, c = z3.Bools("a b c")
    x = z3.Real("x")
    cases = [z3.PbEq([(a, 2), (b, 3)], 5), z3.PbLe([(a, 2), (b, 3), (c, 1)], 3), z3.PbGe([(a, 2), (c, 1)], 2),
             z3.AtMost(a, b, c, 1), z3.AtLeast(a, b, c, 2), z3.Or(z3.PbEq([(a, 1), (b, 1)], 1), x > 1),
             z3.Or([]), z3.Not(z3.And([])), z3.Implies(z3.And(x > 0, z3.Or([])), a)]
    for f in cases:
        text = _smt2(f)
        std = standard_smt2(text)
        assert "pb" not in std and "at-m" not in std and "at-l" not in std
        assert " or)" not in std and " and)" not in std
        s = z3.Solver()
        s.add(_formula(text) != _formula(std))  # z3 reads both: the same formula
        assert s.check() == z3.unsat, (f, std)
        # and cvc5 reads the standard text, with z3's answer
        s = z3.Solver()
        s.add(f)
        want = Verdict.HOLDS if s.check() == z3.unsat else Verdict.REFUTED
        assert decide_cvc5(std, 5).verdict is want, (f, std)
    assert "(assert\n false)" in standard_smt2(_smt2(z3.Or([])))


def test_standard_smt2_leaves_standard_text_alone():
    x, y = z3.Reals("x y")
    text = _smt2(z3.Or(x < y, z3.And(y < 1, x > 0)), z3.If(x > 0, y, x) >= 0)
    assert standard_smt2(text) == text
    # a file with a rewrite keeps every other character
    mixed = text.replace("(check-sat)", "") + _smt2(z3.Or([])).split("\n", 2)[2]
    assert standard_smt2(mixed) == mixed.replace("(assert\n or)", "(assert\n false)")


def test_cvc5_errors_and_timeouts_are_unknown_with_the_reason():
    nonlinear = "(declare-fun x () Real)(declare-fun y () Real)(assert (= (* x y) 2.0))(check-sat)"
    d = decide_cvc5(nonlinear, 5)
    assert d.verdict is Verdict.UNKNOWN and "non-linear" in d.reason
    assert decide_cvc5("(declare-fun x () Real)(assert (> x 2.0))", 5).reason == "no check-sat"
    assert decide_cvc5("(assert or))(check-sat)", 5) == Decision(Verdict.UNKNOWN, 0.0, "unbalanced parentheses",
                                                                 pytest.approx(0, abs=1))
    negative = "(declare-fun a () Bool)(declare-fun b () Bool)(assert ((_ pbeq 1 1 -1) a b))(check-sat)"
    assert standard_smt2(negative).count("(ite b (- 1) 0)") == 1 and decide_cvc5(negative, 5).verdict is Verdict.REFUTED
    # a real query that cvc5 needs most of a second for (l-8 at n = 4), given a millisecond
    slow = decide_cvc5(_claim_text("l-8", 4), 0.001)
    assert slow.verdict is Verdict.UNKNOWN and slow.reason == "cvc5: timeout"


def _claim_text(cid, n):
    import tempfile
    from pathlib import Path
    with tempfile.TemporaryDirectory() as d:
        run_claim(cid, n, smt2_dir=d)
        return next(Path(d).iterdir()).read_text()


# ---- disagreements and UNKNOWN, through the two solvers' seams ---------------------------------------

def _flip_on(file):
    def decide(text, seconds, name):
        d = decide_cvc5(text, seconds, name)
        if name != file:
            return d
        wrong = {Verdict.HOLDS: Verdict.REFUTED, Verdict.REFUTED: Verdict.HOLDS}[d.verdict]
        return dataclasses.replace(d, verdict=wrong)
    return decide


def test_a_wrong_cvc5_answer_is_a_disagreement(monkeypatch):
    monkeypatch.setitem(cross.DECIDERS, CVC5, _flip_on("r-2_value-n3-case002.smt2"))
    ok, bad = cross_check(3, ["l-5", "r-2:value"])
    assert ok.agreement is Verdict.HOLDS
    assert bad.agreement is Verdict.REFUTED and bad.cvc5_verdict is Verdict.REFUTED
    assert [c.agreement for c in bad.cases] == [Verdict.HOLDS] * 2 + [Verdict.REFUTED] + [Verdict.HOLDS] * 2

    rc, out, err = run("--n", "3", "--claim", "l-5", "--claim", "r-2:value", "--cross", "cvc5")
    assert rc == 1 and err == ""
    assert "DISAGREE: r-2:value r-2_value-n3-case002.smt2: z3 HOLDS, cvc5 REFUTED" in out
    assert "DISAGREEMENT on 1 queries" in out.splitlines()[-1]


def test_a_wrong_z3_answer_is_a_disagreement():
    def wrong_z3(cid, n, **kw):
        r = run_claim(cid, n, **kw)
        return dataclasses.replace(r, verdict=Verdict.REFUTED)  # as if Z3 had found its last case sat

    (r,) = cross_check(3, ["r-2"], z3_run=wrong_z3)
    assert [c.z3 for c in r.cases] == [Verdict.HOLDS, Verdict.REFUTED]
    assert [c.agreement for c in r.cases] == [Verdict.HOLDS, Verdict.REFUTED]


def test_an_unknown_from_cvc5_is_reported_as_unknown(monkeypatch):
    def gives_up(text, seconds, name):
        return Decision(Verdict.UNKNOWN, 0.0, "cvc5: timeout")

    monkeypatch.setitem(cross.DECIDERS, CVC5, gives_up)
    (r,) = cross_check(3, ["l-6"])
    assert r.agreement is Verdict.UNKNOWN and r.cvc5_verdict is Verdict.UNKNOWN and r.z3.verdict is Verdict.HOLDS
    rc, out, _ = run("--n", "3", "--claim", "l-6", "--cross", "cvc5")
    assert rc == 1
    table, case, summary = out.splitlines()[1:]
    assert table.split()[1::2][:2] == ["HOLDS", "UNKNOWN"] and table.endswith("undecided")
    assert case == "undecided: l-6 l-6-n3.smt2: z3 HOLDS, cvc5 UNKNOWN (cvc5: timeout)"
    assert "1 queries undecided" in summary and "DISAGREE" not in out


def test_an_unknown_from_z3_is_reported_as_unknown():
    # Z3's time runs out before its first case: no query to re-decide
    (r,) = cross_check(4, ["l-8"], timeout=1e-9)
    assert r.z3.verdict is Verdict.UNKNOWN and r.cases == () and r.agreement is Verdict.UNKNOWN
    assert r.note == "Z3 decided no query"

    def unknown_z3(cid, n, **kw):  # Z3 gave up on its last case; a model whose witness failed is still sat
        r = run_claim(cid, n, **kw)
        return dataclasses.replace(r, verdict=Verdict.UNKNOWN, examples=())

    (r,) = cross_check(4, ["thm-main:I6:premise"], z3_run=unknown_z3)
    assert [c.z3 for c in r.cases] == [Verdict.HOLDS] * 3 + [Verdict.UNKNOWN]
    assert [c.agreement for c in r.cases] == [Verdict.HOLDS] * 3 + [Verdict.UNKNOWN]


# ---- the command line ---------------------------------------------------------------------------------

def test_cli_agreement_exits_0_even_with_refuted_claims(tmp_path):
    rc, out, err = run("--n", "4", "--claim", "r-02", "--claim", "l-5", "--cross", "cvc5", "--smt2", str(tmp_path))
    assert rc == 0 and err == ""
    head, r02, l5, summary = out.splitlines()
    assert head.split() == ["claim", "z3", "seconds", "cvc5", "seconds", "queries", "agreement"]
    assert r02.split()[:2] + r02.split()[3:4] + r02.split()[-2:] == ["r-02", "REFUTED", "REFUTED", "1", "agree"]
    assert l5.split()[1] == l5.split()[3] == "HOLDS"
    assert summary.startswith("2 claims, 3 queries: z3 ") and summary.endswith("cvc5 agrees with z3 on every query")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["l-5-n4-case000.smt2", "l-5-n4-case001.smt2",
                                                          "r-02-n4-case000.smt2"]


def test_cli_json():
    rc, out, _ = run("--n", "3", "--claim", "r-2", "--cross", "cvc5", "--json")
    assert rc == 0
    (d,) = json.loads(out)
    assert {k: d[k] for k in ("id", "n", "z3", "cvc5", "agreement")} == {
        "id": "r-2", "n": 3, "z3": "HOLDS", "cvc5": "HOLDS", "agreement": "agree"}
    assert [c["file"] for c in d["cases"]] == ["r-2-n3-case000.smt2", "r-2-n3-case001.smt2"]
    assert all(c["z3"] == c["cvc5"] == "HOLDS" and c["cvc5_seconds"] >= 0 for c in d["cases"])


def test_cli_other_solver_exits_2_with_one_line():
    for argv in (["--n", "3", "--cross", "z3"], ["--n", "3", "--cross", ""], ["--cross", "cvc5"],
                 ["--n", "3", "--cross", "cvc5", "--claim", "no-such-claim"]):
        rc, out, err = run(*argv)
        assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1, argv
    assert "no cross-check with 'z3' (known: cvc5)" in run("--n", "3", "--cross", "z3")[2]
