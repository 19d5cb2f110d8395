"""Symmetry reduction: one stored representative per class of states.

Robots are anonymous, so states that differ only by robot labels are one
class: the representative sorts the robots.  Rotations and reflections of
the ring are used only where they are sound for every property checked:
``target_invariance`` and ``reaches_optimum`` refer to the start (its fixed
polygon, its optimal polygons), so a transform may identify two states only
if it maps the start and its fixed polygon onto themselves.  Every state
reachable from the start is then mapped to a reachable state, since the
semantics and the (frame-independent) algorithm commute with such a map.

``FastCanonicalizer`` minimises over exactly that group (at most 2n
elements).  ``NaiveCanonicalizer`` tries all 2m isometries of the ring at
every call and keeps those that fix the start context: the same
representative, found the slow way.  It is the benchmark's baseline.  ``Identity`` turns the reduction off.
"""

from __future__ import annotations

from model.geometry import Transform


def _apply_state(state, t: Transform, m: int, circle: bool):
    out = []
    for (x, tg, d, mv) in state:
        if circle:
            x2 = (t.sign * x + t.shift) % m
            tg2 = -1 if tg < 0 else (t.sign * tg + t.shift) % m
        else:
            x2 = t.sign * x + t.shift
            tg2 = -1 if tg < 0 else t.sign * tg + t.shift
        out.append((x2, tg2, d * t.sign, mv))
    out.sort()
    return tuple(out)


class Identity:
    name = "none"

    def canon(self, state):
        return state


class FastCanonicalizer:
    name = "fast"

    def __init__(self, group: tuple[Transform, ...], m: int, circle: bool):
        self.group = tuple(g for g in group if not (g.sign == 1 and g.shift == 0))
        self.m, self.circle = m, circle

    def canon(self, state):
        best = tuple(sorted(state))
        for g in self.group:
            img = _apply_state(state, g, self.m, self.circle)
            if img < best:
                best = img
        return best


class NaiveCanonicalizer:
    name = "naive"

    def __init__(self, context: tuple, m: int, circle: bool):
        # context: sorted start positions and fixed polygon(s), which a usable transform must fix.
        self.m, self.circle = m, circle
        self.context = tuple(tuple(sorted(part)) for part in context)
        if circle:
            self.transforms = [Transform(s, r) for s in (1, -1) for r in range(m)]
        else:
            self.transforms = [Transform(1, 0), Transform(-1, m)]

    def _ctx(self, t: Transform):
        m = self.m
        if self.circle:
            return tuple(tuple(sorted((t.sign * x + t.shift) % m for x in part)) for part in self.context)
        return tuple(tuple(sorted(t.sign * x + t.shift for x in part)) for part in self.context)

    def canon(self, state):
        # Deliberately naive: test all 2m isometries every time, keeping those
        # that fix the start context; same representative as FastCanonicalizer.
        best = tuple(sorted(state))
        for t in self.transforms:
            if self._ctx(t) != self.context:
                continue
            img = _apply_state(state, t, self.m, self.circle)
            if img < best:
                best = img
        return best


def stabiliser(group: tuple[Transform, ...], polygon: tuple[int, ...] | None, m: int, circle: bool) -> tuple[Transform, ...]:
    """The elements of ``group`` that also map ``polygon`` onto itself."""
    if not polygon:
        return group
    vs = set(polygon)
    out = []
    for g in group:
        img = {(g.sign * v + g.shift) % m if circle else g.sign * v + g.shift for v in vs}
        if img == vs:
            out.append(g)
    return tuple(out)
