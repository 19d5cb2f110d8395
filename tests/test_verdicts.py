"""The one verdict vocabulary: its renderings are the words the pinned files hold, and it reads them back."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import pytest

from model.verdicts import Verdict, combine
from proofs.registry import BY_ID, LEDGER_IDS, Z3_IDS
from verify.cmd_check import load_expect

ROOT = Path(__file__).resolve().parents[1]


def test_each_output_renders_the_words_it_always_has():
    # the in-memory value, the one output word (every command, JSON, HTML, ledger, --expect), the "decided by" symbol
    assert [(v.value, v.word, v.symbol) for v in Verdict] == [
        ("holds", "HOLDS", "ok"), ("violated", "REFUTED", "FAIL"), ("unknown", "UNKNOWN", "?")]
    assert not hasattr(Verdict.HOLDS, "proof_word")


def test_members_stand_in_for_the_explorers_strings():
    # what lets scheduler_explorer replace its string constants by these members without a file changing
    assert Verdict.REFUTED == "violated" and Verdict("holds") is Verdict.HOLDS
    assert json.dumps({"p": Verdict.REFUTED}, indent=1) == '{\n "p": "violated"\n}'
    assert f"{Verdict.UNKNOWN}" == "unknown"
    assert pickle.loads(pickle.dumps(Verdict.HOLDS)) is Verdict.HOLDS


def test_each_verdict_has_one_name():
    """No alias of a member (the explorer's VIOLATED was one of REFUTED): one name per verdict, in every layer."""
    import scheduler_explorer.loops.explorer as explorer
    import scheduler_explorer.loops.results as results

    assert list(Verdict.__members__) == [v.name for v in Verdict] == ["HOLDS", "REFUTED", "UNKNOWN"]
    assert not [m.__name__ for m in (explorer, results) for name in ("HOLDS", "VIOLATED", "UNKNOWN") if hasattr(m, name)]


@pytest.mark.parametrize("word", ["PROVED", "holds", "violated", "refuted", "", None, 1])
def test_only_ledger_words_are_read(word):
    with pytest.raises(ValueError):
        Verdict.from_word(word)


def test_combine():
    H, R, U = Verdict.HOLDS, Verdict.REFUTED, Verdict.UNKNOWN
    assert [combine(v) for v in ([H, H], [H, U], [U, R], [])] == [H, U, R, U]


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_every_pinned_expectation_file_names_each_ledger_claim_once(n):
    path = ROOT / "verify" / "expectations" / f"n{n}.json"
    got = load_expect(str(path))
    assert tuple(got) == LEDGER_IDS
    assert {v.word for v in got.values()} <= {"HOLDS", "REFUTED"}
    assert json.loads(path.read_text())["claims"] == {k: v.word for k, v in got.items()}


def test_registry_readings_only_z3_decides():
    # Other readings are decided by verify prove alone; they are no ledger rows, so no expectation pins them.
    assert sorted(set(Z3_IDS) - set(LEDGER_IDS)) == ["lem:n-robots:pending", "lem:rot-invariance:pending",
                                                    "obs-two-on-los:weak"]
    assert BY_ID["r-02:exists"].z3_query == "r-2:value"
