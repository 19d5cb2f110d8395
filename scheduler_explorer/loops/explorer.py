"""Breadth-first exploration of every adversarial execution from one start.

The model (``semantics``, whose ASYNC step is ``async_rule``) and the checker
are separate: a loop only expands states by the rule and records what it sees.
Breadth-first order makes the first violation of each property found also a
shortest one.  The reduced state graph is kept (``Exploration``; ``to_networkx``
exports it) so cycles can be analysed (``fairness``).

This module prepares an exploration (the polygon fixed at the start, its
symmetries, the reduction) and hands it to one of three loops with identical
results, chosen by ``settings.choose_loop``: ``loop_generic`` (every scheduler,
the reference), ``loop_compact`` (ASYNC on packed ints, pure Python) and
``loop_compiled`` (the same in the numba ``kernel``).  The compact loops take
their decisions from the oracle's decision table of configuration classes, so
they run any algorithm: the paper's with any options, the planted bugs, a
table loaded from a file (``model.algorithms.table``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from model.geometry import Ring, Transform
from model.symmetry import symmetry_group
from scheduler_explorer.domain.off_grid import first_off_grid
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec, NaiveOracle
from scheduler_explorer.domain.reduction import FastCanonicalizer, Identity, NaiveCanonicalizer, stabiliser
from scheduler_explorer.loops.results import Exploration  # noqa: F401  (the explorer's API)
from scheduler_explorer.domain.semantics import Semantics
from scheduler_explorer.loops.settings import DEFAULT_MAX_STATES, ExploreSettings, choose_loop  # noqa: F401

if TYPE_CHECKING:  # the summaries module loads the compiled kernel, which a Python-loop run never needs
    from scheduler_explorer.loops.summaries import SummaryTable


def start_context(spec: DomainSpec, positions: tuple[int, ...], oracle):
    """The polygon(s) the algorithm fixes at the start, and the symmetries of the start that keep them."""
    choices = oracle.choices(positions)
    polys = sorted({c[2] for cs in choices for c in cs if c is not None})
    if spec.domain == "circle":
        group = symmetry_group(Ring(spec.ticks, positions))
    else:
        m = spec.ticks
        mirrored = tuple(sorted(m - x for x in positions))
        group = (Transform(1, 0),) + ((Transform(-1, m),) if mirrored == positions else ())
    g = group
    for poly in polys:
        g = stabiliser(g, poly, spec.ticks, spec.domain == "circle")
    return tuple(polys), g


def make_oracle(settings: ExploreSettings, ticks: int):
    """The decision cache an exploration with these settings uses (none: ``NaiveOracle``)."""
    spec = DomainSpec(settings.domain, ticks)
    return (CachedOracle if settings.cache else NaiveOracle)(settings.algorithm, spec)


def explore_start(ticks: int, positions, settings: ExploreSettings, oracle=None, *, loop: str | None = None,
                  limit: int | None = None, summaries: SummaryTable | None = None) -> Exploration:
    spec = DomainSpec(settings.domain, ticks)
    sem = Semantics(spec, settings.scheduler, settings.rigid, settings.delta)
    if oracle is None:
        oracle = make_oracle(settings, ticks)
    return explore_with(tuple(sorted(positions)), settings, sem, oracle, loop=loop, limit=limit, summaries=summaries)


def explore_with(start: tuple[int, ...], settings: ExploreSettings, sem: Semantics, oracle, *,
                 loop: str | None = None, limit: int | None = None,
                 summaries: SummaryTable | None = None) -> Exploration:
    """Explore from ``start``.

    ``loop``: "auto" (default), "numba", "python" or "generic" (``settings.choose_loop``; the results
    are the same).  ``limit`` (the Python compact loop only) stops it after that many states, as an
    incomplete run.  ``summaries`` (the compiled loop on the circle only; ``summaries``) lets it stop
    at the all-idle states of the starts summarised there, and it returns this start's summary in
    ``Exploration.summary``.
    """
    spec = sem.spec
    m, circle = spec.ticks, spec.domain == "circle"
    spec.config(start)  # validates
    polys, group = start_context(spec, start, oracle)
    if settings.reduction == "fast":
        canon = FastCanonicalizer(group, m, circle)
    elif settings.reduction == "naive":
        canon = NaiveCanonicalizer((start,) + polys, m, circle)
    else:
        canon = Identity()
    d_start = oracle.d_star(start)
    allowed = set(polys[0]) if len(polys) == 1 else None
    chosen = choose_loop(settings, len(start), m, loop)
    if chosen != "generic" and (sem.scheduler != "async" or not isinstance(oracle, CachedOracle)):
        chosen = "generic"  # the compact loops read the decision cache's exact-position tables
    if chosen == "numba":
        from scheduler_explorer.loops.loop_compiled import explore_compiled

        e = explore_compiled(start, settings, sem, oracle, polys, group, canon, d_start, allowed,
                             summaries if circle else None)
    elif chosen == "python":
        from scheduler_explorer.loops.loop_compact import explore_compact

        e = explore_compact(start, settings, sem, oracle, polys, group, canon, d_start, allowed, limit)
    else:
        from scheduler_explorer.loops.loop_generic import explore_generic

        e = explore_generic(start, settings, sem, oracle, polys, group, canon, d_start, allowed)
    if oracle.saw_off_grid:  # costs a pass over the states, so only where some class has such a Look
        e.off_grid = first_off_grid(e.states, oracle, m)
    return e
