"""SVG pictures of robot configurations and of counterexample traces.

Every function here is pure: it takes numbers and returns SVG text, touching no
file and printing nothing.  Output is deterministic: coordinates go through
``_c`` (rounded to 2 decimals, trailing zeros dropped), attributes are written
in the order the code lists them, and nothing depends on set or dict order.

Conventions (the same as ``model.geometry``):

* A circle has ``ticks`` ticks; tick 0 is drawn at the top and ticks increase
  clockwise.  Direction ``+1`` is clockwise (increasing ticks), ``-1``
  counter-clockwise.
* A segment is ``[0, length]`` drawn left to right.
* Positions may be ``int``, ``float``, ``fractions.Fraction`` or strings such
  as ``"7/3"`` (the form ``verify.jsonout.exact`` gives every non-integer rational).

Elements carry a ``class`` attribute so tests and stylesheets can find them:
``robot`` (one ``<circle>`` per robot, ``robot highlight`` for highlighted
ones), ``robot-label``, ``arrow`` (one ``<g>`` per committed move of nonzero
length), ``target`` (one cross per committed destination), ``polygon`` and
``polygon-vertex`` (one cross per polygon vertex), ``line-of-symmetry``, ``tick``, ``tick-label``,
``title``, ``subtitle``, ``note``, ``legend``, ``frame`` (contact sheets).

Public API: ``circle_svg``, ``segment_svg``, ``trace_frames``,
``contact_sheet``.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from typing import Iterable, Sequence
from xml.sax.saxutils import escape

from model.errors import InputError

__all__ = ["circle_svg", "segment_svg", "trace_frames", "contact_sheet"]

# --- style -----------------------------------------------------------------

FONT = "DejaVu Sans, Helvetica, Arial, sans-serif"
COLOR_TEXT = "#222222"
COLOR_MUTED = "#666666"
COLOR_TRACK = "#9a9a9a"
COLOR_ROBOT = "#1f5fa8"
COLOR_HIGHLIGHT = "#d62728"
COLOR_TARGET = "#e07b00"
COLOR_POLYGON = "#2a9d3f"
COLOR_NOTE = "#b00020"
COLOR_AXIS = "#7b3fa0"

TITLE_SIZE = 15
SUBTITLE_SIZE = 12
NOTE_SIZE = 11
LABEL_SIZE = 12
TICK_LABEL_SIZE = 10
LEGEND_SIZE = 11

DOT_R = 6
DOT_R_HIGHLIGHT = 7.5
CROSS = 5
ARROW_LAYERS = 3
ARROW_GAP = 8
HEAD_LEN = 9
HEAD_HALF = 4.5

MAX_TICK_MARKS = 72
MAX_TICK_LABELS_CIRCLE = 12
MAX_TICK_LABELS_SEGMENT = 12

# --- low-level helpers -----------------------------------------------------


def _c(x) -> str:
    """A coordinate or length, rounded to 2 decimals, as short fixed text."""
    s = f"{round(float(x), 2):.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _attr(value) -> str:
    return escape(str(value), {'"': "&quot;"})


def _el(tag: str, attrs: Sequence[tuple[str, object]], text: str | None = None) -> str:
    """One element; ``attrs`` is written in the given order, ``text`` is escaped."""
    a = "".join(f' {k}="{_attr(v)}"' for k, v in attrs if v is not None)
    if text is None:
        return f"<{tag}{a}/>"
    return f"<{tag}{a}>{escape(text)}</{tag}>"


def _num(x, what: str = "position") -> Fraction:
    """An exact number from an int, float, Fraction or "a/b" string."""
    if isinstance(x, bool):
        raise InputError(f"{what} {x!r} is not a number")
    if isinstance(x, (int, Fraction)):
        return Fraction(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise InputError(f"{what} {x!r} is not a finite number")
        return Fraction(repr(x))
    if isinstance(x, str):
        try:
            return Fraction(x.strip())
        except (ValueError, ZeroDivisionError):
            raise InputError(f"{what} {x!r} is not a number") from None
    raise InputError(f"{what} {x!r} is not a number")


def _fmt(x: Fraction) -> str:
    """A position for people: 5, 7.5, 7.25 or 7/3."""
    if x.denominator == 1:
        return str(x.numerator)
    d = x.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    if d == 1 and x.denominator <= 1000:
        digits = len(str(x.denominator))  # enough decimals for 2^a 5^b <= 1000
        s = f"{float(x):.{digits}f}".rstrip("0").rstrip(".")
        return s
    return f"{x.numerator}/{x.denominator}"


def _nice_step(count, limit: int) -> int:
    """Smallest step in 1, 2, 5, 10, 20, 50, ... with count / step <= limit."""
    step = 1
    while True:
        for k in (1, 2, 5):
            if count / (step * k) <= limit:
                return step * k
        step *= 10


def _robot_labels(n: int, labels) -> list[str]:
    if labels is None:
        return [f"r{i}" for i in range(n)]
    labels = [str(s) for s in labels]
    if len(labels) != n:
        raise InputError(f"got {len(labels)} labels for {n} robots")
    return labels


def _per_robot(values, n: int, what: str) -> list:
    if values is None:
        return [None] * n
    values = list(values)
    if len(values) != n:
        raise InputError(f"got {len(values)} {what} for {n} robots")
    return values


def _highlight_set(highlight: Iterable[int], n: int) -> frozenset:
    hs = frozenset(int(i) for i in highlight)
    for i in hs:
        if not 0 <= i < n:
            raise InputError(f"highlighted robot {i} does not exist (n = {n})")
    return hs


# Advance widths in em of DejaVu Sans, the first font of FONT and wider than the others, read from its
# bold and book TrueType files; a character not listed counts as 1 em, more than any listed.  A title
# is sized by them, so that no renderer cuts it off at the edge of the figure.
_EM_BOLD = {"'": 0.31, "ijl": 0.34, " ": 0.35, "/\\|": 0.36, "IJ": 0.37, ",.\u00b7": 0.38, ":;": 0.4, "-": 0.41,
            "f": 0.43, "!()[]": 0.46, "t": 0.48, "r": 0.49, "_`": 0.5, '"*': 0.52, "z?": 0.58, "cs": 0.59, "L": 0.64,
            "vxy": 0.65, "k": 0.67, "aeEFT": 0.68, "o": 0.69, "0123456789$": 0.7, "hnu{}": 0.71, "bdgpqSYZ": 0.72,
            "CP": 0.73, "B": 0.76, "ARVX": 0.77, "K": 0.78, "U": 0.81, "G": 0.82, "D": 0.83, "HN#+<=>^~": 0.84,
            "OQ": 0.85, "&": 0.87, "w": 0.92, "M": 0.99, "%@": 1.0, "m": 1.04, "W": 1.1}
_EM_BOOK = {"ijl'": 0.28, "IJ": 0.29, ",. \u00b7": 0.32, "/:;\\|": 0.34, "f": 0.35, "-": 0.36, "t()[]": 0.39, "!": 0.4,
            "r": 0.41, '"': 0.46, "*_`": 0.5, "s": 0.52, "z?": 0.53, "c": 0.55, "L": 0.56, "F": 0.57, "k": 0.58,
            "vxy": 0.59, "P": 0.6, "aeoTY": 0.61, "hnuE": 0.63, "0123456789bdgpqS${}": 0.64, "K": 0.66, "AV": 0.68,
            "BRXZ": 0.69, "C": 0.7, "U": 0.73, "HN": 0.75, "D": 0.77, "G&": 0.78, "OQ": 0.79, "w": 0.82,
            "#+<=>^~": 0.84, "M": 0.86, "%": 0.95, "m": 0.97, "W": 0.99, "@": 1.0}
EM = {True: {c: w for chars, w in _EM_BOLD.items() for c in chars},
      False: {c: w for chars, w in _EM_BOOK.items() for c in chars}}
MIN_TEXT_SIZE = 9
SIDE_MARGIN = 8


def text_width(text: str, size: float, bold: bool) -> float:
    """The width of ``text`` in DejaVu Sans (see EM), in px at font size ``size``."""
    em = EM[bold]
    return size * sum(em.get(ch, 1.0) for ch in text)


def _fit(text: str, size: float, bold: bool, width: float) -> tuple[float, list[str]]:
    """(font size, lines) that keep ``text`` inside ``width``: smaller type first, so that frames of one
    trace keep their layout, and more lines only when even MIN_TEXT_SIZE is too wide."""
    room = width - 2 * SIDE_MARGIN
    while size > MIN_TEXT_SIZE and text_width(text, size, bold) > room:
        size = max(MIN_TEXT_SIZE, size - 0.5)
    if text_width(text, size, bold) <= room:
        return size, [text]
    return size, _wrap_width(text, size, bold, room)


def _wrap_width(text: str, size: float, bold: bool, room: float) -> list[str]:
    """``text`` in lines no wider than ``room`` px (a longer word keeps a line of its own)."""
    lines: list[str] = []
    for para in str(text).splitlines() or [""]:
        start = len(lines)
        for word in para.split():
            if len(lines) > start and text_width(f"{lines[-1]} {word}", size, bold) <= room:
                lines[-1] += f" {word}"
            else:
                lines.append(word)
        if len(lines) == start:
            lines.append("")
    return lines


def _header(title: str, subtitle: str, width: float) -> tuple[list[str], float]:
    """Title and subtitle lines; returns the elements and the header height."""
    out: list[str] = []
    if not (title or subtitle):
        return out, 8.0
    # both lines are reserved when either is given, so frames of one trace line up
    t_size, t_lines = _fit(title, TITLE_SIZE, True, width)
    s_size, s_lines = _fit(subtitle, SUBTITLE_SIZE, False, width)
    y = 8.0
    for k, line in enumerate(t_lines if title else [""]):
        y += (TITLE_SIZE if k == 0 else t_size) + 2
        if title:
            out.append(_el("text", [("class", "title"), ("x", _c(width / 2)), ("y", _c(y)),
                                    ("text-anchor", "middle"), ("font-size", _c(t_size)),
                                    ("font-weight", "bold"), ("fill", COLOR_TEXT)], line))
    y += 3
    for k, line in enumerate(s_lines if subtitle else [""]):
        y += (SUBTITLE_SIZE if k == 0 else s_size) + 2
        if subtitle:
            out.append(_el("text", [("class", "subtitle"), ("x", _c(width / 2)), ("y", _c(y)),
                                    ("text-anchor", "middle"), ("font-size", _c(s_size)),
                                    ("fill", COLOR_MUTED)], line))
    return out, y + 6


def _note(note: str, width: float, top: float) -> tuple[list[str], float]:
    """The note (e.g. a violation) in red, wrapped, from ``top``; returns elements and bottom."""
    out: list[str] = []
    if not note:
        return out, top
    y = top
    for line in _wrap_width(note, NOTE_SIZE, True, width - 20):
        y += NOTE_SIZE + 4
        out.append(_el("text", [("class", "note"), ("x", _c(width / 2)), ("y", _c(y)),
                                ("text-anchor", "middle"), ("font-size", NOTE_SIZE),
                                ("font-weight", "bold"), ("fill", COLOR_NOTE)], line))
    return out, y + 4


def _label_box(x: float, y_base: float, text: str, anchor: str) -> tuple[float, float, float, float]:
    """Estimated bounding box (x0, y0, x1, y1) of a bold robot label."""
    w = len(text) * LABEL_SIZE * 0.68
    x0 = x if anchor == "start" else x - w if anchor == "end" else x - w / 2
    return (x0, y_base - LABEL_SIZE * 0.8, x0 + w, y_base + LABEL_SIZE * 0.2)


def _boxes_overlap(a, b, pad: float = 2.0) -> bool:
    return a[0] < b[2] + pad and b[0] < a[2] + pad and a[1] < b[3] + pad and b[1] < a[3] + pad


def _place(candidates, text: str, placed: list) -> tuple[float, float, str]:
    """The first candidate (x, y_base, anchor) whose label box hits no placed box."""
    first = None
    for x, y, anchor in candidates:
        box = _label_box(x, y, text, anchor)
        if first is None:
            first = (x, y, anchor, box)
        if not any(_boxes_overlap(box, b) for b in placed):
            placed.append(box)
            return x, y, anchor
    x, y, anchor, box = first
    placed.append(box)
    return x, y, anchor


def _robot_label(x: float, y_base: float, anchor: str, text: str, hi: bool) -> str:
    return _el("text", [("class", "robot-label"), ("x", _c(x)), ("y", _c(y_base)), ("text-anchor", anchor),
                        ("font-size", LABEL_SIZE), ("font-weight", "bold"),
                        ("fill", COLOR_HIGHLIGHT if hi else COLOR_ROBOT)], text)


def _stay_ring(x: float, y: float, i: int, p) -> str:
    """A committed destination equal to the robot's own position."""
    return _el("circle", [("class", "target"), ("data-robot", i), ("data-pos", _fmt(p)), ("cx", _c(x)),
                          ("cy", _c(y)), ("r", _c(DOT_R + 4)), ("fill", "none"), ("stroke", COLOR_TARGET),
                          ("stroke-width", 2)])


def _open_svg(width: float, height: float, kind: str) -> list[str]:
    return [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="{kind}" width="{_c(width)}" '
        f'height="{_c(height)}" viewBox="0 0 {_c(width)} {_c(height)}" '
        f'font-family="{_attr(FONT)}">',
        _el("rect", [("class", "background"), ("x", 0), ("y", 0), ("width", _c(width)),
                     ("height", _c(height)), ("fill", "#ffffff")]),
    ]


def _cross(x: float, y: float, cls: str | None, color: str, diagonal: bool, size: float = CROSS,
           extra: Sequence[tuple[str, object]] = ()) -> str:
    if diagonal:
        d = (f"M {_c(x - size)} {_c(y - size)} L {_c(x + size)} {_c(y + size)} "
             f"M {_c(x - size)} {_c(y + size)} L {_c(x + size)} {_c(y - size)}")
    else:
        d = (f"M {_c(x - size)} {_c(y)} L {_c(x + size)} {_c(y)} "
             f"M {_c(x)} {_c(y - size)} L {_c(x)} {_c(y + size)}")
    return _el("path", [("class", cls), *extra, ("d", d), ("stroke", color),
                        ("stroke-width", 2.2), ("stroke-linecap", "round"), ("fill", "none")])


def _head(tip_x: float, tip_y: float, ux: float, uy: float, color: str) -> str:
    """A filled arrowhead with its tip at (tip_x, tip_y) pointing along unit (ux, uy)."""
    bx, by = tip_x - ux * HEAD_LEN, tip_y - uy * HEAD_LEN
    px, py = -uy * HEAD_HALF, ux * HEAD_HALF
    pts = f"{_c(tip_x)},{_c(tip_y)} {_c(bx + px)},{_c(by + py)} {_c(bx - px)},{_c(by - py)}"
    return _el("polygon", [("points", pts), ("fill", color)])


def _layers(intervals: list[tuple[float, float] | None], overlaps) -> list[int]:
    """Greedy layer per interval so that overlapping ones get different layers."""
    placed: list[tuple[int, tuple[float, float]]] = []
    out: list[int] = []
    for iv in intervals:
        if iv is None:
            out.append(0)
            continue
        used = {layer for layer, other in placed if overlaps(iv, other)}
        layer = 0
        while layer in used and layer < ARROW_LAYERS - 1:
            layer += 1
        placed.append((layer, iv))
        out.append(layer)
    return out


def _polygons(polygon, m: int) -> list[list[Fraction]]:
    """``None``, one vertex list, or a list of vertex lists -> sorted vertex lists."""
    if polygon is None:
        return []
    polygon = list(polygon)
    if not polygon:
        return []
    nested = [isinstance(v, (list, tuple)) for v in polygon]
    if all(nested):
        return [sorted(_num(v, "polygon vertex") % m for v in p) for p in polygon if len(p)]
    if any(nested):
        raise InputError("a polygon is a list of vertex positions, or a list of such lists")
    return [sorted(_num(v, "polygon vertex") % m for v in polygon)]


def _group_by_position(pos: list[Fraction]) -> list[tuple[Fraction, list[int]]]:
    groups: dict[Fraction, list[int]] = {}
    for i, p in enumerate(pos):
        groups.setdefault(p, []).append(i)
    return sorted(groups.items())


class _Legend:
    """A legend laid out in rows of (symbol, text) items."""

    def __init__(self, width: float, top: float):
        self.width, self.top = width, top
        self.rows: list[list[tuple[str, str]]] = [[]]

    def item(self, symbol: str, text: str):
        if self.rows[-1] and self._row_width(self.rows[-1] + [(symbol, text)]) > self.width - 12:
            self.newline()  # a row wider than the figure would be cut off at its edge
        self.rows[-1].append((symbol, text))

    def _row_width(self, row) -> float:
        widths = [(self.SYMBOL_W[sym] + 6 if sym else 0) + text_width(txt, LEGEND_SIZE, False) for sym, txt in row]
        return sum(widths) + 16 * (len(row) - 1)

    def newline(self):
        if self.rows[-1]:
            self.rows.append([])

    def height(self) -> float:
        rows = [r for r in self.rows if r]
        return 10 + 18 * len(rows)

    def render(self) -> list[str]:
        out = ['<g class="legend">']
        y = self.top + 14
        for row in self.rows:
            if not row:
                continue
            if len(row) == 1 and not row[0][0]:
                out.append(_el("text", [("x", _c(self.width / 2)), ("y", _c(y)), ("text-anchor", "middle"),
                                        ("font-size", LEGEND_SIZE), ("fill", COLOR_MUTED)], row[0][1]))
                y += 18
                continue
            widths = [(self.SYMBOL_W[sym] + 6 if sym else 0) + text_width(txt, LEGEND_SIZE, False) for sym, txt in row]
            x = max(6.0, (self.width - self._row_width(row)) / 2)
            for (sym, txt), w in zip(row, widths):
                tx = x
                if sym:
                    out.append(self._symbol(sym, x, y - 4))
                    tx = x + self.SYMBOL_W[sym] + 6
                out.append(_el("text", [("x", _c(tx)), ("y", _c(y)), ("font-size", LEGEND_SIZE),
                                        ("fill", COLOR_MUTED)], txt))
                x += w + 16
            y += 18
        out.append("</g>")
        return out

    SYMBOL_W = {"robot": 10, "highlight": 11, "target": 26, "polygon": 22, "axis": 22}

    @staticmethod
    def _symbol(sym: str, x: float, y: float) -> str:
        """The legend symbol ``sym`` with its left edge at x, centred on y."""
        if sym == "robot":
            return _el("circle", [("cx", _c(x + 5)), ("cy", _c(y)), ("r", 5), ("fill", COLOR_ROBOT)])
        if sym == "highlight":
            return _el("circle", [("cx", _c(x + 5.5)), ("cy", _c(y)), ("r", 5.5), ("fill", COLOR_HIGHLIGHT)])
        if sym == "target":
            line = _el("path", [("d", f"M {_c(x)} {_c(y)} L {_c(x + 10)} {_c(y)}"), ("stroke", COLOR_TARGET),
                                ("stroke-width", 2.2), ("fill", "none")])
            return f"<g>{line}{_head(x + 16, y, 1, 0, COLOR_TARGET)}{_cross(x + 22, y, None, COLOR_TARGET, True, 3.5)}</g>"
        if sym == "polygon":
            line = _el("path", [("d", f"M {_c(x)} {_c(y)} L {_c(x + 22)} {_c(y)}"), ("stroke", COLOR_POLYGON),
                                ("stroke-width", 1.6), ("stroke-dasharray", "5 3"), ("fill", "none")])
            return f"<g>{line}{_cross(x + 11, y, None, COLOR_POLYGON, False, 4)}</g>"
        if sym == "axis":
            return _el("path", [("d", f"M {_c(x)} {_c(y)} L {_c(x + 22)} {_c(y)}"), ("stroke", COLOR_AXIS),
                                ("stroke-width", 1.6), ("stroke-dasharray", "2 4"), ("stroke-linecap", "round"),
                                ("fill", "none")])
        raise AssertionError(sym)


# --- circle ----------------------------------------------------------------


def circle_svg(ticks, positions, *, targets=None, directions=None, polygon=None, highlight=(),
               labels=None, title: str = "", subtitle: str = "", size: int = 360,
               note: str = "", lines=(), target_label: str = "committed move") -> str:
    """A circle of ``ticks`` ticks with robots, committed moves and a polygon.

    ``positions[i]`` is robot i's position (ticks, possibly fractional).
    ``targets[i]`` (optional; ``None`` = no committed destination) is drawn as an
    arc along the circle ending in an arrowhead, with a cross on the circle at
    the destination, in direction ``directions[i]`` (+1 clockwise, -1
    counter-clockwise; ``None`` or no ``directions`` = the shorter way,
    clockwise on a tie).  A destination equal to the robot's own position is
    an orange ring around the robot.  ``polygon`` is a list of vertex positions
    (or a list of such lists, for several polygons) drawn as a dashed polygon
    with a "+" at each vertex.  Robots whose index is
    in ``highlight`` are drawn red.  ``labels`` replaces the default names r0,
    r1, ...; robots at the same point share a label such as "r0,r3".
    ``title`` and ``subtitle`` are text lines at the top, ``note`` (red,
    wrapped: e.g. a violation) goes under the circle.  ``size`` is the width
    in px; the height grows with the header, note and legend.  ``lines``
    are lines of symmetry, each given by the ``c`` of its reflection
    ``x -> c - x`` (``model.symmetry.reflections``): the axis through the
    points c/2 and c/2 + ticks/2, drawn dotted across the circle.
    ``target_label`` names the arrows in the legend.
    """
    if isinstance(ticks, bool) or not isinstance(ticks, int) or ticks < 1:
        raise InputError(f"the tick count must be a positive integer, got {ticks!r}")
    m = ticks
    pos = [_num(p) % m for p in positions]
    n = len(pos)
    tgt = [None if t is None else _num(t, "target") % m for t in _per_robot(targets, n, "targets")]
    dirs = _per_robot(directions, n, "directions")
    for d in dirs:
        if d not in (None, 1, -1):
            raise InputError(f"a direction is +1 (clockwise) or -1 (counter-clockwise), got {d!r}")
    names = _robot_labels(n, labels)
    hs = _highlight_set(highlight, n)
    polys = _polygons(polygon, m)
    axes = sorted({_num(c, "line of symmetry") % m for c in lines})

    width = float(size)
    header, header_h = _header(title, subtitle, width)
    R = width / 2 - 60
    cx, cy = width / 2, header_h + R + 46

    def angle(p) -> float:
        return 2 * math.pi * float(p) / m

    def point(p, r) -> tuple[float, float]:
        a = angle(p)
        return cx + r * math.sin(a), cy - r * math.cos(a)

    body: list[str] = []

    # the track and its ticks; tick numbers inside, clear of the arrows
    body.append(_el("circle", [("class", "track"), ("cx", _c(cx)), ("cy", _c(cy)), ("r", _c(R)),
                               ("fill", "none"), ("stroke", COLOR_TRACK), ("stroke-width", 1.5)]))
    mark_step = 1 if m <= MAX_TICK_MARKS else _nice_step(m, MAX_TICK_MARKS)
    label_step = _nice_step(m, MAX_TICK_LABELS_CIRCLE)
    if label_step % mark_step:
        label_step = mark_step * max(1, round(label_step / mark_step))
    marks = []
    for t in range(0, m, mark_step):
        half = 6 if t % label_step == 0 else 3.5
        x1, y1 = point(t, R - half)
        x2, y2 = point(t, R + half)
        marks.append(f"M {_c(x1)} {_c(y1)} L {_c(x2)} {_c(y2)}")
    body.append(_el("path", [("class", "tick"), ("d", " ".join(marks)), ("stroke", COLOR_TRACK),
                             ("stroke-width", 1.2), ("fill", "none")]))
    tick_r_label = R - 12 - ARROW_GAP * (ARROW_LAYERS - 1) - 16
    for t in range(0, m, label_step):
        if t and m - t < label_step / 2:  # too close to 0 across the wrap
            continue
        x, y = point(t, tick_r_label)
        body.append(_el("text", [("class", "tick-label"), ("x", _c(x)), ("y", _c(y + TICK_LABEL_SIZE * 0.36)),
                                 ("text-anchor", "middle"), ("font-size", TICK_LABEL_SIZE),
                                 ("fill", COLOR_MUTED)], str(t)))

    # lines of symmetry, under everything else
    for c in axes:
        x1, y1 = point(c / 2, R + 10)
        x2, y2 = point(c / 2 + Fraction(m, 2), R + 10)
        body.append(_el("path", [("class", "line-of-symmetry"), ("data-c", _fmt(c)),
                                 ("d", f"M {_c(x1)} {_c(y1)} L {_c(x2)} {_c(y2)}"), ("stroke", COLOR_AXIS),
                                 ("stroke-width", 1.6), ("stroke-dasharray", "2 4"), ("stroke-linecap", "round"),
                                 ("fill", "none")]))

    # polygons
    for poly in polys:
        if len(poly) >= 2:
            pts = " ".join(f"{_c(x)},{_c(y)}" for x, y in (point(v, R) for v in poly))
            body.append(_el("polygon", [("class", "polygon"), ("points", pts), ("fill", "none"),
                                        ("stroke", COLOR_POLYGON), ("stroke-width", 1.6),
                                        ("stroke-dasharray", "6 4")]))
        for v in poly:
            x, y = point(v, R)
            body.append(_cross(x, y, "polygon-vertex", COLOR_POLYGON, False, extra=[("data-pos", _fmt(v))]))

    # committed moves: signed arc length from each robot to its target
    deltas: list[Fraction | None] = []
    for i in range(n):
        if tgt[i] is None:
            deltas.append(None)
            continue
        cw = (tgt[i] - pos[i]) % m
        d = dirs[i]
        if d is None:
            d = 1 if cw <= m - cw else -1
        deltas.append(cw if d == 1 else -((pos[i] - tgt[i]) % m))

    def arc_iv(i):
        if deltas[i] is None or deltas[i] == 0:
            return None
        return tuple(sorted((float(pos[i]), float(pos[i] + deltas[i]))))

    def arcs_overlap(u, v):
        for k in (-1, 0, 1):  # arcs as intervals of the real line, compared mod m
            if u[0] < v[1] + k * m and v[0] + k * m < u[1]:
                return True
        return False

    layers = _layers([arc_iv(i) for i in range(n)], arcs_overlap)
    for i in range(n):
        if not deltas[i]:
            continue
        r = R - 12 - ARROW_GAP * layers[i]
        sgn = 1 if deltas[i] > 0 else -1
        start_a = angle(pos[i])
        end_a = angle(pos[i] + deltas[i])
        sx, sy = point(pos[i], r)
        rx, ry = point(pos[i], R - DOT_R)
        parts = [_el("path", [("d", f"M {_c(rx)} {_c(ry)} L {_c(sx)} {_c(sy)}"), ("stroke", COLOR_TARGET),
                              ("stroke-width", 1.4), ("fill", "none")])]
        head_a = HEAD_LEN / r
        if abs(end_a - start_a) > head_a:
            line_end = end_a - sgn * head_a * 0.8
            ex, ey = cx + r * math.sin(line_end), cy - r * math.cos(line_end)
            large = 1 if abs(line_end - start_a) > math.pi else 0
            sweep = 1 if sgn > 0 else 0
            parts.append(_el("path", [("d", f"M {_c(sx)} {_c(sy)} A {_c(r)} {_c(r)} 0 {large} {sweep} {_c(ex)} {_c(ey)}"),
                                      ("stroke", COLOR_TARGET), ("stroke-width", 2.2), ("fill", "none")]))
        tx, ty = cx + r * math.sin(end_a), cy - r * math.cos(end_a)
        parts.append(_head(tx, ty, sgn * math.cos(end_a), sgn * math.sin(end_a), COLOR_TARGET))
        ox, oy = point(tgt[i], R)
        parts.append(_el("path", [("d", f"M {_c(tx)} {_c(ty)} L {_c(ox)} {_c(oy)}"), ("stroke", COLOR_TARGET),
                                  ("stroke-width", 1), ("stroke-dasharray", "2 2"), ("fill", "none")]))
        body.append(f'<g class="arrow" data-robot="{i}">' + "".join(parts) + "</g>")
    for i in range(n):
        if tgt[i] is None:
            continue
        x, y = point(tgt[i], R)
        if deltas[i] == 0:
            body.append(_stay_ring(x, y, i, tgt[i]))
        else:
            body.append(_cross(x, y, "target", COLOR_TARGET, True,
                               extra=[("data-robot", i), ("data-pos", _fmt(tgt[i]))]))

    # robots (highlighted ones last, so they are on top)
    for i in sorted(range(n), key=lambda i: (i in hs, i)):
        x, y = point(pos[i], R)
        hi = i in hs
        body.append(_el("circle", [("class", "robot highlight" if hi else "robot"), ("data-robot", i),
                                   ("data-pos", _fmt(pos[i])), ("cx", _c(x)), ("cy", _c(y)),
                                   ("r", _c(DOT_R_HIGHLIGHT if hi else DOT_R)),
                                   ("fill", COLOR_HIGHLIGHT if hi else COLOR_ROBOT),
                                   ("stroke", "#ffffff"), ("stroke-width", 1.5)]))

    # labels outside the circle, pushed along or away from it when they would collide
    placed: list = []
    offsets = sorted(((dr, dt) for dr in (0, 14, 28) for dt in (0, 14, -14, 28, -28)),
                     key=lambda o: (abs(o[0]) + abs(o[1]), o[0], -o[1]))
    for p, members in _group_by_position(pos):
        a = angle(p)
        sa, ca = math.sin(a), math.cos(a)
        anchor = "start" if sa > 0.35 else "end" if sa < -0.35 else "middle"
        text = ",".join(names[i] for i in members)
        cands = []
        for dr, dt in offsets:
            r = R + 17 + dr
            x = cx + r * sa + dt * ca
            y = cy - r * ca + dt * sa
            cands.append((x, y + LABEL_SIZE * 0.36, anchor))
        x, y, anchor = _place(cands, text, placed)
        body.append(_robot_label(x, y, anchor, text, any(i in hs for i in members)))

    note_els, bottom = _note(note, width, cy + R + 40)
    legend = _Legend(width, bottom)
    legend.item("robot", "robot")
    if hs:
        legend.item("highlight", "acted")
    if any(t is not None for t in tgt):
        legend.item("target", target_label)
    if polys:
        legend.item("polygon", "polygon" if len(polys) == 1 else "polygons")
    if axes:
        legend.item("axis", "line of symmetry" if len(axes) == 1 else "lines of symmetry")
    legend.newline()
    legend.item("", f"{m} ticks; tick 0 at the top, ticks increase clockwise")
    height = legend.top + legend.height()
    out = _open_svg(width, height, "circle-figure")
    return "\n".join(out + header + body + note_els + legend.render() + ["</svg>"]) + "\n"


# --- segment ---------------------------------------------------------------


def segment_svg(length, positions, *, targets=None, highlight=(), labels=None, title: str = "",
                subtitle: str = "", width: int = 480, note: str = "", target_label: str = "committed move") -> str:
    """The segment ``[0, length]`` with robots, targets (crosses) and arrows.

    Arguments as in ``circle_svg``; a committed move is a straight arrow from
    the robot to its target, drawn just under the segment.
    """
    L = _num(length, "segment length")
    if L <= 0:
        raise InputError(f"the segment length must be positive, got {length!r}")
    pos = [_num(p) for p in positions]
    n = len(pos)
    for p in pos:
        if not 0 <= p <= L:
            raise InputError(f"position {_fmt(p)} is outside the segment [0, {_fmt(L)}]")
    tgt = [None if t is None else _num(t, "target") for t in _per_robot(targets, n, "targets")]
    names = _robot_labels(n, labels)
    hs = _highlight_set(highlight, n)

    W = float(width)
    header, header_h = _header(title, subtitle, W)
    x0, x1 = 36.0, W - 36.0
    y = header_h + 52

    def X(p) -> float:
        return x0 + (x1 - x0) * float(p) / float(L)

    body: list[str] = []
    body.append(_el("path", [("class", "track"), ("d", f"M {_c(x0)} {_c(y)} L {_c(x1)} {_c(y)}"),
                             ("stroke", COLOR_TRACK), ("stroke-width", 2), ("fill", "none")]))
    whole = math.floor(L)
    mark_step = 1 if whole <= MAX_TICK_MARKS else _nice_step(whole, MAX_TICK_MARKS)
    label_step = _nice_step(whole, MAX_TICK_LABELS_SEGMENT)
    if label_step % mark_step:
        label_step = mark_step * max(1, round(label_step / mark_step))
    marks = []
    for t in range(0, whole + 1, mark_step):
        half = 6 if (t % label_step == 0 or t == L) else 3.5
        marks.append(f"M {_c(X(t))} {_c(y - half)} L {_c(X(t))} {_c(y + half)}")
    if whole != L or whole % mark_step:
        marks.append(f"M {_c(X(L))} {_c(y - 6)} L {_c(X(L))} {_c(y + 6)}")
    body.append(_el("path", [("class", "tick"), ("d", " ".join(marks)), ("stroke", COLOR_TRACK),
                             ("stroke-width", 1.2), ("fill", "none")]))
    tick_y = y + 12 + ARROW_GAP * (ARROW_LAYERS - 1) + 14
    label_ticks: list = list(range(0, whole + 1, label_step))
    if label_ticks[-1] != L:
        if X(L) - X(label_ticks[-1]) < 18:
            label_ticks.pop()
        label_ticks.append(L)
    for t in label_ticks:
        body.append(_el("text", [("class", "tick-label"), ("x", _c(X(t))), ("y", _c(tick_y)),
                                 ("text-anchor", "middle"), ("font-size", TICK_LABEL_SIZE),
                                 ("fill", COLOR_MUTED)], _fmt(Fraction(t))))

    def iv(i):
        if tgt[i] is None or tgt[i] == pos[i]:
            return None
        return tuple(sorted((float(pos[i]), float(tgt[i]))))

    layers = _layers([iv(i) for i in range(n)], lambda u, v: u[0] < v[1] and v[0] < u[1])
    for i in range(n):
        if iv(i) is None:
            continue
        ay = y + 12 + ARROW_GAP * layers[i]
        sx, tx = X(pos[i]), X(tgt[i])
        sgn = 1 if tx > sx else -1
        parts = [_el("path", [("d", f"M {_c(sx)} {_c(y + DOT_R)} L {_c(sx)} {_c(ay)}"), ("stroke", COLOR_TARGET),
                              ("stroke-width", 1.4), ("fill", "none")])]
        if abs(tx - sx) > HEAD_LEN:
            parts.append(_el("path", [("d", f"M {_c(sx)} {_c(ay)} L {_c(tx - sgn * HEAD_LEN * 0.8)} {_c(ay)}"),
                                      ("stroke", COLOR_TARGET), ("stroke-width", 2.2), ("fill", "none")]))
        parts.append(_head(tx, ay, sgn, 0, COLOR_TARGET))
        parts.append(_el("path", [("d", f"M {_c(tx)} {_c(ay)} L {_c(tx)} {_c(y)}"), ("stroke", COLOR_TARGET),
                                  ("stroke-width", 1), ("stroke-dasharray", "2 2"), ("fill", "none")]))
        body.append(f'<g class="arrow" data-robot="{i}">' + "".join(parts) + "</g>")
    for i in range(n):
        if tgt[i] is None:
            continue
        if tgt[i] == pos[i]:
            body.append(_stay_ring(X(tgt[i]), y, i, tgt[i]))
        else:
            body.append(_cross(X(tgt[i]), y, "target", COLOR_TARGET, True,
                               extra=[("data-robot", i), ("data-pos", _fmt(tgt[i]))]))

    for i in sorted(range(n), key=lambda i: (i in hs, i)):
        hi = i in hs
        body.append(_el("circle", [("class", "robot highlight" if hi else "robot"), ("data-robot", i),
                                   ("data-pos", _fmt(pos[i])), ("cx", _c(X(pos[i]))), ("cy", _c(y)),
                                   ("r", _c(DOT_R_HIGHLIGHT if hi else DOT_R)),
                                   ("fill", COLOR_HIGHLIGHT if hi else COLOR_ROBOT),
                                   ("stroke", "#ffffff"), ("stroke-width", 1.5)]))
    placed: list = []
    for p, members in _group_by_position(pos):
        text = ",".join(names[i] for i in members)
        cands = [(X(p), y - 14 - 14 * k, "middle") for k in range(3)]
        lx, ly, anchor = _place(cands, text, placed)
        body.append(_robot_label(lx, ly, anchor, text, any(i in hs for i in members)))

    note_els, bottom = _note(note, W, tick_y + 8)
    legend = _Legend(W, bottom)
    legend.item("robot", "robot")
    if hs:
        legend.item("highlight", "acted")
    if any(t is not None for t in tgt):
        legend.item("target", target_label)
    legend.newline()
    legend.item("", f"segment [0, {_fmt(L)}], 0 at the left")
    height = legend.top + legend.height()
    out = _open_svg(W, height, "segment-figure")
    return "\n".join(out + header + body + note_els + legend.render() + ["</svg>"]) + "\n"


# --- traces ----------------------------------------------------------------


def _step_title(k: int, step: dict | None, trace: dict) -> str:
    if step is None:
        return f"state {k}"
    i = step.get("robot")
    who = f"r{i}" if isinstance(i, int) else "?"
    action = step.get("action")
    if action == "look":
        t = step.get("target")
        if t is None:
            return f"step {k}: {who} looks, stays"
        d = step.get("direction")
        way = "" if d is None or trace.get("domain") == "segment" else (
            " (clockwise)" if d == 1 else " (counter-clockwise)")
        return f"step {k}: {who} looks, targets {_fmt(_num(t, 'target'))}{way}"
    if action == "move":
        to = step.get("to")
        return f"step {k}: {who} moves to {_fmt(_num(to))}" if to is not None else f"step {k}: {who} moves"
    if action == "stop":
        return f"step {k}: {who} stops"
    return f"step {k}: {who} {action}"


def trace_frames(trace: dict, *, size: int = 360) -> list[str]:
    """One SVG per state of a ``minsum-verify/trace@1`` trace.

    Frame k shows ``states[k]``; its title is the step that led to it (frame 0:
    the initial state) and the robot that acted is highlighted.  Committed
    targets are arrows: on a circle in the direction of the robot's last look
    step, or the shorter way when no look gave one.  The polygon and D* are
    shown when the trace has them; the last frame carries the violation text
    and, for a lasso, the state the loop goes back to.
    """
    states = trace.get("states")
    if not states:
        raise InputError("the trace has no states")
    steps = list(trace.get("steps") or [])
    domain = trace.get("domain", "circle")
    if domain not in ("circle", "segment"):
        raise InputError(f"unknown domain {domain!r}: expected 'circle' or 'segment'")
    m = trace.get("ticks")
    polygon = trace.get("polygon")
    d_star = trace.get("d_star")
    loop_start = trace.get("loop_start")
    violation = trace.get("violation") or {}
    vtext = violation.get("text", "") if isinstance(violation, dict) else str(violation)
    prop = trace.get("property")

    last_dir: dict[int, int] = {}
    frames: list[str] = []
    for k, state in enumerate(states):
        step = steps[k - 1] if 1 <= k <= len(steps) else None
        highlight: tuple[int, ...] = ()
        if step is not None:
            i = step.get("robot")
            if isinstance(i, int) and 0 <= i < len(state):
                highlight = (i,)
                if step.get("action") == "look":
                    d = step.get("direction")
                    if step.get("target") is not None and d in (1, -1):
                        last_dir[i] = d
                    else:
                        last_dir.pop(i, None)
                elif step.get("action") == "stop":
                    last_dir.pop(i, None)
        positions = [s["pos"] for s in state]
        targets = [s.get("target") for s in state]
        title = _step_title(k, step, trace) if k else "initial state"
        parts = []
        if d_star is not None and k < len(d_star) and d_star[k] is not None:
            parts.append(f"D* = {_fmt(_num(d_star[k], 'D*'))}")
        if loop_start is not None and k == loop_start:
            parts.append("loop starts here")
        if k == 0:
            parts.append(f"{domain}, {'m' if domain == 'circle' else 'length'} = {m}, n = {len(state)}")
        subtitle = " \u00b7 ".join(parts)
        note = ""
        if k == len(states) - 1:
            bits = []
            if vtext:
                bits.append(f"violation{f' of {prop}' if prop else ''}: {vtext}")
            if loop_start is not None:
                bits.append(f"the run loops back to state {loop_start}")
            note = "; ".join(bits)
        if domain == "circle":
            dirs = [last_dir.get(i) for i in range(len(state))]
            frames.append(circle_svg(m, positions, targets=targets, directions=dirs, polygon=polygon,
                                     highlight=highlight, title=title, subtitle=subtitle, note=note,
                                     size=size))
        else:
            frames.append(segment_svg(m, positions, targets=targets, highlight=highlight, title=title,
                                      subtitle=subtitle, note=note, width=max(size, 420)))
    return frames


# --- contact sheet ---------------------------------------------------------

_SIZE_RE = re.compile(r'<svg\b[^>]*?\swidth="([0-9.]+)"[^>]*?\sheight="([0-9.]+)"')


def contact_sheet(frames: list[str], columns: int = 4, *, title: str = "", gap: int = 10) -> str:
    """One SVG tiling ``frames`` (SVG texts) row by row, ``columns`` per row.

    Each frame is nested unchanged inside ``<g class="frame" transform=...>``;
    cells are as large as the largest frame and framed by a thin border.
    """
    if columns < 1:
        raise InputError(f"columns must be at least 1, got {columns}")
    sizes = []
    bodies = []
    for f in frames:
        f = re.sub(r"^\s*<\?xml[^>]*\?>\s*", "", f)
        mt = _SIZE_RE.search(f)
        if not mt:
            raise InputError("a frame is not an SVG with width and height")
        sizes.append((float(mt.group(1)), float(mt.group(2))))
        bodies.append(f.strip())
    cw = max((w for w, _ in sizes), default=0.0)
    ch = max((h for _, h in sizes), default=0.0)
    cols = max(1, min(columns, len(frames)))
    rows = (len(frames) + cols - 1) // cols
    top = gap + (TITLE_SIZE + 12 if title else 0)
    W = gap + cols * (cw + gap)
    H = top + rows * (ch + gap)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="contact-sheet" width="{_c(W)}" '
        f'height="{_c(H)}" viewBox="0 0 {_c(W)} {_c(H)}" font-family="{_attr(FONT)}">',
        _el("rect", [("class", "background"), ("x", 0), ("y", 0), ("width", _c(W)), ("height", _c(H)),
                     ("fill", "#f2f2f2")]),
    ]
    if title:
        out.append(_el("text", [("class", "title"), ("x", _c(W / 2)), ("y", _c(gap + TITLE_SIZE + 2)),
                                ("text-anchor", "middle"), ("font-size", TITLE_SIZE + 1),
                                ("font-weight", "bold"), ("fill", COLOR_TEXT)], title))
    for k, body in enumerate(bodies):
        r, c = divmod(k, cols)
        x = gap + c * (cw + gap)
        y = top + r * (ch + gap)
        out.append(f'<g class="frame" data-frame="{k}" transform="translate({_c(x)},{_c(y)})">')
        out.append(_el("rect", [("x", 0), ("y", 0), ("width", _c(cw)), ("height", _c(ch)), ("fill", "#ffffff")]))
        out.append(body)
        out.append(_el("rect", [("x", 0), ("y", 0), ("width", _c(cw)), ("height", _c(ch)), ("fill", "none"),
                                ("stroke", "#c8c8c8"), ("stroke-width", 1)]))
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"
