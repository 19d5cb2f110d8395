"""The drawing primitives of ``verify.figures``: its style, exact numbers and their text, text metrics,
labels placed clear of each other, marks, arrowheads, arrow layers and the legend.

Pure and deterministic as the figures are (``verify.figures`` gives the conventions): ``coord`` writes
every coordinate (rounded to 2 decimals, trailing zeros dropped), ``element`` every element, with its
attributes in the order given.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Iterable, Sequence
from xml.sax.saxutils import escape

from model.errors import InputError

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


def coord(x) -> str:
    """A coordinate or length, rounded to 2 decimals, as short fixed text."""
    s = f"{round(float(x), 2):.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def attr(value) -> str:
    return escape(str(value), {'"': "&quot;"})


def element(tag: str, attrs: Sequence[tuple[str, object]], text: str | None = None) -> str:
    """One element; ``attrs`` is written in the given order, ``text`` is escaped."""
    a = "".join(f' {k}="{attr(v)}"' for k, v in attrs if v is not None)
    if text is None:
        return f"<{tag}{a}/>"
    return f"<{tag}{a}>{escape(text)}</{tag}>"


def number(x, what: str = "position") -> Fraction:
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


def pos_text(x: Fraction) -> str:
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


def nice_step(count, limit: int) -> int:
    """Smallest step in 1, 2, 5, 10, 20, 50, ... with count / step <= limit."""
    step = 1
    while True:
        for k in (1, 2, 5):
            if count / (step * k) <= limit:
                return step * k
        step *= 10


def robot_labels(n: int, labels) -> list[str]:
    if labels is None:
        return [f"r{i}" for i in range(n)]
    labels = [str(s) for s in labels]
    if len(labels) != n:
        raise InputError(f"got {len(labels)} labels for {n} robots")
    return labels


def per_robot(values, n: int, what: str) -> list:
    if values is None:
        return [None] * n
    values = list(values)
    if len(values) != n:
        raise InputError(f"got {len(values)} {what} for {n} robots")
    return values


def highlight_set(highlight: Iterable[int], n: int) -> frozenset:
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


def header_lines(title: str, subtitle: str, width: float) -> tuple[list[str], float]:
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
            out.append(element("text", [("class", "title"), ("x", coord(width / 2)), ("y", coord(y)),
                                    ("text-anchor", "middle"), ("font-size", coord(t_size)),
                                    ("font-weight", "bold"), ("fill", COLOR_TEXT)], line))
    y += 3
    for k, line in enumerate(s_lines if subtitle else [""]):
        y += (SUBTITLE_SIZE if k == 0 else s_size) + 2
        if subtitle:
            out.append(element("text", [("class", "subtitle"), ("x", coord(width / 2)), ("y", coord(y)),
                                    ("text-anchor", "middle"), ("font-size", coord(s_size)),
                                    ("fill", COLOR_MUTED)], line))
    return out, y + 6


def note_lines(note: str, width: float, top: float) -> tuple[list[str], float]:
    """The note (e.g. a violation) in red, wrapped, from ``top``; returns elements and bottom."""
    out: list[str] = []
    if not note:
        return out, top
    y = top
    for line in _wrap_width(note, NOTE_SIZE, True, width - 20):
        y += NOTE_SIZE + 4
        out.append(element("text", [("class", "note"), ("x", coord(width / 2)), ("y", coord(y)),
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


def place_label(candidates, text: str, placed: list) -> tuple[float, float, str]:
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


def robot_label(x: float, y_base: float, anchor: str, text: str, hi: bool) -> str:
    return element("text", [("class", "robot-label"), ("x", coord(x)), ("y", coord(y_base)), ("text-anchor", anchor),
                        ("font-size", LABEL_SIZE), ("font-weight", "bold"),
                        ("fill", COLOR_HIGHLIGHT if hi else COLOR_ROBOT)], text)


def stay_ring(x: float, y: float, i: int, p) -> str:
    """A committed destination equal to the robot's own position."""
    return element("circle", [("class", "target"), ("data-robot", i), ("data-pos", pos_text(p)), ("cx", coord(x)),
                          ("cy", coord(y)), ("r", coord(DOT_R + 4)), ("fill", "none"), ("stroke", COLOR_TARGET),
                          ("stroke-width", 2)])


def open_svg(width: float, height: float, kind: str) -> list[str]:
    return [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="{kind}" width="{coord(width)}" '
        f'height="{coord(height)}" viewBox="0 0 {coord(width)} {coord(height)}" '
        f'font-family="{attr(FONT)}">',
        element("rect", [("class", "background"), ("x", 0), ("y", 0), ("width", coord(width)),
                     ("height", coord(height)), ("fill", "#ffffff")]),
    ]


def cross_mark(x: float, y: float, cls: str | None, color: str, diagonal: bool, size: float = CROSS,
           extra: Sequence[tuple[str, object]] = ()) -> str:
    if diagonal:
        d = (f"M {coord(x - size)} {coord(y - size)} L {coord(x + size)} {coord(y + size)} "
             f"M {coord(x - size)} {coord(y + size)} L {coord(x + size)} {coord(y - size)}")
    else:
        d = (f"M {coord(x - size)} {coord(y)} L {coord(x + size)} {coord(y)} "
             f"M {coord(x)} {coord(y - size)} L {coord(x)} {coord(y + size)}")
    return element("path", [("class", cls), *extra, ("d", d), ("stroke", color),
                        ("stroke-width", 2.2), ("stroke-linecap", "round"), ("fill", "none")])


def arrow_head(tip_x: float, tip_y: float, ux: float, uy: float, color: str) -> str:
    """A filled arrowhead with its tip at (tip_x, tip_y) pointing along unit (ux, uy)."""
    bx, by = tip_x - ux * HEAD_LEN, tip_y - uy * HEAD_LEN
    px, py = -uy * HEAD_HALF, ux * HEAD_HALF
    pts = f"{coord(tip_x)},{coord(tip_y)} {coord(bx + px)},{coord(by + py)} {coord(bx - px)},{coord(by - py)}"
    return element("polygon", [("points", pts), ("fill", color)])


def stack_layers(intervals: list[tuple[float, float] | None], overlaps) -> list[int]:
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


def polygon_lists(polygon, m: int) -> list[list[Fraction]]:
    """``None``, one vertex list, or a list of vertex lists -> sorted vertex lists."""
    if polygon is None:
        return []
    polygon = list(polygon)
    if not polygon:
        return []
    nested = [isinstance(v, (list, tuple)) for v in polygon]
    if all(nested):
        return [sorted(number(v, "polygon vertex") % m for v in p) for p in polygon if len(p)]
    if any(nested):
        raise InputError("a polygon is a list of vertex positions, or a list of such lists")
    return [sorted(number(v, "polygon vertex") % m for v in polygon)]


def group_by_position(pos: list[Fraction]) -> list[tuple[Fraction, list[int]]]:
    groups: dict[Fraction, list[int]] = {}
    for i, p in enumerate(pos):
        groups.setdefault(p, []).append(i)
    return sorted(groups.items())


class Legend:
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
                out.append(element("text", [("x", coord(self.width / 2)), ("y", coord(y)), ("text-anchor", "middle"),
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
                out.append(element("text", [("x", coord(tx)), ("y", coord(y)), ("font-size", LEGEND_SIZE),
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
            return element("circle", [("cx", coord(x + 5)), ("cy", coord(y)), ("r", 5), ("fill", COLOR_ROBOT)])
        if sym == "highlight":
            return element("circle", [("cx", coord(x + 5.5)), ("cy", coord(y)), ("r", 5.5), ("fill", COLOR_HIGHLIGHT)])
        if sym == "target":
            line = element("path", [("d", f"M {coord(x)} {coord(y)} L {coord(x + 10)} {coord(y)}"), ("stroke", COLOR_TARGET),
                                ("stroke-width", 2.2), ("fill", "none")])
            return f"<g>{line}{arrow_head(x + 16, y, 1, 0, COLOR_TARGET)}{cross_mark(x + 22, y, None, COLOR_TARGET, True, 3.5)}</g>"
        if sym == "polygon":
            line = element("path", [("d", f"M {coord(x)} {coord(y)} L {coord(x + 22)} {coord(y)}"), ("stroke", COLOR_POLYGON),
                                ("stroke-width", 1.6), ("stroke-dasharray", "5 3"), ("fill", "none")])
            return f"<g>{line}{cross_mark(x + 11, y, None, COLOR_POLYGON, False, 4)}</g>"
        if sym == "axis":
            return element("path", [("d", f"M {coord(x)} {coord(y)} L {coord(x + 22)} {coord(y)}"), ("stroke", COLOR_AXIS),
                                ("stroke-width", 1.6), ("stroke-dasharray", "2 4"), ("stroke-linecap", "round"),
                                ("fill", "none")])
        raise AssertionError(sym)
