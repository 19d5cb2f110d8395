"""No silent compile (issue 18, item 5): ``verify explore`` and ``verify check`` print a line exactly when
numba compiles the kernel, and none when it loads the kernel from its cache.

Each test that needs a compile gets a fresh ``NUMBA_CACHE_DIR`` and runs in subprocesses, so what it sees
does not depend on what ran before.  Nothing is timed.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

pytest.importorskip("numba")

from scheduler_explorer.loops import kernel_hash  # noqa: E402  (it defines k_mix, which the edit test compiles)
from scheduler_explorer.sweeps.warm_up import COMPILE_NOTICE  # noqa: E402


def _env(cache, **more):
    return dict(os.environ, NUMBA_CACHE_DIR=str(cache), **more)


def _verify(cwd, env, *argv):
    p = subprocess.run([sys.executable, "-m", "verify.cli", *argv], cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, timeout=900)
    return p.returncode, p.stderr.decode().splitlines()


def _python(code, env, *argv):
    p = subprocess.run([sys.executable, "-c", code, *argv], env=env, capture_output=True, timeout=900)
    assert p.returncode == 0, p.stderr.decode()
    return p.stdout.decode().split()


def _notices(lines):
    return sum(COMPILE_NOTICE in line for line in lines)


def test_check_announces_a_compile_once_and_a_load_from_the_cache_never(tmp_path):
    env = _env(tmp_path / "numba", MINSUM_KERNEL="numba")  # every start in the kernel, even at n = 3
    code, lines = _verify(tmp_path, env, "check", "--n", "3", "--no-proofs", "--out", "r")
    assert code == 1, lines  # without Z3 four claims stay UNKNOWN
    assert lines[0] == f"circle   {COMPILE_NOTICE}", lines  # before the first start is done
    assert _notices(lines) == 1, lines
    assert lines[1].startswith("circle   [")
    code, lines = _verify(tmp_path, env, "check", "--n", "3", "--no-proofs", "--out", "r")
    assert code == 1 and _notices(lines) == 0, lines  # loaded from the cache the first run wrote
    code, lines = _verify(tmp_path, env, "explore", "--ticks", "12", "0,1,3", "--out", "t")
    assert code == 0 and _notices(lines) == 0, lines


@pytest.mark.slow
def test_a_quiet_check_says_nothing_even_when_it_compiles(tmp_path):
    env = _env(tmp_path / "numba", MINSUM_KERNEL="numba")
    code, lines = _verify(tmp_path, env, "check", "--n", "3", "--no-proofs", "--quiet", "--out", "r")
    assert code == 1 and lines == [], lines


# a numba event listener that records the name of every function it compiles (for both scripts below)
_LISTENER = """
names = []
class Count(ev.Listener):
    def on_start(self, e):
        names.append(e.data["dispatcher"].py_func.__name__)
    def on_end(self, e):
        pass
"""

_WARM_THEN_COUNT = """
import numba.core.event as ev
from scheduler_explorer.sweeps.warm_up import warm_up
from model.algorithms.registry import get_algorithm
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import run_sweep
print(warm_up())
""" + _LISTENER + """ev.register("numba:compile", Count())
for alg in ("paper", "bug-no-free-path", "bug-longer-arc"):
    for rigid, delta in ((True, 1), (False, 2)):
        s = ExploreSettings(get_algorithm(alg), rigid=rigid, delta=delta)
        run_sweep(4, 16, s, with_traces=True, loop="numba")
        assert run_sweep(4, 16, s, with_traces=False, loop="numba", shared=True).shared
    run_sweep(3, 6, ExploreSettings(get_algorithm(alg), domain="segment"), loop="numba")
print(len(names), *names)
"""


_JOINT_WARM_THEN_COUNT = """
import numba.core.event as ev
from scheduler_explorer.sweeps.warm_up import warm_up
from model.algorithms.registry import get_algorithm
from scheduler_explorer.loops.explorer import ExploreSettings
from scheduler_explorer.sweeps.sweep import run_sweep
print(warm_up(joint=True))
""" + _LISTENER + """ev.register("numba:compile", Count())
s = ExploreSettings(get_algorithm("paper"), max_states=40)
for store, anytime, budget in (("graph", False, None), ("compact", False, 500), ("compact", True, None)):
    r = run_sweep(5, 20, s, with_traces=False, shared=True, joint=10 ** 6, joint_store=store,
                  joint_stops_anytime=anytime, joint_root_budget=budget)
    assert r.joint is not None
print(len(names), *names)
"""


@pytest.mark.slow
def test_the_joint_warm_up_covers_the_joint_graphs(tmp_path):
    # a fresh cache: a function the warm-up missed would compile later (with a warm cache it would load
    # silently, and this could not fail)
    out = _python(_JOINT_WARM_THEN_COUNT, _env(tmp_path / "numba"))
    assert out[0] == "True" and out[1:] == ["0"], out


def test_after_the_warm_up_explorations_compile_nothing_more():
    """The warm-up reaches every compiled function the loops call (collisions, fair cycles, summaries, the
    segment), with their argument types: else a later compile would be silent."""
    out = _python(_WARM_THEN_COUNT, dict(os.environ))  # numba's own cache: compiled or loaded, either is fine
    assert out[0] in ("True", "False") and out[1:] == ["0"], out


@pytest.mark.slow
def test_explore_announces_a_compile_once_and_a_load_never(tmp_path):
    # a small explore never loads the kernel (tests/test_trust_cli.py): force it, as the check above does
    env = _env(tmp_path / "numba", MINSUM_KERNEL="numba")
    code, lines = _verify(tmp_path, env, "explore", "--ticks", "12", "0,1,3", "--out", "t")
    assert code == 0 and lines == [COMPILE_NOTICE], lines
    code, lines = _verify(tmp_path, env, "explore", "--ticks", "12", "0,1,3", "--out", "t")
    assert code == 0 and lines == [], lines


@pytest.mark.slow
def test_a_parallel_check_compiles_once_before_its_workers_start(tmp_path):
    env = _env(tmp_path / "numba")
    code, lines = _verify(tmp_path, env, "check", "--n", "3", "--no-proofs", "--jobs", "2", "--out", "r")
    assert code == 1 and lines[0] == f"circle   {COMPILE_NOTICE}" and _notices(lines) == 1, lines
    code, lines = _verify(tmp_path, env, "check", "--n", "3", "--no-proofs", "--jobs", "2", "--out", "r")
    assert code == 1 and _notices(lines) == 0, lines


_COMPILES = """
import sys
import numba.core.event as ev
sys.path.insert(0, sys.argv[1])
import kernel_copy as K
""" + _LISTENER + """with ev.install_listener("numba:compile", Count()):
    K.k_mix(12345)
print(len(names))
"""


@pytest.mark.slow
def test_an_edit_of_the_kernel_makes_numba_compile_again(tmp_path):
    """numba's cache index keeps the source file's time stamp and size: a cache older than an edit is not
    used (the stale entry is replaced), so the warm-up's announcement covers recompiles too."""
    copy = tmp_path / "kernel_copy.py"
    shutil.copyfile(kernel_hash.__file__, copy)
    env = _env(tmp_path / "numba")

    def compiles():
        return int(_python(_COMPILES, env, str(tmp_path))[-1])

    assert compiles() > 0
    assert compiles() == 0
    with open(copy, "a", encoding="utf-8") as f:
        f.write("\n# an edit\n")
    assert compiles() > 0
    assert compiles() == 0
