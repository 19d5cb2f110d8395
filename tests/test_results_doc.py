"""docs/results.md is what bench/results_doc.py renders from the committed inputs in bench/results/.

An input edited without re-rendering, or the page edited by hand, fails here; so does a recorded ledger
or solvability table whose verdicts are no longer the ones CI pins in verify/expectations/ (the run that
produced it is then out of date: record it again).
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import re
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "bench"
EXPECT = ROOT / "verify" / "expectations"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, BENCH / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


rd = _load("results_doc")


def test_committed_page_is_rendered_from_committed_inputs():
    assert rd.DOC.read_bytes() == rd.render().encode("utf-8"), (
        "docs/results.md differs from what its inputs give: run python bench/results_doc.py")


def test_header_names_every_input_with_its_digest():
    named = rd.header_inputs(rd.DOC.read_text(encoding="utf-8"))
    files = sorted(rd.INPUTS.glob("*.json"))
    assert files, "no inputs in bench/results/"
    assert named == {f"bench/results/{p.name}": hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


def test_every_input_is_a_valid_record_written_as_dumps_writes_it():
    for p in rd.inputs():
        doc = rd.validate(json.loads(p.read_text(encoding="utf-8")), p.name)
        assert p.read_text(encoding="utf-8") == rd.dumps(doc), f"{p.name}: rewrite it with results_doc.write_json"
        assert doc["source"] and doc["date"][:4].isdigit()


def test_an_edited_input_or_page_is_caught(tmp_path):
    folder = tmp_path / "bench" / "results"
    shutil.copytree(rd.INPUTS, folder)
    committed = rd.DOC.read_text(encoding="utf-8")
    assert rd.render(rd.inputs(folder)) == committed
    p = folder / "bench-z3.json"
    p.write_text(p.read_text(encoding="utf-8").replace("63.0", "62.0"), encoding="utf-8")
    edited = rd.render(rd.inputs(folder))
    assert edited != committed and rd.header_inputs(edited) != rd.header_inputs(committed)
    (folder / "new.json").write_text(rd.dumps(json.loads(p.read_text(encoding="utf-8"))), encoding="utf-8")
    assert "bench/results/new.json" in rd.header_inputs(rd.render(rd.inputs(folder)))


@pytest.mark.parametrize("doc, message", [
    ({"format": "x"}, "missing"),
    ({**dict.fromkeys(rd.FIELDS, "x"), "format": rd.FORMAT, "body": []}, "body"),
    ({**dict.fromkeys(rd.FIELDS, "x"), "format": rd.FORMAT, "body": [{"table": {"columns": ["a"], "rows": [["1", "2"]]}}]},
     "cells"),
    ({**dict.fromkeys(rd.FIELDS, "x"), "format": rd.FORMAT, "body": [{"table": {"columns": ["a"], "rows": [["x | y"]]}}]},
     "\\|"),
    ({**dict.fromkeys(rd.FIELDS, "x"), "format": rd.FORMAT, "body": [{"note": "x"}]}, "block"),
])
def test_bad_records_are_refused(doc, message):
    with pytest.raises(rd.InputError, match=re.escape(message)):
        rd.validate(doc)


def test_check_flag(tmp_path):
    out = tmp_path / "results.md"
    assert rd.main(["--check", "--out", str(out)]) == 1
    assert rd.main(["--out", str(out)]) == 0 and rd.main(["--check", "--out", str(out)]) == 0


def _ledger_verdicts(doc: dict) -> dict:
    text = next(b["pre"] for b in doc["body"] if "pre" in b)
    rows, inside = {}, False
    for line in text.splitlines():
        if line.startswith("claim ") and "verdict" in line:
            inside = True
            continue
        if inside:
            if not line.strip():
                break
            claim, verdict = line.split()[:2]
            rows[claim] = verdict
    return rows


@pytest.mark.parametrize("n", [4, 5])
def test_recorded_ledgers_have_the_pinned_verdicts(n):
    doc = json.loads((rd.INPUTS / f"ledger-n{n}.json").read_text(encoding="utf-8"))
    pinned = json.loads((EXPECT / f"n{n}.json").read_text(encoding="utf-8"))["claims"]
    assert _ledger_verdicts(doc) == pinned, f"re-record bench/results/ledger-n{n}.json (docstring of results_doc.py)"


def _counts(cell: str) -> dict:
    return {v: int(k) for k, v in re.findall(r"(\d+) (SOLVABLE|UNSOLVABLE|UNKNOWN)", cell)}


def test_recorded_solvability_has_the_pinned_verdicts():
    """The rows solvable:IX that verify check --n 4 --solvability pins, derived from the recorded counts:
    HOLDS when every start of the class gets the paper's verdict on both grids (SOLVABLE, or UNSOLVABLE for
    I3 and I6), REFUTED when one gets the other, else UNKNOWN (docs/synthesis.md, "In the ledger")."""
    doc = json.loads((rd.INPUTS / "solvability-n4.json").read_text(encoding="utf-8"))
    table = next(b["table"] for b in doc["body"] if "table" in b)
    cols = table["columns"]
    pinned = json.loads((EXPECT / "solvability-n4.json").read_text(encoding="utf-8"))["claims"]
    seen = set()
    for row in table["rows"]:
        cls, starts = row[0], int(row[1])
        grids = [_counts(row[cols.index(c)]) for c in cols if c.startswith("on ")]
        assert len(grids) == 2 and all(sum(g.values()) == starts for g in grids), row
        want, other = ("UNSOLVABLE", "SOLVABLE") if cls in ("I3", "I6") else ("SOLVABLE", "UNSOLVABLE")
        verdict = ("REFUTED" if any(g.get(other) for g in grids) else
                   "HOLDS" if all(g.get(want) == starts for g in grids) else "UNKNOWN")
        assert pinned[f"solvable:{cls}"] == verdict, row
        seen.add(f"solvable:{cls}")
    # classes with no start at n = 4 hold vacuously
    assert all(v == "HOLDS" for k, v in pinned.items() if k.startswith("solvable:") and k not in seen)


def test_bench_py_writes_a_record_the_page_renders(tmp_path, capsys):
    bench = _load("bench")
    out = tmp_path / "bench.json"
    argv = ["--only", "3:12", "--jobs", "1", "--no-naive", "--no-shared", "--spin", "0", "--json", str(out),
            "--machine", "a test"]
    assert bench.main(argv) == 0
    printed = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| 3 @ 12 ")]
    doc = rd.validate(json.loads(out.read_text(encoding="utf-8")))
    assert out.read_text(encoding="utf-8") == rd.dumps(doc)
    assert doc["command"].startswith("python bench/bench.py --only 3:12") and doc["machine"].startswith("a test; ")
    assert doc["source"] == "measured by the command above"
    table = next(b["table"] for b in doc["body"] if "table" in b)
    assert table["columns"] == list(bench.COLUMNS)
    assert ["| " + " | ".join(r) + " |" for r in table["rows"]] == printed
    assert table["rows"][0][:4] == ["3 @ 12", "12", "138", "334"]  # the sweep of 3 robots on 12 ticks
    page = rd.render([out])
    assert printed[0] in page and rd.header_inputs(page) == {"bench/results/bench.json": hashlib.sha256(
        out.read_bytes()).hexdigest()}
