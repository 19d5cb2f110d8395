"""verify synthesize: candidate moves, the learned facts, verdicts pinned on small starts, certificates."""

from __future__ import annotations

import copy
import io
import json

import pytest
from hypothesis import given, settings, strategies as st

from model.algorithms.frame import circle_to_world, circle_view
from model.costs import d_star
from model.geometry import Ring
from model.verdicts import Solvability
from synthesis.cegar import Budget, ChoiceTable, Problem, synthesize
from synthesis.certificate import certificate, recheck
from synthesis.moves import candidates, mirror, view_key
from synthesis.plan import verified
from verify.cli import main


@st.composite
def rings(draw, n_max=5):
    n = draw(st.integers(2, n_max))
    m = n * draw(st.integers(2, 4))
    pos = draw(st.lists(st.integers(0, m - 1), min_size=n, max_size=n, unique=True))
    return Ring(m, tuple(sorted(pos)))


def _min_sum_alone(view, m, d, k) -> bool:
    """Brute force: the robot at 0 moving k ticks along d, alone, lowers D* by one at every tick and meets nobody."""
    others = set(view[1:])
    before = d_star(Ring(m, tuple(view)))
    for j in range(1, k + 1):
        y = (d * j) % m
        if y in others or d_star(Ring(m, tuple(sorted(others | {y})))) != before - j:
            return False
    return True


@settings(max_examples=60, deadline=None)
@given(rings())
def test_the_candidates_are_exactly_the_moves_that_can_be_min_sum(ring):
    m = ring.ticks
    key = view_key(circle_view(ring, 0, 1).offsets, m)
    got = set(candidates(key, m))
    assert None in got
    symmetric = key == mirror(key, m)
    for d in (1, -1):
        for k in range(1, m):
            move = ((d * k) % m, d)
            ok = _min_sum_alone(key, m, d, k)
            if symmetric and d == -1:
                # the adversary picks the frame: (t, -1) is the answer (m - t, +1) seen mirrored
                assert ok == (((m - move[0]) % m, 1) in got)
            else:
                assert ok == (move in got), (key, move)


@settings(max_examples=60, deadline=None)
@given(rings(), st.data())
def test_a_proposed_table_answers_both_frames_alike(ring, data):
    """A key's choice maps to one world move whichever orientation the adversary gives the robot's frame
    (unless the robot sees a mirror-symmetric view, where both directions are the adversary's)."""
    m, n = ring.ticks, ring.n
    i = data.draw(st.integers(0, n - 1))
    key = view_key(circle_view(ring, i, 1).offsets, m)
    choice = data.draw(st.sampled_from(candidates(key, m)))
    table = ChoiceTable(n, m, {key: choice}, lambda k: None)
    world = set()
    for o in (1, -1):
        d = table.decide(circle_view(ring, i, o))
        w = None if d is None else circle_to_world(d, ring, i, o)
        world.add(None if w is None else (w.target, w.direction))
    if key != mirror(key, m) or choice is None:
        assert len(world) == 1


def _one(start, m=16, **kw):
    return verified(synthesize(Problem(len(start), m, (tuple(start),), "test", **kw), Budget(seconds=120)))


@pytest.mark.parametrize("start, want", [
    ((0, 1, 5, 6), Solvability.SOLVABLE),  # I3, solved once robots may proceed (as --option unsolvable=proceed does)
    ((0, 2, 7, 11), Solvability.SOLVABLE),  # I3
    ((0, 3, 7, 12), Solvability.UNSOLVABLE),  # I3
    ((0, 3, 8, 11), Solvability.UNSOLVABLE),  # I6
    ((0, 2, 8, 10), Solvability.UNSOLVABLE),  # I6
])
def test_pinned_verdicts_at_16_ticks(start, want):
    assert _one(start).verdict == want


def test_a_certificate_rechecks_and_a_tampered_one_does_not():
    r = _one((0, 2, 8, 10))
    cert = json.loads(json.dumps(certificate(r)))
    assert recheck(cert).unsat
    # without its clauses nothing is shown
    fewer = dict(cert, clauses=cert["clauses"][:-1])
    assert not recheck(fewer).unsat
    # a clause whose run is edited no longer replays
    bad = copy.deepcopy(cert)
    tr = bad["clauses"][0]["trace"]
    tr["initial"] = [0, 2, 8, 11]
    assert "does not replay" in recheck(bad).problem or "not a run" in recheck(bad).problem
    # a trace whose table makes another choice than its clause says is caught
    other = copy.deepcopy(cert)
    c = next(c for c in other["clauses"] if c["trace"]["table"]["entries"])
    c["trace"]["table"]["entries"] = c["trace"]["table"]["entries"][1:]
    assert "table of its needs" in recheck(other).problem
    # a clause that claims less than its run needs is caught
    lying = copy.deepcopy(cert)
    c = next(c for c in lying["clauses"] if c["needs"])
    c["needs"] = c["needs"][1:]
    assert "needs" in recheck(lying).problem


def test_ssync_is_decided_too():
    assert _one((0, 1, 5, 6), scheduler="ssync").verdict == Solvability.SOLVABLE


def test_fsync_never_claims_unsolvable():
    r = _one((0, 2, 8, 10), scheduler="fsync")
    assert r.verdict in (Solvability.SOLVABLE, Solvability.UNKNOWN)


def test_a_budget_makes_it_unknown_and_says_which():
    r = synthesize(Problem(4, 16, ((0, 1, 2, 3),), "t"), Budget(iterations=1))
    assert r.verdict == Solvability.UNKNOWN and "1 iterations" in r.reason


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    return main(argv, out, err), out.getvalue(), err.getvalue()


def test_cli_solvable_table_is_reverified_by_explore(tmp_path):
    code, out, _ = _run(["synthesize", "--n", "4", "--starts", "0,1,5,6", "--no-finer", "--out", str(tmp_path),
                         "--json", "--quiet"])
    assert code == 0
    doc = json.loads(out)
    assert doc["starts"] == [{"start": [0, 1, 5, 6], "class": "I3", "verdict": "SOLVABLE", "finer": None,
                              "differs": False}]
    table = tmp_path / doc["results"][0]["table"]
    code, out, _ = _run(["explore", "--ticks", "16", "0,1,5,6", "--algorithm", f"table:{table}", "--json",
                         "--out", str(tmp_path / "traces")])
    got = json.loads(out)["properties"]
    # target_invariance is not asked of a synthesised table (synthesis.cegar): it fixes no polygon at the start
    assert all(got[p]["verdict"] == "HOLDS" for p in ("collision_free", "min_sum", "terminates", "reaches_optimum")), got


def test_cli_unsolvable_certificate_rechecks(tmp_path):
    code, out, _ = _run(["synthesize", "--n", "4", "--starts", "0,3,8,11", "--no-finer", "--out", str(tmp_path),
                         "--json", "--quiet"])
    assert code == 0
    cert = tmp_path / json.loads(out)["results"][0]["certificate"]
    code, out, _ = _run(["synthesize", "--recheck", str(cert)])
    assert code == 0 and out.startswith("UNSOLVABLE")
    # each clause's run replays as it is: its trace carries the smallest table that makes its choices
    for k, c in enumerate(json.loads(cert.read_text())["clauses"]):
        path = tmp_path / f"clause{k}.json"
        path.write_text(json.dumps(c["trace"]))
        code, out, err = _run(["replay", str(path)])
        assert code == 0, err


@pytest.mark.parametrize("argv, says", [
    (["synthesize"], "--n is required"),
    (["synthesize", "--n", "4", "--classes", "I9"], "unknown class"),
    (["synthesize", "--n", "4", "--starts", "0,1,2"], "places 3 robots"),
    (["synthesize", "--n", "4", "--classes", "I4"], "no start is in scope"),
    (["synthesize", "--recheck", "no-such-file.json"], "no-such-file.json"),
    (["check", "--n", "3", "--algorithm", "paper,repaired", "--solvability"], "without a list of algorithms"),
])
def test_cli_bad_input_is_one_line_and_exit_2(argv, says, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(argv)
    # progress lines may come first where the error needs the starts classified ("no start is in scope")
    errors = [ln for ln in err.strip().splitlines() if not ln.startswith("synthesize: ")]
    assert code == 2 and says in err and len(errors) == 1 and errors[0].startswith("verify ")


@pytest.fixture(scope="module")
def n4(tmp_path_factory):
    """``verify synthesize --n 4`` on 16 ticks, ASYNC (about a minute): its JSON and its directory."""
    out = tmp_path_factory.mktemp("synth4")
    code, text, _ = _run(["synthesize", "--n", "4", "--no-finer", "--out", str(out), "--json", "--quiet"])
    assert code == 0
    return json.loads(text), out


@pytest.mark.slow
def test_n4_verdicts_are_pinned(n4):
    """Every start of n = 4 on 16 ticks, ASYNC: the per-class counts of SOLVABLE and UNSOLVABLE starts."""
    counts: dict = {}
    for s in n4[0]["starts"]:
        counts.setdefault(s["class"], {}).setdefault(s["verdict"], 0)
        counts[s["class"]][s["verdict"]] += 1
    assert counts == {"I1''": {"SOLVABLE": 44}, "I2": {"SOLVABLE": 3}, "I3": {"SOLVABLE": 9, "UNSOLVABLE": 12},
                      "I5": {"SOLVABLE": 1}, "I6": {"UNSOLVABLE": 3}}
    solvable_i3 = sorted(s["start"] for s in n4[0]["starts"] if s["class"] == "I3" and s["verdict"] == "SOLVABLE")
    assert solvable_i3 == [[0, 1, 3, 4], [0, 1, 5, 6], [0, 1, 7, 8], [0, 2, 4, 6], [0, 2, 5, 13], [0, 2, 6, 8],
                           [0, 2, 6, 12], [0, 2, 7, 11], [0, 3, 7, 10]]


@pytest.mark.slow
def test_n4_every_found_table_is_reverified_by_check(n4, tmp_path):
    """Each table found at n = 4 solves its starts in `verify check --algorithm table:FILE`'s own sweep."""
    doc, out = n4
    tables = [r for r in doc["results"] if r["table"]]
    assert len(tables) >= 10
    for k, r in enumerate(tables):
        code, text, _ = _run(["check", "--n", "4", "--algorithm", f"table:{out / r['table']}", "--no-proofs",
                              "--quiet", "--out", str(tmp_path / f"r{k}"), "--json"])
        report = json.loads((tmp_path / f"r{k}" / "report.json").read_text())
        by_start = {tuple(s["positions"]): s["verdicts"] for s in report["starts"] if s["domain"] == "circle"}
        for start in r["starts"]:
            got = by_start[tuple(start)]
            assert all(got[p] == "HOLDS" for p in ("collision_free", "min_sum", "terminates", "reaches_optimum")), \
                (r["scope"], start, got)


@pytest.mark.slow
def test_n4_every_certificate_rechecks(n4):
    doc, out = n4
    certs = [r for r in doc["results"] if r["certificate"]]
    assert len(certs) >= 15
    for r in certs:
        assert recheck(json.loads((out / r["certificate"]).read_text())).unsat, r["scope"]
@pytest.mark.slow
def test_a_found_table_is_reverified_by_check_and_spin(tmp_path):
    """The I1'' table of n = 4 (the paper's algorithm fails there under ASYNC): `verify check --algorithm
    table:FILE` finds the I1'' claim (collision-free, optimal, terminating) to hold, and SPIN agrees with
    the explorer on a start of it."""
    code, out, _ = _run(["synthesize", "--n", "4", "--classes", "I1''", "--no-finer", "--out", str(tmp_path / "s"),
                         "--json", "--quiet"])
    assert code == 0
    row = json.loads(out)["results"][0]
    assert row["verdict"] == "SOLVABLE"
    table = f"table:{tmp_path / 's' / row['table']}"
    code, out, _ = _run(["check", "--n", "4", "--algorithm", table, "--no-proofs", "--quiet", "--json",
                         "--out", str(tmp_path / "r")])
    verdicts = {c["id"]: c["verdict"] for c in json.loads(out)["claims"]}
    assert verdicts["obs-02"] == "HOLDS"
    code, out, err = _run(["crosscheck", "--ticks", "16", "0,1,3,5", "--algorithm", table])
    assert code == 0, out + err


@pytest.mark.slow
def test_n4_ssync_verdicts_on_both_grids_are_pinned(tmp_path):
    """SSYNC at n = 4: the same verdicts as ASYNC on 16 ticks, and on 32 ticks every I3 start becomes solvable."""
    code, text, _ = _run(["synthesize", "--n", "4", "--scheduler", "ssync", "--out", str(tmp_path), "--json", "--quiet"])
    assert code == 0
    counts: dict = {}
    for s in json.loads(text)["starts"]:
        key = (s["class"], s["verdict"], s["finer"])
        counts[key] = counts.get(key, 0) + 1
    assert counts == {("I1''", "SOLVABLE", "SOLVABLE"): 44, ("I2", "SOLVABLE", "SOLVABLE"): 3,
                      ("I3", "SOLVABLE", "SOLVABLE"): 9, ("I3", "UNSOLVABLE", "SOLVABLE"): 12,
                      ("I5", "SOLVABLE", "SOLVABLE"): 1, ("I6", "UNSOLVABLE", "UNSOLVABLE"): 3}


def test_check_with_solvability_writes_its_rows_section_and_files(tmp_path):
    """`verify check --solvability` (n = 3: every start solvable, in about a second): the solvable:* rows, the
    report.md section, and the tables the ledger's evidence names."""
    code, out, _ = _run(["check", "--n", "3", "--solvability", "--no-proofs", "--quiet", "--json",
                         "--out", str(tmp_path)])
    verdicts = {c["id"]: c["verdict"] for c in json.loads(out)["claims"]}
    assert {k: v for k, v in verdicts.items() if k.startswith("solvable:")} == {
        "solvable:I1'": "HOLDS", "solvable:I1''": "HOLDS", "solvable:I2": "HOLDS", "solvable:I3": "HOLDS",
        "solvable:I4": "HOLDS", "solvable:I5": "HOLDS", "solvable:I6": "HOLDS"}
    md = (tmp_path / "report.md").read_text()
    assert "## Solvability by any algorithm" in md and "tables/m12-class-I2.json" in md
    doc = json.loads((tmp_path / "synthesis" / "synthesis.json").read_text())
    assert all((tmp_path / "synthesis" / r["table"]).is_file() for r in doc["results"])


@pytest.mark.parametrize("n, starts", [("12", "725,782,644 starts"), ("30", "about 7.1e25 starts"),
                                       ("9", "1,308,742 starts")])
def test_cli_refuses_too_many_starts_up_front_as_check_does(n, starts, tmp_path, monkeypatch):
    """Issue 28, item 13: the estimate of ``verify check`` (more than MAX_STARTS starts), before any start is listed."""
    import verify.cmd_synthesize as cmd

    def never(*a, **k):
        raise AssertionError("the starts were enumerated before the guard")

    monkeypatch.setattr(cmd, "starts_for", never)
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(["synthesize", "--n", n])
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert f"is too big to synthesize: {starts}" in err and "more than 1,000,000 starts" in err and "--force" in err
    _, _, check_err = _run(["check", "--n", n, "--no-proofs"])
    assert "more than 1,000,000 starts" in check_err  # the same limit


def test_cli_given_starts_are_counted_not_the_grid(tmp_path):
    """n = 12 is refused for its 725 million starts, not for one start given by --starts."""
    import argparse

    from verify.cmd_synthesize import estimate, refuse_if_too_big

    args = argparse.Namespace(no_finer=True, timeout=1.0)
    refuse_if_too_big(estimate(12, 48, 1), 12, 48, args)  # no InputError
    with pytest.raises(Exception, match="725,782,644 starts"):
        refuse_if_too_big(estimate(12, 48, None), 12, 48, args)


def test_cli_progress_lines_say_what_is_decided(tmp_path):
    code, _, err = _run(["synthesize", "--n", "3", "--no-finer", "--timeout", "30", "--out", str(tmp_path)])
    lines = err.splitlines()
    assert code == 0 and lines and all(ln.startswith("synthesize: ") for ln in lines), err
    assert "n = 3 on 12 ticks: 12 start(s) to enumerate" in lines[0]
    assert any("classified 12/12 starts" in ln for ln in lines)
    assert any("jointly" in ln for ln in lines)
    code, _, err = _run(["synthesize", "--n", "3", "--no-finer", "--timeout", "30", "--out", str(tmp_path), "--quiet"])
    assert code == 0 and err == ""


def test_the_classification_line_comes_every_few_seconds():
    from verify.cmd_synthesize import CLASSIFIED_EVERY, Notes

    now = [0.0]
    err = io.StringIO()
    notes = Notes(err, clock=lambda: now[0])
    for k in range(1, 101):
        now[0] = k * CLASSIFIED_EVERY / 10
        notes.classified(k, 100)
    lines = err.getvalue().splitlines()
    assert [ln.split(": ", 2)[2] for ln in lines] == [f"classified {k}/100 starts" for k in range(10, 101, 10)]
