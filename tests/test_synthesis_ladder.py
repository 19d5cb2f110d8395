"""verify synthesize --ladder: the lattice of rungs, the sorting rule, refined clauses, pinned ladders."""

from __future__ import annotations

import io
import json
from fractions import Fraction

import pytest

from model.verdicts import Solvability
from scheduler_explorer.codecs.trace import replay
from synthesis.cegar import Budget, Problem, synthesize
from synthesis.certificate import certificate, recheck
from synthesis.ladder import Group, chains, decide_ladder, needed_factor, sort_start, sorting_chain
from synthesis.plan import Scope
from synthesis.transfer import refined
from verify.cli import main

S, U, Q = Solvability.SOLVABLE, Solvability.UNSOLVABLE, Solvability.UNKNOWN


def test_rungs_form_a_lattice_of_divisibility():
    assert chains(1) == ((1,),)
    assert chains(3) == ((1, 2), (1, 3))
    assert chains(4) == ((1, 2, 4), (1, 3))  # 48 ticks does not refine 32
    assert chains(6) == ((1, 2, 4), (1, 2, 6), (1, 3, 6), (1, 5))


def test_the_sorting_chain_holds_the_invariant_optimal_polygons():
    assert needed_factor(()) == 1
    assert needed_factor(((Fraction(1, 2), Fraction(9, 2), 8, 12),)) == 2
    assert sorting_chain(3, 1) == (1, 2)  # the longest chain, then the one of smaller factors
    assert sorting_chain(3, 2) == (1, 2)
    assert sorting_chain(4, 3) == (1, 3)
    assert sorting_chain(1, 2) == (1,)  # no chain holds the half ticks: the longest one


@pytest.mark.parametrize("verdicts, chain, group, since", [
    ((U, S, U), (1, 2), Group.SOLVABLE, 2),  # 0,1,6,11: 48 does not refine 32, and lacks its half ticks
    ((U, U, U), (1, 2), Group.UNSOLVABLE, None),
    ((S, S, S), (1, 2), Group.SOLVABLE, 1),
    ((S, U, S), (1, 2), Group.ARTEFACT, None),  # SOLVABLE only because the coarse adversary is weaker
    ((U, U, S), (1, 2), Group.ARTEFACT, None),  # off the chain it says nothing
    ((U, S, Q), (1, 2), Group.SOLVABLE, 2),  # the unknown rung is off the chain and one rung is SOLVABLE
    ((U, U, Q), (1, 2), Group.UNDECIDED, None),  # every rung UNSOLVABLE, or an artefact: not guessed
    ((U, Q, U), (1, 2), Group.UNDECIDED, None),
    ((Q, S, U), (1, 2), Group.SOLVABLE, 2),
    ((S, U, U, S), (1, 2, 4), Group.SOLVABLE, 4),
    ((S, Q, U, S), (1, 2, 4), Group.SOLVABLE, 4),  # from 4 on, whatever 32 would say
])
def test_the_sorting_rule(verdicts, chain, group, since):
    got = sort_start({k: v for k, v in enumerate(verdicts, 1)}, chain)
    assert (got.group, got.since) == (group, since)


def test_a_coarse_run_refined_is_a_run_of_the_finer_grid():
    """Every clause learned on 16 ticks, refined onto 32 and 48, replays there, needs the scaled choices, and
    a certificate made of refined clauses re-checks."""
    r = synthesize(Problem(4, 16, ((0, 3, 8, 11),), "t"), Budget(seconds=120))
    assert r.verdict == U
    for q in (2, 3):
        fine = refined(r.learned, q, 4, check=True)
        assert len(fine) == len(r.learned)
        for c, f in zip(r.learned, fine):
            replay(f.trace)
            assert f.literals == tuple((tuple(q * x for x in k), None if ch is None else (q * ch[0], ch[1]))
                                       for k, ch in c.literals)
            assert f.start == tuple(q * x for x in c.start)
    # a fine problem given the refined clauses still decides (and proves) its verdict from its own certificate
    start = (0, 6, 16, 22)
    r2 = synthesize(Problem(4, 32, (start,), "t"), Budget(seconds=120), prior=refined(r.learned, 2, 4))
    assert r2.verdict == U and recheck(json.loads(json.dumps(certificate(r2)))).unsat


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    return main(argv, out, err), out.getvalue(), err.getvalue()


def test_cli_ladder_reports_every_rung_with_its_evidence(tmp_path):
    code, out, err = _run(["synthesize", "--n", "4", "--starts", "0,3,8,11", "--ladder", "2", "--out", str(tmp_path),
                           "--json", "--quiet"])
    assert code == 0, err
    doc = json.loads(out)
    assert [r["ticks"] for r in doc["rungs"]] == [16, 32] and doc["chains"] == [[16, 32]]
    (s,) = doc["starts"]
    assert [r["verdict"] for r in s["rungs"]] == ["UNSOLVABLE", "UNSOLVABLE"]
    assert s["group"] == "stable UNSOLVABLE" and s["chain"] == [16, 32]
    for r in s["rungs"]:
        code, text, _ = _run(["synthesize", "--recheck", str(tmp_path / r["evidence"])])
        assert code == 0 and text.startswith("UNSOLVABLE")
    code, text, _ = _run(["synthesize", "--n", "4", "--starts", "0,3,8,11", "--ladder", "2", "--out",
                          str(tmp_path / "t"), "--quiet"])
    assert "16 -> 32" in text and "stable UNSOLVABLE" in text


def test_cli_ladder_refuses_no_finer(tmp_path):
    code, out, err = _run(["synthesize", "--n", "4", "--ladder", "2", "--no-finer", "--out", str(tmp_path)])
    assert code == 2 and "--no-finer" in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
@pytest.mark.parametrize("start, K, want, group", [
    # the invariant optimal polygon of 0,1,4,5 lies on half ticks
    ((0, 1, 4, 5), 2, (U, S), Group.SOLVABLE),
    # 48 ticks does not refine 32: 0,3,18,33 on 48 lacks the half ticks of 16
    ((0, 1, 6, 11), 3, (U, S, U), Group.SOLVABLE),
    # I6: unsolvable on every rung (0,4,16,20 on 32; 0,6,24,30 on 48)
    ((0, 2, 8, 10), 3, (U, U, U), Group.UNSOLVABLE),
])
def test_pinned_ladders(start, K, want, group):
    d = decide_ladder(Scope(4, 16, (start,)), K, Budget(seconds=300))
    (s,) = d.starts
    assert (s.verdicts, s.group) == (want, group)


def test_sharing_between_rungs_changes_no_verdict():
    """``share``: the refined clauses and the coarse table tried first (speed only)."""
    for share in (False, True):
        d = decide_ladder(Scope(4, 16, ((0, 3, 8, 11), (0, 2, 5, 13))), 2, Budget(seconds=120), share=share)
        assert [s.verdicts for s in d.starts] == [(U, U), (S, S)]
        assert (d.rungs[1].shared > 0) == share


@pytest.mark.parametrize("start", [
    (0, 2, 4, 8),
    pytest.param((0, 2, 4, 6), marks=pytest.mark.slow),  # about 12 s, most of it the repaired algorithm's plans
])
def test_the_repaired_default_decides_the_slow_starts_of_4_at_32_at_once(start):
    """With the paper's decisions as defaults both ran out of 400 s; the repaired algorithm's are the first
    proposal, and the explorer verifies it (cegar.DEFAULT_ALGORITHMS)."""
    from synthesis.plan import verified

    r = verified(synthesize(Problem(4, 32, (start,), "t"), Budget(iterations=1)))
    assert r.verdict == S and r.iterations == 1


def test_check_with_solvability_and_a_ladder_decides_the_rows_on_every_rung(tmp_path):
    """`verify check --solvability --ladder 2` at n = 3 (every start stable SOLVABLE on 12 and 24 ticks)."""
    code, out, _ = _run(["check", "--n", "3", "--solvability", "--ladder", "2", "--no-proofs", "--quiet", "--json",
                         "--out", str(tmp_path)])
    claims = {c["id"]: c for c in json.loads(out)["claims"]}
    assert all(claims[f"solvable:{c}"]["verdict"] == "HOLDS" for c in ("I1'", "I2", "I3", "I4", "I5", "I6"))
    doc = json.loads((tmp_path / "synthesis" / "synthesis.json").read_text())
    assert doc["ladder"] == 2 and {s["group"] for s in doc["starts"]} == {"stable SOLVABLE"}
    assert "12 -> 24" in (tmp_path / "report.md").read_text()
