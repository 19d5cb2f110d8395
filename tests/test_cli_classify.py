"""``verify classify``: exit codes, JSON, error lines, summaries; checked against tests/brute.py."""

from __future__ import annotations

import io
import json
import random
import sys
from fractions import Fraction
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import brute  # noqa: E402  (tests/brute.py)

from model.geometry import Ring  # noqa: E402
from verify.cli import main  # noqa: E402

KEYS = {"ticks", "n", "positions", "class", "unique_optimum", "d_star", "extremal",
        "anchored_optimal_polygons", "lines_of_symmetry", "rotation_order", "uniform", "invariant_optimal_polygons",
        "has_invariant_optimal_polygon"}


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), out=out, err=err)
    return code, out.getvalue(), err.getvalue()


def classify_json(*argv):
    code, out, err = run("classify", *argv, "--json")
    assert code == 0, err
    assert err == ""
    return json.loads(out)


def as_fraction(v):
    """JSON writes a whole number as an int and any other rational as "p/q" in lowest terms, never a float."""
    assert not isinstance(v, float), v
    if isinstance(v, str):
        f = Fraction(v)
        assert f.denominator > 1 and v == f"{f.numerator}/{f.denominator}", v
        return f
    return Fraction(v)


def polys(ps):
    return [tuple(as_fraction(v) for v in p) for p in ps]


def test_json_keys_and_example():
    d = classify_json("--ticks", "16", "0,1,3,5")
    assert KEYS <= set(d)
    assert d["ticks"] == 16 and d["n"] == 4 and d["positions"] == [0, 1, 3, 5]
    assert d["class"] == "I1" and d["subclass"] == "I1''" and d["unique_optimum"] is False
    assert d["d_star"] == 9 and d["extremal"] == [1, 3]
    assert d["anchored_optimal_polygons"] == [[1, 5, 9, 13], [3, 7, 11, 15]]
    assert d["lines_of_symmetry"] == 0 and d["rotation_order"] == 1 and d["uniform"] is False
    assert d["has_invariant_optimal_polygon"] is True and "solvable" not in d


def test_json_half_ticks_and_fraction_input():
    d = classify_json("--ticks", "12", "0", "1", "5", "6")  # several position arguments
    assert d["positions"] == [0, 1, 5, 6] and d["class"] == "I3"
    assert d["invariant_optimal_polygons"] == [["3/2", "9/2", "15/2", "21/2"]]
    d = classify_json("0,1/4,13/25")
    assert d["ticks"] == 300 and d["positions"] == [0, 75, 156]
    d = classify_json("0,1/4,1/2,3/4")
    assert d["ticks"] == 4 and d["class"] == "I5" and d["uniform"] is True and d["d_star"] == 0
    assert d["lines_of_symmetry"] == 4 and d["rotation_order"] == 4


def check_against_brute(d, r: Ring):
    b = brute.report(r)
    assert d["ticks"] == r.ticks and d["n"] == r.n and d["positions"] == list(r.positions)
    assert d["class"] == b.cls and d["subclass"] == b.subclass
    assert d["unique_optimum"] == (len(b.extremal) == 1)
    assert d["d_star"] == b.d_star == brute.global_optimum(r)
    assert d["extremal"] == list(b.extremal)
    assert polys(d["anchored_optimal_polygons"]) == polys(b.optimal_polygons)
    assert d["lines_of_symmetry"] == len(b.reflections)
    assert d["rotation_order"] == b.rotation_order
    assert d["uniform"] == b.uniform
    assert d["has_invariant_optimal_polygon"] == b.has_invariant_optimal_polygon
    assert d["robots_on_lines"] == [[x for x in r.positions if brute.on_axis(x, c, r.ticks)] for c in b.reflections]
    inv = polys(d["invariant_optimal_polygons"])
    if b.reflections:
        assert inv == polys(b.invariant_optimal_polygons)
    else:
        assert set(inv) <= set(polys(b.invariant_optimal_polygons)) and bool(inv) == b.has_invariant_optimal_polygon


def random_configs(count, seed=2024):
    rnd = random.Random(seed)
    out = []
    while len(out) < count:
        n = rnd.randint(2, 6)
        m = n * rnd.randint(1, 30 // n)
        pos = rnd.sample(range(m), n)
        if rnd.random() < 0.4:  # make symmetric ones common: mirror a half
            c = rnd.randrange(m)
            s = set(pos[: (n + 1) // 2])
            s |= {(c - x) % m for x in s}
            if len(s) != n:
                continue
            pos = sorted(s)
        out.append(Ring(m, tuple(pos)))
    return out


CONFIGS = random_configs(50)


def test_sample_covers_symmetric_classes():
    classes = {brute.class_of(r) for r in CONFIGS}
    assert {"I1", "I2", "I3"} <= classes


@pytest.mark.parametrize("r", CONFIGS, ids=lambda r: f"{r.ticks}:{','.join(map(str, r.positions))}")
def test_json_agrees_with_brute(r):
    d = classify_json("--ticks", str(r.ticks), ",".join(map(str, r.positions)))
    check_against_brute(d, r)


def test_fraction_input_agrees_with_tick_input():
    r = Ring(20, (0, 3, 5, 12, 13))
    as_fr = ",".join(str(Fraction(x, 20)) for x in r.positions)
    d1 = classify_json(as_fr)
    d2 = classify_json("--ticks", "20", "0,3,5,12,13")
    assert d1 == d2
    check_against_brute(d1, r)


@pytest.mark.parametrize("argv, fragment", [
    (["classify", "--ticks", "12", "1,1,3"], "duplicate position(s) 1: robots start at distinct points"),
    (["classify", "1/2,1/2"], "duplicate position(s) 1/2"),
    (["classify", "--ticks", "10", "0,1,2"], "n = 3 does not divide the tick count 10"),
    (["classify", "--ticks", "12", "0,12,3"], "position 12 is outside the ring [0, 12)"),
    (["classify", "--ticks", "12", "0,-3,6"], "position -3 is outside the ring [0, 12)"),
    (["classify", "0,1,1/2"], "position 1 is not a fraction of a turn in [0, 1)"),
    (["classify", "1/3"], "need at least 2 robots, got 1"),
    (["classify", "--ticks", "12", "5"], "need at least 2 robots, got 1"),
    (["classify", "abc"], "'abc' is not a number"),
    (["classify", "0,1/0"], "'1/0' divides by zero"),
    (["classify", "0,,1/2"], "empty position in the list"),
    (["classify", "--ticks", "abc", "1,2"], "'abc' is not a whole number"),
    (["classify", "--ticks", "0", "0,1"], "must be at least 1, got 0"),
    (["classify", "--ticks", "12", "0,3/2"], "position 3/2 is not a whole tick"),
    (["classify", "--segment", "--ticks", "10", "0,1,5"], "the segment length 10 is not a multiple of 2n = 6"),
    (["classify", "--segment", "0,3/2"], "position 3/2 is not a fraction of the segment in [0, 1]"),
    (["classify"], "the following arguments are required: positions"),
    (["classify", "--bogus", "0,1/2"], "unrecognized arguments: --bogus"),
    (["nosuchcommand"], "invalid choice"),
])
def test_bad_input_is_one_line_exit_2(argv, fragment):
    code, out, err = run(*argv)
    assert code == 2
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert fragment in lines[0]
    assert lines[0].startswith("verify")
    assert "Traceback" not in err and "File \"" not in err


def test_segment_json():
    code, out, err = run("classify", "--segment", "--ticks", "12", "0,1,5", "--json")
    assert code == 0 and err == ""
    d = json.loads(out)
    assert d["domain"] == "segment" and d["ticks"] == 12 and d["positions"] == [0, 1, 5]
    assert d["targets"] == [2, 6, 10]  # Result r-1: (2i-1) m / (2n)
    assert d["assignment"] == [[0, 2], [1, 6], [5, 10]]
    assert d["cost"] == 12 == d["brute_force_cost"] and d["done"] is False
    d = json.loads(run("classify", "--segment", "0,1/3,1", "--json")[1])
    assert d["ticks"] == 6 and d["positions"] == [0, 2, 6] and d["targets"] == [1, 3, 5] and d["cost"] == 3


def test_segment_summary():
    code, out, err = run("classify", "--segment", "--ticks", "12", "0,1,5")
    assert code == 0 and err == ""
    assert out.splitlines() == [
        "segment [0, 12], n = 3, robots at [0, 1, 5]",
        "targets (Result r-1): [2, 6, 10]",
        "optimal cost: 12",
    ]


def test_readable_summary():
    code, out, err = run("classify", "--ticks", "16", "0,1,3,5")
    assert code == 0 and err == ""
    assert out.splitlines() == [
        "circle of 16 ticks, n = 4, robots at [0, 1, 3, 5]",
        "class I1'': 0 line(s) of symmetry, rotation order 1",
        "D* = 9, extremal robots at [1, 3] (multiple optimal assignment)",
        "anchored optimal polygons (through an extremal robot): [[1, 5, 9, 13], [3, 7, 11, 15]]",
        "optimal polygons invariant under the symmetry group (any rotation): [[1, 5, 9, 13], [3, 7, 11, 15]]",
        "invariant optimal polygon (the paper's premise, not solvability): yes",
        "solvability: not decided here; verify synthesize --n 4 --ticks 16 --starts 0,1,3,5 decides it on 16 and 32 ticks",
    ]
    code, out, err = run("classify", "--ticks", "12", "0,3,6,9")
    assert code == 0
    assert "class I5: 4 line(s) of symmetry, rotation order 4, already uniform" in out
    assert "(multiple optimal assignment)" in out
    code, out, err = run("classify", "--ticks", "12", "0,1,5,6")
    assert "optimal polygons invariant under the symmetry group (any rotation): [[3/2, 9/2, 15/2, 21/2]]" in out
    code, out, err = run("classify", "--ticks", "12", "0,1,3")
    assert "class I1': " in out and "(unique optimal assignment)" in out


def test_help_and_version_exit_0():
    assert run("--version")[0] == 0
    assert run("classify", "--help")[0] == 0
