"""SVG figures: well-formed, one element per robot / move / vertex, deterministic, golden.

Set MINSUM_UPDATE_GOLDEN=1 to rewrite tests/golden/circle_basic.svg instead of
comparing against it (then look at the new picture before committing it).
"""

from __future__ import annotations

import copy
import os
import re
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import pytest

from model.errors import InputError
from verify.figures import circle_svg, contact_sheet, segment_svg, trace_frames

SVG = "{http://www.w3.org/2000/svg}"
GOLDEN = Path(__file__).parent / "golden" / "circle_basic.svg"


def parse(svg: str) -> ET.Element:
    root = ET.fromstring(svg)
    assert root.tag == SVG + "svg"
    return root


def with_class(root: ET.Element, cls: str, tag: str | None = None) -> list[ET.Element]:
    return [e for e in root.iter()
            if cls in e.get("class", "").split() and (tag is None or e.tag == SVG + tag)]


def texts(root: ET.Element, cls: str | None = None) -> list[str]:
    return [e.text or "" for e in root.iter(SVG + "text")
            if cls is None or cls in e.get("class", "").split()]


def basic_circle() -> str:
    return circle_svg(20, [0, 3, 4, 9, 15], targets=[None, 8, None, 12, 16],
                      directions=[None, 1, None, None, -1], polygon=[Fraction(1, 2) + 4 * k for k in range(5)],
                      highlight=(1,), title="step 3: r1 moves to 3", subtitle="D* = 7")


def small_trace(domain: str = "circle") -> dict:
    return {
        "format": "minsum-verify/trace@1", "domain": domain, "ticks": 12, "n": 3, "scheduler": "async",
        "algorithm": "paper", "options": {}, "property": "min_sum", "initial": [0, 1, 5],
        "steps": [
            {"action": "look", "robot": 1, "target": 4, "direction": -1},
            {"action": "move", "robot": 1, "to": 2},
            {"action": "look", "robot": 2, "target": 8, "direction": 1},
            {"action": "move", "robot": 2, "to": 7.5},
            {"action": "stop", "robot": 1},
        ],
        "states": [
            [{"pos": 0, "target": None}, {"pos": 1, "target": None}, {"pos": 5, "target": None}],
            [{"pos": 0, "target": None}, {"pos": 1, "target": 4}, {"pos": 5, "target": None}],
            [{"pos": 0, "target": None}, {"pos": 2, "target": 4}, {"pos": 5, "target": None}],
            [{"pos": 0, "target": None}, {"pos": 2, "target": 4}, {"pos": 5, "target": 8}],
            [{"pos": 0, "target": None}, {"pos": 2, "target": 4}, {"pos": 7.5, "target": 8}],
            [{"pos": 0, "target": None}, {"pos": 2, "target": None}, {"pos": 7.5, "target": 8}],
        ],
        "loop_start": None,
        "violation": {"text": "total distance 9 exceeds D* = 5"},
        "polygon": [0, 4, 8],
        "d_star": [5, 5, 5, 5, 5, 5],
    }


# --- circle ------------------------------------------------------------------


def test_circle_parses_and_has_one_dot_per_robot():
    root = parse(basic_circle())
    dots = with_class(root, "robot", "circle")
    assert len(dots) == 5
    assert sorted(int(d.get("data-robot")) for d in dots) == [0, 1, 2, 3, 4]
    assert [d.get("data-robot") for d in with_class(root, "highlight", "circle")] == ["1"]
    assert sorted(texts(root, "robot-label")) == ["r0", "r1", "r2", "r3", "r4"]


def test_circle_targets_give_arrows_and_crosses():
    root = parse(basic_circle())
    assert sorted(a.get("data-robot") for a in with_class(root, "arrow")) == ["1", "3", "4"]
    assert sorted(t.get("data-pos") for t in with_class(root, "target")) == ["12", "16", "8"]


def test_circle_polygon_vertices():
    root = parse(basic_circle())
    assert len(with_class(root, "polygon", "polygon")) == 1
    vertices = with_class(root, "polygon-vertex")
    assert len(vertices) == 5
    assert sorted(Fraction(v.get("data-pos")) for v in vertices) == [Fraction(1, 2) + 4 * k for k in range(5)]


def test_several_polygons():
    root = parse(circle_svg(12, [0, 5], polygon=[[0, 6], [3, 9]]))
    assert len(with_class(root, "polygon", "polygon")) == 2
    assert len(with_class(root, "polygon-vertex")) == 4


def test_circle_deterministic():
    assert basic_circle() == basic_circle()
    a = trace_frames(small_trace())
    assert a == trace_frames(small_trace())
    assert contact_sheet(a) == contact_sheet(list(a))


def test_coordinates_have_at_most_two_decimals():
    svg = basic_circle()
    for num in re.findall(r"-?\d+\.\d+", svg):
        assert len(num.split(".")[1]) <= 2, num


def test_fractions_floats_and_strings_accepted():
    a = circle_svg(20, [Fraction(15, 2), 0, Fraction(1, 3)], targets=[Fraction(10), "7/3", None],
                   polygon=[Fraction(15, 2), 17.5])
    root = parse(a)
    assert sorted(d.get("data-pos") for d in with_class(root, "robot", "circle")) == ["0", "1/3", "7.5"]
    assert len(with_class(root, "arrow")) == 2
    assert circle_svg(20, [7.5, 0]) == circle_svg(20, [Fraction(15, 2), 0]) == circle_svg(20, ["15/2", 0])


def test_direction_picks_the_arc():
    # from 1 to 4 on 12 ticks: clockwise is the short arc, counter-clockwise the long one
    def arc_flags(svg):
        root = parse(svg)
        (arrow,) = with_class(root, "arrow")
        arcs = [p.get("d") for p in arrow.iter(SVG + "path") if " A " in p.get("d", "")]
        (d,) = arcs
        large, sweep = re.search(r" A \S+ \S+ 0 (\d) (\d) ", d).groups()
        return large, sweep

    assert arc_flags(circle_svg(12, [1], targets=[4])) == ("0", "1")
    assert arc_flags(circle_svg(12, [1], targets=[4], directions=[1])) == ("0", "1")
    assert arc_flags(circle_svg(12, [1], targets=[4], directions=[-1])) == ("1", "0")
    assert arc_flags(circle_svg(12, [4], targets=[1])) == ("0", "0")


def test_stay_target_is_a_ring_not_an_arrow():
    root = parse(circle_svg(12, [0, 4], targets=[0, None]))
    assert with_class(root, "arrow") == []
    assert len(with_class(root, "target", "circle")) == 1


def test_colocated_robots_share_a_label_but_keep_their_dots():
    root = parse(circle_svg(12, [3, 3, 7]))
    assert len(with_class(root, "robot", "circle")) == 3
    assert sorted(texts(root, "robot-label")) == ["r0,r1", "r2"]


def test_labels_and_text_are_escaped():
    svg = circle_svg(12, [0, 6], labels=["a<b", "c&d"], title='x < y & "z"')
    root = parse(svg)
    assert "a<b" in texts(root, "robot-label")
    assert texts(root, "title") == ['x < y & "z"']


def test_many_ticks_thin_the_marks():
    root = parse(circle_svg(1000, [0, 500]))
    (ticks,) = with_class(root, "tick")
    assert ticks.get("d").count("M") <= 72
    assert len(texts(root, "tick-label")) <= 12


@pytest.mark.parametrize("kwargs", [
    dict(directions=[2, None]),
    dict(targets=[1]),
    dict(highlight=(5,)),
    dict(labels=["a"]),
])
def test_bad_input_raises(kwargs):
    with pytest.raises(InputError):
        circle_svg(12, [0, 6], **kwargs)


def test_bad_tick_count_and_position():
    with pytest.raises(InputError):
        circle_svg(0, [0])
    with pytest.raises(InputError):
        circle_svg(12, ["x"])


# --- segment -----------------------------------------------------------------


def test_segment():
    svg = segment_svg(20, [0, 1, 9, 14, 20], targets=[2, None, 6, 14, 18], highlight=(2,),
                      title="step 2", subtitle="D* = 9")
    root = parse(svg)
    assert len(with_class(root, "robot", "circle")) == 5
    assert sorted(a.get("data-robot") for a in with_class(root, "arrow")) == ["0", "2", "4"]
    assert len(with_class(root, "target")) == 4  # three crosses and one ring (r3 stays)
    assert svg == segment_svg(20, [0, 1, 9, 14, 20], targets=[2, None, 6, 14, 18], highlight=(2,),
                              title="step 2", subtitle="D* = 9")


def test_segment_fractions_and_bounds():
    root = parse(segment_svg(Fraction(25, 2), [0, Fraction(7, 3), 12.5], targets=[1, None, "3"]))
    assert sorted(d.get("data-pos") for d in with_class(root, "robot", "circle")) == ["0", "12.5", "7/3"]
    assert "12.5" in texts(root, "tick-label")
    with pytest.raises(InputError):
        segment_svg(10, [11])


# --- traces ------------------------------------------------------------------


def test_trace_frames_one_per_state():
    trace = small_trace()
    frames = trace_frames(trace)
    assert len(frames) == len(trace["states"])
    for k, f in enumerate(frames):
        root = parse(f)
        assert len(with_class(root, "robot", "circle")) == 3
        assert len(with_class(root, "polygon-vertex")) == 3
        assert "D* = 5" in texts(root, "subtitle")[0]
        expected_arrows = sum(s["target"] is not None for s in trace["states"][k])
        assert len(with_class(root, "arrow")) == expected_arrows


def test_trace_frame_titles_highlight_and_violation():
    frames = [parse(f) for f in trace_frames(small_trace())]
    assert texts(frames[0], "title") == ["initial state"]
    assert with_class(frames[0], "highlight") == []
    assert texts(frames[2], "title") == ["step 2: r1 moves to 2"]
    assert [d.get("data-robot") for d in with_class(frames[2], "highlight", "circle")] == ["1"]
    assert texts(frames[4], "title") == ["step 4: r2 moves to 7.5"]
    assert not any("violation" in t for f in frames[:-1] for t in texts(f, "note"))
    assert "total distance 9 exceeds" in " ".join(texts(frames[-1], "note"))


def test_long_step_titles_fit_their_frame():
    # issue 16, item 11: "step 3: r2 looks, targets 7.5 (counter-clockwise)" was cut off at 15 px in 360 px
    from verify.svg import text_width

    tr = small_trace()
    tr["steps"][2] = {"action": "look", "robot": 2, "target": "17/3", "direction": -1}
    tr["loop_start"] = 2
    tr["d_star"] = ["31/3"] * 6
    frames = [parse(f) for f in trace_frames(tr)]
    assert texts(frames[3], "title") == ["step 3: r2 looks, targets 17/3 (counter-clockwise)"]
    for root in frames:
        width = float(root.get("width"))
        header = [e for e in root.iter(SVG + "text") if e.get("class") in ("title", "subtitle", "note")]
        legend = [e for g in with_class(root, "legend") for e in g.iter(SVG + "text")]
        assert header and legend
        for e in header + legend:
            w = text_width(e.text or "", float(e.get("font-size")), e.get("font-weight") == "bold")
            x = float(e.get("x"))
            left = {"middle": x - w / 2, "end": x - w}.get(e.get("text-anchor"), x)
            assert 0 <= left and left + w <= width, (e.get("class"), e.text, left, w, width)


def test_trace_frames_follow_the_look_direction():
    # r1 looked with direction -1: from 2 to 4 the long way round
    root = parse(trace_frames(small_trace())[2])
    (arrow,) = [a for a in with_class(root, "arrow") if a.get("data-robot") == "1"]
    (d,) = [p.get("d") for p in arrow.iter(SVG + "path") if " A " in p.get("d", "")]
    assert re.search(r" A \S+ \S+ 0 1 0 ", d), d
    # without a look direction the shorter way is taken
    trace = small_trace()
    trace["steps"][0]["direction"] = None
    root = parse(trace_frames(trace)[2])
    (arrow,) = [a for a in with_class(root, "arrow") if a.get("data-robot") == "1"]
    (d,) = [p.get("d") for p in arrow.iter(SVG + "path") if " A " in p.get("d", "")]
    assert re.search(r" A \S+ \S+ 0 0 1 ", d), d


def test_trace_loop_and_segment_domain():
    trace = small_trace("segment")
    del trace["polygon"], trace["d_star"]
    trace["loop_start"] = 2
    frames = trace_frames(trace)
    assert len(frames) == 6
    roots = [parse(f) for f in frames]
    assert all(r.get("class") == "segment-figure" for r in roots)
    assert "loop starts here" in texts(roots[2], "subtitle")[0]
    assert "loops back to state 2" in " ".join(texts(roots[-1], "note"))


def test_trace_with_string_fractions():
    trace = small_trace()
    trace["states"][4][2]["pos"] = "22/3"
    root = parse(trace_frames(trace)[4])
    assert "22/3" in [d.get("data-pos") for d in with_class(root, "robot", "circle")]


def test_trace_input_is_not_modified():
    trace = small_trace()
    before = copy.deepcopy(trace)
    trace_frames(trace)
    assert trace == before


# --- contact sheet -----------------------------------------------------------


def test_contact_sheet_tiles_all_frames():
    frames = trace_frames(small_trace())
    sheet = contact_sheet(frames, columns=4)
    root = parse(sheet)
    cells = with_class(root, "frame", "g")
    assert len(cells) == 6
    assert len(with_class(root, "robot", "circle")) == 6 * 3
    # 4 columns, 2 rows: the sheet is as wide as 4 frames and as high as 2
    w = float(parse(frames[0]).get("width"))
    h = max(float(parse(f).get("height")) for f in frames)
    assert 4 * w < float(root.get("width")) < 4 * w + 100
    assert 2 * h < float(root.get("height")) < 2 * h + 100
    assert contact_sheet(frames, columns=4) == sheet


def test_contact_sheet_columns_and_empty():
    frames = trace_frames(small_trace())
    one_col = parse(contact_sheet(frames, columns=1))
    assert float(one_col.get("height")) > 6 * float(parse(frames[0]).get("height"))
    parse(contact_sheet([]))
    with pytest.raises(InputError):
        contact_sheet(frames, columns=0)


# --- golden ------------------------------------------------------------------


def test_golden_circle_basic():
    svg = basic_circle()
    if os.environ.get("MINSUM_UPDATE_GOLDEN") == "1":
        GOLDEN.parent.mkdir(parents=True, exist_ok=True)
        GOLDEN.write_text(svg, encoding="utf-8", newline="\n")
        return
    assert GOLDEN.exists(), f"{GOLDEN} is missing: run with MINSUM_UPDATE_GOLDEN=1 to create it"
    expected = GOLDEN.read_text(encoding="utf-8")
    assert svg == expected, ("circle_basic.svg changed; if the change is intended, rerun with "
                             "MINSUM_UPDATE_GOLDEN=1 and look at the new picture")
