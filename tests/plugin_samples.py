"""Sample plug-ins (``--algorithm plugin_samples:NAME``; pytest puts tests/ on the path): algorithms of
``model.algorithms.protocol`` written as a user would, outside the package.

``paper_rule`` and ``PaperObject`` decide as ``paper`` does, so whatever runs them must give the paper's
results (tests/test_plugins.py); ``halfway`` moves to points between ticks; ``SAMPLES`` are the ones that
claim grid independence, which tests/test_grid_independence.py checks like every registered algorithm's.
"""

from __future__ import annotations

from fractions import Fraction

from model.algorithms import plugins
from model.algorithms.frame import CircleView, Decision, SegmentView
from model.algorithms.paper import Paper

_PAPER = Paper()


def paper_rule(view: CircleView) -> Decision | None:
    """The paper's decision, as a plain function: an algorithm for the circle only."""
    return _PAPER.decide_circle(view)


paper_rule.grid_independent = True


class PaperObject:
    """The paper's decisions on the circle and on the segment, as an object of the protocol."""

    grid_independent = True

    def decide_circle(self, view: CircleView) -> Decision | None:
        return _PAPER.decide_circle(view)

    def decide_segment(self, view: SegmentView) -> Decision | None:
        return _PAPER.decide_segment(view)


paper_object = PaperObject()


def unclaimed(view: CircleView) -> Decision | None:
    """The paper's decision with no claim of grid independence: the reports say "this grid only"."""
    return _PAPER.decide_circle(view)


def halfway(view: CircleView) -> Decision | None:
    """Half of the paper's move, to an exact point between ticks when the move is odd (grid-independent)."""
    d = _PAPER.decide_circle(view)
    if d is None:
        return None
    dist = d.target if d.direction == 1 else view.ticks - d.target
    half = Fraction(dist, 2)
    return Decision(half if d.direction == 1 else view.ticks - half, d.direction, d.polygon, "halfway")


halfway.grid_independent = True


def fine_grids_stay(view: CircleView) -> Decision | None:
    """Claims grid independence falsely: the paper's move on 4n ticks, none on finer grids."""
    return _PAPER.decide_circle(view) if view.ticks <= 4 * len(view.offsets) else None


fine_grids_stay.grid_independent = True

# import paths of the samples that claim grid independence truly
SAMPLES = ("plugin_samples:paper_rule", "plugin_samples:paper_object", "plugin_samples:halfway")


def install_dist(root, name: str, entry_points: dict[str, str], modules: dict[str, str] | None = None) -> None:
    """A distribution as pip installs it, in the folder ``root`` (which the caller puts on sys.path):
    ``name-1.0.dist-info`` with METADATA and an entry_points.txt registering ``entry_points`` in the group
    ``minsum_verify.algorithms``, and the ``modules`` (name -> source)."""
    info = root / f"{name}-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    lines = "".join(f"{k} = {v}\n" for k, v in entry_points.items())
    (info / "entry_points.txt").write_text(f"[{plugins.GROUP}]\n{lines}")
    for mod, text in (modules or {}).items():
        (root / f"{mod}.py").write_text(text)
