"""Compiling the kernel ahead of the explorations that need it: a driver of the loops (and of the joint graphs),
so it sits above them both."""

from __future__ import annotations

import numpy as _np

from scheduler_explorer.analysis.graphs import scc_labels
from scheduler_explorer.loops.summaries import SummaryTable

# What a verify command prints when ``warm_up`` is about to compile: library code holds the words, never prints.
COMPILE_NOTICE = "compiling the explorer's kernel with numba, once (it is cached for later runs): 5 to 15 s on an idle core"


def warm_up(on_compile=None, joint: bool = False) -> bool:
    """Has numba compile the kernel and the compiled graph functions, or load them from its cache, before an
    exploration needs them.  ``on_compile()`` is called once, just before numba starts compiling, and never when
    everything loads from the cache; returns whether anything was compiled.  ``joint``: the joint graphs' own
    functions too (``joint``, ``joint_compact``), which only ``run_sweep(joint=...)`` and its benchmark call.

    numba's cache (``cache=True``) is kept beside the package's sources (``__pycache__``), or in the user's cache
    directory where those are not writable (``NUMBA_CACHE_DIR`` overrides both).  numba compiles again after an
    edit of a source file (its index keeps the file's time stamp and size) or for a different numba, and this
    announces it as any other compile.
    """
    try:
        from numba.core import event
    except ImportError:  # without numba, ``choose_loop`` never picks the kernel: nothing to compile
        return False
    from model.algorithms.registry import get_algorithm
    from scheduler_explorer.loops.explorer import explore_start
    from scheduler_explorer.analysis.graphs import covering_walk
    from scheduler_explorer.loops.settings import ExploreSettings

    class Notice(event.Listener):
        compiled = False

        def on_start(self, ev):  # one event per function compiled, callees included: the first one tells
            if not self.compiled:
                self.compiled = True
                if on_compile is not None:
                    on_compile()

        def on_end(self, ev):
            pass

    notice = Notice()
    with event.install_listener("numba:compile", notice):
        # every call from Python into compiled code, with the argument types the loops pass
        table = SummaryTable()
        e = explore_start(12, (0, 1, 3), ExploreSettings(get_algorithm("paper", {})), loop="numba", summaries=table)
        table.add(e.summary)
        scc_labels(2, _np.array([[0, 1, 0], [1, 0, 0]], _np.int32), 2)
        covering_walk([0, 1], [(0, 1), (1, 0)])
        if joint:
            from scheduler_explorer.joint_graphs.joint import explore_joint, stops_anytime
            from scheduler_explorer.joint_graphs.joint_compact import explore_joint_compact

            s = ExploreSettings(get_algorithm("paper", {}))
            explore_joint(12, [(0, 1, 3), (0, 1, 2)], s, root_budget=1)
            for settings in (s, stops_anytime(s)):  # root_budget=1: a root dropped, so the compact rehash too
                explore_joint_compact(12, [(0, 1, 3), (0, 1, 2)], settings, root_budget=1)
    return notice.compiled
