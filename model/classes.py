"""The paper's partition of configurations into I1..I6 ("Partitioning of Initial Configurations").

* I1: asymmetric (no line of symmetry, no rotational symmetry); split by
  |E'| = 1 ("unique optimal assignment", I1') and |E'| > 1 (I1'').
* I2 / I3: exactly one line of symmetry, with / without an extremal robot on it.
* I4: rotational symmetry of order w >= 2 and no line of symmetry.
* I5 / I6: several lines of symmetry, with an extremal robot on at least one /
  on none of them.

``has_invariant_optimal_polygon`` is the premise of the paper's argument, not
solvability: it says whether some optimal polygon is invariant under the
configuration's whole symmetry group.  When none is, the symmetric-execution
argument of Lemma lemma-8 shows that no deterministic algorithm solves the
start; when one is, that argument does not apply, and only synthesis
(``verify synthesize``) decides whether some algorithm solves it on a grid.

``optimal_polygons`` are the anchored ones (N_e, through an extremal robot e);
an invariant optimal polygon need not be among them (it may lie between two
anchored ones where the cost is flat, on half ticks).
"""

from __future__ import annotations

from dataclasses import dataclass

from model.costs import d_star, extremal, invariant_optimal_polygons, optimal_polygons
from model.geometry import Ring
from model.symmetry import reflections, robots_on_line, rotation_order, symmetry_group

CLASSES = ("I1", "I2", "I3", "I4", "I5", "I6")
# the classes as reports list them: I1 split by the number of optimal polygons (``Classification.subclass``)
SUBCLASSES = ("I1'", "I1''", "I2", "I3", "I4", "I5", "I6")


@dataclass(frozen=True)
class Classification:
    """Everything ``verify classify`` reports about one circle configuration."""

    ring: Ring
    cls: str
    unique_optimum: bool
    d_star: int
    extremal: tuple[int, ...]
    optimal_polygons: tuple[tuple[int, ...], ...]  # anchored: through an extremal robot
    reflections: tuple[int, ...]
    rotation_order: int
    uniform: bool
    invariant_optimal_polygons: tuple[tuple, ...]

    @property
    def lines_of_symmetry(self) -> int:
        return len(self.reflections)

    @property
    def has_invariant_optimal_polygon(self) -> bool:
        """The paper's premise (some optimal polygon is invariant under the symmetries); not solvability."""
        return bool(self.invariant_optimal_polygons)

    @property
    def subclass(self) -> str:
        """I1 split as in Sections 4.1.1 / 4.2.2: "I1'" (|E'| = 1) or "I1''" (|E'| > 1)."""
        if self.cls != "I1":
            return self.cls
        return "I1'" if self.unique_optimum else "I1''"

    def extremal_positions(self) -> tuple[int, ...]:
        return tuple(sorted(self.ring.positions[i] for i in self.extremal))


def class_of(ring: Ring, refl: tuple[int, ...] | None = None, w: int | None = None,
             ext: tuple[int, ...] | None = None) -> str:
    """The paper's class I1..I6 of ``ring``."""
    refl = reflections(ring) if refl is None else refl
    w = rotation_order(ring) if w is None else w
    if not refl:
        return "I1" if w == 1 else "I4"
    ext_set = set(extremal(ring) if ext is None else ext)
    on_lines = any(set(robots_on_line(ring, c)) & ext_set for c in refl)
    if len(refl) == 1:
        return "I2" if on_lines else "I3"
    return "I5" if on_lines else "I6"


def classify(ring: Ring) -> Classification:
    refl = reflections(ring)
    w = rotation_order(ring)
    ext = extremal(ring)
    return Classification(
        ring=ring,
        cls=class_of(ring, refl, w, ext),
        unique_optimum=len(ext) == 1,
        d_star=d_star(ring),
        extremal=ext,
        optimal_polygons=optimal_polygons(ring),
        reflections=refl,
        rotation_order=w,
        uniform=ring.is_uniform(),
        invariant_optimal_polygons=invariant_optimal_polygons(ring, symmetry_group(ring)),
    )


def classification_dict(c: Classification) -> dict:
    """The object ``verify classify --json`` prints (positions in ticks).

    Vertices of invariant polygons on half ticks stay ``Fraction``s; the
    command line decides how to write them.  There is no solvability here:
    only synthesis decides it, on a stated grid.
    """
    r = c.ring
    return {
        "ticks": r.ticks,
        "n": r.n,
        "positions": list(r.positions),
        "class": c.cls,
        "subclass": c.subclass,
        "unique_optimum": c.unique_optimum,
        "d_star": c.d_star,
        "extremal": list(c.extremal_positions()),
        "anchored_optimal_polygons": [list(p) for p in c.optimal_polygons],
        "lines_of_symmetry": c.lines_of_symmetry,
        "robots_on_lines": [[r.positions[i] for i in robots_on_line(r, cc)] for cc in c.reflections],
        "rotation_order": c.rotation_order,
        "uniform": c.uniform,
        "invariant_optimal_polygons": [list(p) for p in c.invariant_optimal_polygons],
        "has_invariant_optimal_polygon": c.has_invariant_optimal_polygon,
    }
