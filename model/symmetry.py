"""Symmetries of a configuration on the ring: lines of symmetry and rotations.

A line of symmetry is the axis of a reflection ``x -> c - x`` that maps the
set of positions onto itself; distinct ``c`` (mod m) are distinct lines.  The
axis passes through the points ``c/2`` and ``c/2 + m/2``; a robot lies on it
exactly when ``2 x = c (mod m)``.  These agree with Results symm (V+ of one
robot equals V- of another) and the rotational-symmetry result (V+ of two
distinct robots equal), which the tests check.
"""

from __future__ import annotations

from model.geometry import Ring, Transform


def reflections(ring: Ring) -> tuple[int, ...]:
    """Every ``c`` in ``[0, m)`` such that ``x -> c - x`` maps the robots onto themselves."""
    p, m = ring.positions, ring.ticks
    s = set(p)
    out = set()
    # A reflection sends robot 0 to some robot j, which fixes c = p0 + pj.
    for q in p:
        c = (p[0] + q) % m
        if all((c - x) % m in s for x in p):
            out.add(c)
    return tuple(sorted(out))


def rotations(ring: Ring) -> tuple[int, ...]:
    """Every shift ``r`` in ``[0, m)`` (0 included) that maps the robots onto themselves."""
    p, m = ring.positions, ring.ticks
    s = set(p)
    out = []
    for q in p:
        r = (q - p[0]) % m
        if all((x + r) % m in s for x in p):
            out.append(r)
    return tuple(sorted(out))


def lines_of_symmetry(ring: Ring) -> int:
    """Number of lines of symmetry of the configuration."""
    return len(reflections(ring))


def rotation_order(ring: Ring) -> int:
    """Order w of rotational symmetry (Definition def-rot-order-w); 1 when there is none."""
    return len(rotations(ring))


def robots_on_line(ring: Ring, c: int) -> tuple[int, ...]:
    """Indices of robots on the axis of ``x -> c - x``."""
    m = ring.ticks
    return tuple(i for i, x in enumerate(ring.positions) if (2 * x - c) % m == 0)


def mirror_index(ring: Ring, c: int, i: int) -> int:
    """mu_L(r_i): the robot that the reflection ``x -> c - x`` sends r_i to (Definition def-mirror-map)."""
    target = (c - ring.positions[i]) % ring.ticks
    return ring.positions.index(target)


def symmetry_group(ring: Ring) -> tuple[Transform, ...]:
    """All isometries of the ring that map the configuration onto itself.

    Rotations first (identity first), then reflections, each sorted by shift.
    """
    return tuple(Transform(1, r) for r in rotations(ring)) + tuple(Transform(-1, c) for c in reflections(ring))


def is_asymmetric(ring: Ring) -> bool:
    return rotation_order(ring) == 1 and lines_of_symmetry(ring) == 0


def rotation_classes(ring: Ring) -> tuple[tuple[int, ...], ...]:
    """Rotational equivalence classes (Definition def-rot-equiv), as sorted index tuples."""
    rots = rotations(ring)
    m = ring.ticks
    index = {x: i for i, x in enumerate(ring.positions)}
    seen = set()
    out = []
    for i, x in enumerate(ring.positions):
        if i in seen:
            continue
        cls = tuple(sorted(index[(x + r) % m] for r in rots))
        seen.update(cls)
        out.append(cls)
    return tuple(out)
