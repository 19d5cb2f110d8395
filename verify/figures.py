"""SVG pictures of robot configurations and of counterexample traces.

Every function here is pure: it takes numbers and returns SVG text, touching no
file and printing nothing.  Output is deterministic: coordinates go through
``verify.svg.coord`` (rounded to 2 decimals, trailing zeros dropped), attributes are written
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
``contact_sheet``; the primitives they are drawn with are ``verify.svg``'s.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

from model.errors import InputError
from verify.svg import (
    ARROW_GAP, ARROW_LAYERS, COLOR_AXIS, COLOR_HIGHLIGHT, COLOR_MUTED, COLOR_POLYGON, COLOR_ROBOT,
    COLOR_TARGET, COLOR_TEXT, COLOR_TRACK, DOT_R, DOT_R_HIGHLIGHT, FONT, HEAD_LEN, LABEL_SIZE, Legend,
    MAX_TICK_LABELS_CIRCLE, MAX_TICK_LABELS_SEGMENT, MAX_TICK_MARKS, TICK_LABEL_SIZE, TITLE_SIZE, arrow_head,
    attr, coord, cross_mark, element, group_by_position, header_lines, highlight_set, nice_step, note_lines,
    number, open_svg, per_robot, place_label, polygon_lists, pos_text, robot_label, robot_labels,
    stack_layers, stay_ring,
)

__all__ = ["circle_svg", "segment_svg", "trace_frames", "contact_sheet"]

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
    pos = [number(p) % m for p in positions]
    n = len(pos)
    tgt = [None if t is None else number(t, "target") % m for t in per_robot(targets, n, "targets")]
    dirs = per_robot(directions, n, "directions")
    for d in dirs:
        if d not in (None, 1, -1):
            raise InputError(f"a direction is +1 (clockwise) or -1 (counter-clockwise), got {d!r}")
    names = robot_labels(n, labels)
    hs = highlight_set(highlight, n)
    polys = polygon_lists(polygon, m)
    axes = sorted({number(c, "line of symmetry") % m for c in lines})

    width = float(size)
    header, header_h = header_lines(title, subtitle, width)
    R = width / 2 - 60
    cx, cy = width / 2, header_h + R + 46

    def angle(p) -> float:
        return 2 * math.pi * float(p) / m

    def point(p, r) -> tuple[float, float]:
        a = angle(p)
        return cx + r * math.sin(a), cy - r * math.cos(a)

    body: list[str] = []

    # the track and its ticks; tick numbers inside, clear of the arrows
    body.append(element("circle", [("class", "track"), ("cx", coord(cx)), ("cy", coord(cy)), ("r", coord(R)),
                               ("fill", "none"), ("stroke", COLOR_TRACK), ("stroke-width", 1.5)]))
    mark_step = 1 if m <= MAX_TICK_MARKS else nice_step(m, MAX_TICK_MARKS)
    label_step = nice_step(m, MAX_TICK_LABELS_CIRCLE)
    if label_step % mark_step:
        label_step = mark_step * max(1, round(label_step / mark_step))
    marks = []
    for t in range(0, m, mark_step):
        half = 6 if t % label_step == 0 else 3.5
        x1, y1 = point(t, R - half)
        x2, y2 = point(t, R + half)
        marks.append(f"M {coord(x1)} {coord(y1)} L {coord(x2)} {coord(y2)}")
    body.append(element("path", [("class", "tick"), ("d", " ".join(marks)), ("stroke", COLOR_TRACK),
                             ("stroke-width", 1.2), ("fill", "none")]))
    tick_r_label = R - 12 - ARROW_GAP * (ARROW_LAYERS - 1) - 16
    for t in range(0, m, label_step):
        if t and m - t < label_step / 2:  # too close to 0 across the wrap
            continue
        x, y = point(t, tick_r_label)
        body.append(element("text", [("class", "tick-label"), ("x", coord(x)), ("y", coord(y + TICK_LABEL_SIZE * 0.36)),
                                 ("text-anchor", "middle"), ("font-size", TICK_LABEL_SIZE),
                                 ("fill", COLOR_MUTED)], str(t)))

    # lines of symmetry, under everything else
    for c in axes:
        x1, y1 = point(c / 2, R + 10)
        x2, y2 = point(c / 2 + Fraction(m, 2), R + 10)
        body.append(element("path", [("class", "line-of-symmetry"), ("data-c", pos_text(c)),
                                 ("d", f"M {coord(x1)} {coord(y1)} L {coord(x2)} {coord(y2)}"), ("stroke", COLOR_AXIS),
                                 ("stroke-width", 1.6), ("stroke-dasharray", "2 4"), ("stroke-linecap", "round"),
                                 ("fill", "none")]))

    # polygons
    for poly in polys:
        if len(poly) >= 2:
            pts = " ".join(f"{coord(x)},{coord(y)}" for x, y in (point(v, R) for v in poly))
            body.append(element("polygon", [("class", "polygon"), ("points", pts), ("fill", "none"),
                                        ("stroke", COLOR_POLYGON), ("stroke-width", 1.6),
                                        ("stroke-dasharray", "6 4")]))
        for v in poly:
            x, y = point(v, R)
            body.append(cross_mark(x, y, "polygon-vertex", COLOR_POLYGON, False, extra=[("data-pos", pos_text(v))]))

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

    layers = stack_layers([arc_iv(i) for i in range(n)], arcs_overlap)
    for i in range(n):
        if not deltas[i]:
            continue
        r = R - 12 - ARROW_GAP * layers[i]
        sgn = 1 if deltas[i] > 0 else -1
        start_a = angle(pos[i])
        end_a = angle(pos[i] + deltas[i])
        sx, sy = point(pos[i], r)
        rx, ry = point(pos[i], R - DOT_R)
        parts = [element("path", [("d", f"M {coord(rx)} {coord(ry)} L {coord(sx)} {coord(sy)}"), ("stroke", COLOR_TARGET),
                              ("stroke-width", 1.4), ("fill", "none")])]
        head_a = HEAD_LEN / r
        if abs(end_a - start_a) > head_a:
            line_end = end_a - sgn * head_a * 0.8
            ex, ey = cx + r * math.sin(line_end), cy - r * math.cos(line_end)
            large = 1 if abs(line_end - start_a) > math.pi else 0
            sweep = 1 if sgn > 0 else 0
            parts.append(element("path", [("d", f"M {coord(sx)} {coord(sy)} A {coord(r)} {coord(r)} 0 {large} {sweep} {coord(ex)} {coord(ey)}"),
                                      ("stroke", COLOR_TARGET), ("stroke-width", 2.2), ("fill", "none")]))
        tx, ty = cx + r * math.sin(end_a), cy - r * math.cos(end_a)
        parts.append(arrow_head(tx, ty, sgn * math.cos(end_a), sgn * math.sin(end_a), COLOR_TARGET))
        ox, oy = point(tgt[i], R)
        parts.append(element("path", [("d", f"M {coord(tx)} {coord(ty)} L {coord(ox)} {coord(oy)}"), ("stroke", COLOR_TARGET),
                                  ("stroke-width", 1), ("stroke-dasharray", "2 2"), ("fill", "none")]))
        body.append(f'<g class="arrow" data-robot="{i}">' + "".join(parts) + "</g>")
    for i in range(n):
        if tgt[i] is None:
            continue
        x, y = point(tgt[i], R)
        if deltas[i] == 0:
            body.append(stay_ring(x, y, i, tgt[i]))
        else:
            body.append(cross_mark(x, y, "target", COLOR_TARGET, True,
                               extra=[("data-robot", i), ("data-pos", pos_text(tgt[i]))]))

    # robots (highlighted ones last, so they are on top)
    for i in sorted(range(n), key=lambda i: (i in hs, i)):
        x, y = point(pos[i], R)
        hi = i in hs
        body.append(element("circle", [("class", "robot highlight" if hi else "robot"), ("data-robot", i),
                                   ("data-pos", pos_text(pos[i])), ("cx", coord(x)), ("cy", coord(y)),
                                   ("r", coord(DOT_R_HIGHLIGHT if hi else DOT_R)),
                                   ("fill", COLOR_HIGHLIGHT if hi else COLOR_ROBOT),
                                   ("stroke", "#ffffff"), ("stroke-width", 1.5)]))

    # labels outside the circle, pushed along or away from it when they would collide
    placed: list = []
    offsets = sorted(((dr, dt) for dr in (0, 14, 28) for dt in (0, 14, -14, 28, -28)),
                     key=lambda o: (abs(o[0]) + abs(o[1]), o[0], -o[1]))
    for p, members in group_by_position(pos):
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
        x, y, anchor = place_label(cands, text, placed)
        body.append(robot_label(x, y, anchor, text, any(i in hs for i in members)))

    note_els, bottom = note_lines(note, width, cy + R + 40)
    legend = Legend(width, bottom)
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
    out = open_svg(width, height, "circle-figure")
    return "\n".join(out + header + body + note_els + legend.render() + ["</svg>"]) + "\n"


# --- segment ---------------------------------------------------------------


def segment_svg(length, positions, *, targets=None, highlight=(), labels=None, title: str = "",
                subtitle: str = "", width: int = 480, note: str = "", target_label: str = "committed move") -> str:
    """The segment ``[0, length]`` with robots, targets (crosses) and arrows.

    Arguments as in ``circle_svg``; a committed move is a straight arrow from
    the robot to its target, drawn just under the segment.
    """
    L = number(length, "segment length")
    if L <= 0:
        raise InputError(f"the segment length must be positive, got {length!r}")
    pos = [number(p) for p in positions]
    n = len(pos)
    for p in pos:
        if not 0 <= p <= L:
            raise InputError(f"position {pos_text(p)} is outside the segment [0, {pos_text(L)}]")
    tgt = [None if t is None else number(t, "target") for t in per_robot(targets, n, "targets")]
    names = robot_labels(n, labels)
    hs = highlight_set(highlight, n)

    W = float(width)
    header, header_h = header_lines(title, subtitle, W)
    x0, x1 = 36.0, W - 36.0
    y = header_h + 52

    def X(p) -> float:
        return x0 + (x1 - x0) * float(p) / float(L)

    body: list[str] = []
    body.append(element("path", [("class", "track"), ("d", f"M {coord(x0)} {coord(y)} L {coord(x1)} {coord(y)}"),
                             ("stroke", COLOR_TRACK), ("stroke-width", 2), ("fill", "none")]))
    whole = math.floor(L)
    mark_step = 1 if whole <= MAX_TICK_MARKS else nice_step(whole, MAX_TICK_MARKS)
    label_step = nice_step(whole, MAX_TICK_LABELS_SEGMENT)
    if label_step % mark_step:
        label_step = mark_step * max(1, round(label_step / mark_step))
    marks = []
    for t in range(0, whole + 1, mark_step):
        half = 6 if (t % label_step == 0 or t == L) else 3.5
        marks.append(f"M {coord(X(t))} {coord(y - half)} L {coord(X(t))} {coord(y + half)}")
    if whole != L or whole % mark_step:
        marks.append(f"M {coord(X(L))} {coord(y - 6)} L {coord(X(L))} {coord(y + 6)}")
    body.append(element("path", [("class", "tick"), ("d", " ".join(marks)), ("stroke", COLOR_TRACK),
                             ("stroke-width", 1.2), ("fill", "none")]))
    tick_y = y + 12 + ARROW_GAP * (ARROW_LAYERS - 1) + 14
    label_ticks: list = list(range(0, whole + 1, label_step))
    if label_ticks[-1] != L:
        if X(L) - X(label_ticks[-1]) < 18:
            label_ticks.pop()
        label_ticks.append(L)
    for t in label_ticks:
        body.append(element("text", [("class", "tick-label"), ("x", coord(X(t))), ("y", coord(tick_y)),
                                 ("text-anchor", "middle"), ("font-size", TICK_LABEL_SIZE),
                                 ("fill", COLOR_MUTED)], pos_text(Fraction(t))))

    def iv(i):
        if tgt[i] is None or tgt[i] == pos[i]:
            return None
        return tuple(sorted((float(pos[i]), float(tgt[i]))))

    layers = stack_layers([iv(i) for i in range(n)], lambda u, v: u[0] < v[1] and v[0] < u[1])
    for i in range(n):
        if iv(i) is None:
            continue
        ay = y + 12 + ARROW_GAP * layers[i]
        sx, tx = X(pos[i]), X(tgt[i])
        sgn = 1 if tx > sx else -1
        parts = [element("path", [("d", f"M {coord(sx)} {coord(y + DOT_R)} L {coord(sx)} {coord(ay)}"), ("stroke", COLOR_TARGET),
                              ("stroke-width", 1.4), ("fill", "none")])]
        if abs(tx - sx) > HEAD_LEN:
            parts.append(element("path", [("d", f"M {coord(sx)} {coord(ay)} L {coord(tx - sgn * HEAD_LEN * 0.8)} {coord(ay)}"),
                                      ("stroke", COLOR_TARGET), ("stroke-width", 2.2), ("fill", "none")]))
        parts.append(arrow_head(tx, ay, sgn, 0, COLOR_TARGET))
        parts.append(element("path", [("d", f"M {coord(tx)} {coord(ay)} L {coord(tx)} {coord(y)}"), ("stroke", COLOR_TARGET),
                                  ("stroke-width", 1), ("stroke-dasharray", "2 2"), ("fill", "none")]))
        body.append(f'<g class="arrow" data-robot="{i}">' + "".join(parts) + "</g>")
    for i in range(n):
        if tgt[i] is None:
            continue
        if tgt[i] == pos[i]:
            body.append(stay_ring(X(tgt[i]), y, i, tgt[i]))
        else:
            body.append(cross_mark(X(tgt[i]), y, "target", COLOR_TARGET, True,
                               extra=[("data-robot", i), ("data-pos", pos_text(tgt[i]))]))

    for i in sorted(range(n), key=lambda i: (i in hs, i)):
        hi = i in hs
        body.append(element("circle", [("class", "robot highlight" if hi else "robot"), ("data-robot", i),
                                   ("data-pos", pos_text(pos[i])), ("cx", coord(X(pos[i]))), ("cy", coord(y)),
                                   ("r", coord(DOT_R_HIGHLIGHT if hi else DOT_R)),
                                   ("fill", COLOR_HIGHLIGHT if hi else COLOR_ROBOT),
                                   ("stroke", "#ffffff"), ("stroke-width", 1.5)]))
    placed: list = []
    for p, members in group_by_position(pos):
        text = ",".join(names[i] for i in members)
        cands = [(X(p), y - 14 - 14 * k, "middle") for k in range(3)]
        lx, ly, anchor = place_label(cands, text, placed)
        body.append(robot_label(lx, ly, anchor, text, any(i in hs for i in members)))

    note_els, bottom = note_lines(note, W, tick_y + 8)
    legend = Legend(W, bottom)
    legend.item("robot", "robot")
    if hs:
        legend.item("highlight", "acted")
    if any(t is not None for t in tgt):
        legend.item("target", target_label)
    legend.newline()
    legend.item("", f"segment [0, {pos_text(L)}], 0 at the left")
    height = legend.top + legend.height()
    out = open_svg(W, height, "segment-figure")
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
        return f"step {k}: {who} looks, targets {pos_text(number(t, 'target'))}{way}"
    if action == "move":
        to = step.get("to")
        return f"step {k}: {who} moves to {pos_text(number(to))}" if to is not None else f"step {k}: {who} moves"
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
            parts.append(f"D* = {pos_text(number(d_star[k], 'D*'))}")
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
        f'<svg xmlns="http://www.w3.org/2000/svg" class="contact-sheet" width="{coord(W)}" '
        f'height="{coord(H)}" viewBox="0 0 {coord(W)} {coord(H)}" font-family="{attr(FONT)}">',
        element("rect", [("class", "background"), ("x", 0), ("y", 0), ("width", coord(W)), ("height", coord(H)),
                     ("fill", "#f2f2f2")]),
    ]
    if title:
        out.append(element("text", [("class", "title"), ("x", coord(W / 2)), ("y", coord(gap + TITLE_SIZE + 2)),
                                ("text-anchor", "middle"), ("font-size", TITLE_SIZE + 1),
                                ("font-weight", "bold"), ("fill", COLOR_TEXT)], title))
    for k, body in enumerate(bodies):
        r, c = divmod(k, cols)
        x = gap + c * (cw + gap)
        y = top + r * (ch + gap)
        out.append(f'<g class="frame" data-frame="{k}" transform="translate({coord(x)},{coord(y)})">')
        out.append(element("rect", [("x", 0), ("y", 0), ("width", coord(cw)), ("height", coord(ch)), ("fill", "#ffffff")]))
        out.append(body)
        out.append(element("rect", [("x", 0), ("y", 0), ("width", coord(cw)), ("height", coord(ch)), ("fill", "none"),
                                ("stroke", "#c8c8c8"), ("stroke-width", 1)]))
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"
