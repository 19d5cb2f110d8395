"""``verify prove`` on the command line: output, JSON, exit codes, SMT-LIB2 files."""

from __future__ import annotations

import io
import json

from verify.cli import main


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main(["prove", *argv], out, err)
    return rc, out.getvalue(), err.getvalue()


def test_proved_claims_exit_0():
    rc, out, err = run("--n", "3", "--claim", "l-5", "--claim", "r-1")
    assert rc == 0 and err == ""
    lines = out.splitlines()
    assert [ln.split()[:2] for ln in lines] == [["l-5", "HOLDS"], ["r-1", "HOLDS"]]


def test_refuted_claim_prints_witness_and_exits_1():
    rc, out, _ = run("--n", "4", "--claim", "thm-main:I3:premise")
    assert rc == 1
    assert out.startswith("thm-main:I3:premise  REFUTED") and "ticks=" in out and "fractions=" in out


def test_json_keys_and_witness():
    rc, out, _ = run("--n", "4", "--claim", "l-8", "--claim", "l-3", "--json")
    assert rc == 1
    data = json.loads(out)
    assert [d["id"] for d in data] == ["l-8", "l-3"]
    for d in data:
        assert {"id", "n", "verdict", "seconds", "witness", "reason"} <= set(d)
    bad, good = data
    assert good["verdict"] == "HOLDS" and good["witness"] is None
    w = bad["witness"]
    assert bad["verdict"] == "REFUTED" and {"ticks", "positions", "moves"} <= set(w)
    assert w["moves"]["movers"] and all(0 <= p < w["ticks"] for p in w["positions"])


def test_bad_input_exits_2_with_one_line():
    for argv in (["--n", "1"], ["--n", "3", "--claim", "no-such-claim"], ["--n", "x"], []):
        rc, out, err = run(*argv)
        assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1, argv


def test_smt2_files(tmp_path):
    rc, _, _ = run("--n", "3", "--claim", "l-6", "--claim", "r-2:value", "--smt2", str(tmp_path))
    assert rc == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert "l-6-n3.smt2" in names and any(n.startswith("r-2_value-n3-case") for n in names)
    assert "(check-sat)" in (tmp_path / "l-6-n3.smt2").read_text()


def test_list():
    rc, out, _ = run("--list")
    assert rc == 0 and "thm-main:I3:premise:" in out and "scope:" in out
