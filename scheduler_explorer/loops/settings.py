"""How to explore, and which loop runs it.

``ExploreSettings`` holds everything that changes the answer.  The loop does not
change it (tests/test_loops.py holds them equal), so it is an argument of its
own: ``choose_loop`` is the one place that decides it, for the explorer and the
sweep alike.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass

from model.algorithms.registry import Algorithm
from model.errors import InputError

# The state bound per start: high enough that every start of 6 @ 24 (the default ticks for n = 6) is
# decided, within the memory of one worker, while the heavy starts of 6 @ 36 still stop at it.
# `python bench/bench.py --only 6:24 --only 6:36` measures the states, the starts stopped at the bound
# and the peak memory (docs/results.md, "Explorer sweeps", has a run).
DEFAULT_MAX_STATES = 4_000_000

# "generic": the reference loop (every scheduler, any reduction); "python": the compact loop on
# packed ints; "numba": the compiled kernel; "auto": the fastest that can run the settings (a sweep
# starts in Python and hands over to the kernel, ``sweep.PYTHON_BUDGET``).
LOOPS = ("auto", "numba", "python", "generic")
LOOP_ENV = "MINSUM_KERNEL"  # forces a loop for every exploration of a process that does not name one


@dataclass(frozen=True)
class ExploreSettings:
    """How to explore; everything that changes the answer is here."""

    algorithm: Algorithm
    domain: str = "circle"
    scheduler: str = "async"
    rigid: bool = False
    delta: int = 1
    reduction: str = "fast"  # "fast" | "naive" | "none"
    cache: bool = True
    max_states: int = DEFAULT_MAX_STATES


@functools.cache
def numba_available() -> bool:
    # found, not imported: loading numba costs a small sweep more than its whole exploration
    from importlib.util import find_spec

    return find_spec("numba") is not None


def requested_loop(loop: str | None) -> str:
    """``loop``, or the environment's ``MINSUM_KERNEL``, or "auto"; InputError for an unknown name."""
    got = loop or os.environ.get(LOOP_ENV) or "auto"
    if got not in LOOPS:
        raise InputError(f"unknown loop '{got}' (known: {', '.join(LOOPS)})")
    return got


def compact_possible(settings: ExploreSettings) -> bool:
    """Whether the compact loops can run these settings (ASYNC, fast reduction, the class cache)."""
    return settings.scheduler == "async" and settings.reduction == "fast" and settings.cache


def kernel_fits(n: int, ticks: int, circle: bool, delta: int) -> bool:
    """Whether the compiled kernel's fixed-width codes hold n robots on this grid (a 128-bit key)."""
    from scheduler_explorer.codecs.kernel_codes import code_bits

    return n <= 30 and ticks + 2 < 63 and code_bits(ticks, circle, delta) * n <= 128


def choose_loop(settings: ExploreSettings, n: int, ticks: int, loop: str | None = None) -> str:
    """The loop that runs an exploration: "numba", "python" or "generic".

    A loop that was asked for but cannot run the settings falls back to the next one that can
    (numba -> python -> generic); the results are the same.
    """
    want = requested_loop(loop)
    if want == "generic" or not compact_possible(settings):
        return "generic"
    if want in ("auto", "numba") and numba_available() and kernel_fits(n, ticks, settings.domain == "circle", settings.delta):
        return "numba"
    return "python"


def summaries_supported(settings: ExploreSettings, loop: str | None = None) -> bool:
    """Whether explorations with these settings can use and make summaries (the kernel, on the circle)."""
    want = requested_loop(loop)
    return (want in ("auto", "numba") and compact_possible(settings) and numba_available()
            and settings.domain == "circle")
