"""Algorithms as plug-ins (issue 27, section 5): ``--algorithm MODULE:NAME`` and the entry-point group
``minsum_verify.algorithms``, in every command that takes ``--algorithm``; the loops run a plug-in through
the class table like any algorithm (the compiled kernel included), worker processes load it by name, and
every way of getting one wrong is one line and exit 2.

A user's file is written into a temporary current folder (``here``); an entry point is a real distribution
(a ``*.dist-info`` folder with its ``entry_points.txt``) on ``sys.path``, found by ``importlib.metadata``.
"""

from __future__ import annotations

import json
import pickle
import sys
import textwrap
from concurrent.futures import ProcessPoolExecutor
import multiprocessing

import pytest

from plugin_samples import install_dist  # tests/plugin_samples.py
from model.algorithms.registry import ALGORITHMS, get_algorithm, names
from model.errors import InputError
from scheduler_explorer.domain.oracle import CachedOracle, DomainSpec
from scheduler_explorer.domain.semantics import Semantics
from scheduler_explorer.loops.explorer import ExploreSettings, explore_start, explore_with
from scheduler_explorer.loops.settings import choose_loop, numba_available
from scheduler_explorer.sweeps.sweep import run_sweep
from cli_run import one_line_exit_2, run  # tests/cli_run.py

RULES = '''
from model.algorithms.frame import CircleView, Decision, SegmentView
from model.algorithms.paper import Paper

_PAPER = Paper()


def rule(view):
    return _PAPER.decide_circle(view)


rule.grid_independent = True


def unclaimed(view):
    return _PAPER.decide_circle(view)


class Both:
    grid_independent = True

    def decide_circle(self, view):
        return _PAPER.decide_circle(view)

    def decide_segment(self, view):
        return _PAPER.decide_segment(view)


both = Both()
number = 5
two_args = lambda view, extra: None


def returns_a_tuple(view):
    return (1, 1)


def float_target(view):
    return Decision(1.5, 1, (0, 4, 8), "f")


def stays_in_place(view):
    return Decision(0, 1, (0, 4, 8), "x")


def raises(view):
    raise ValueError("my bug")


for bad in (returns_a_tuple, float_target, stays_in_place, raises):
    bad.grid_independent = True  # so that verify simulate asks them too


def says_yes(view):
    return None


says_yes.grid_independent = "yes"
'''




@pytest.fixture
def here(tmp_path, monkeypatch):
    """An empty current folder with the user's rules in ``myrules.py``; the search path and the imported
    modules of the folder are put back afterwards."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", list(sys.path))
    (tmp_path / "myrules.py").write_text(RULES)
    yield tmp_path
    for name, mod in list(sys.modules.items()):
        if str(getattr(mod, "__file__", "") or "").startswith(str(tmp_path)):
            del sys.modules[name]


@pytest.fixture
def third_party(here, monkeypatch):
    """An installed third-party distribution registering the algorithms ``mine`` and ``mine-both``."""
    site = here / "site"
    install_dist(site, "mine_dist", {"mine": "mine_rules:rule", "mine-both": "mine_rules:both",
                                     "mine-broken": "no_such_module:rule", "mine-number": "mine_rules:number",
                                     "paper": "mine_rules:rule"},
                 {"mine_rules": RULES})
    monkeypatch.syspath_prepend(str(site))
    return site


# --- resolving a name ------------------------------------------------------------------------------------

def test_an_import_path_loads_the_users_function_and_its_claim(here):
    alg = get_algorithm("myrules:rule", search_cwd=True)
    assert alg.grid_independent and alg.options == {} and alg.circle_only is not None
    paper = get_algorithm("paper")
    for view in [paper_view for paper_view in _views(4, 16)][:200]:
        assert alg.decide_circle(view) == paper.decide_circle(view)
    assert not get_algorithm("myrules:unclaimed").grid_independent
    assert get_algorithm("myrules:both").circle_only is None


def _views(n, m):
    from model.algorithms.grid_independence import all_views
    return list(all_views(n, m))


def test_the_current_folder_is_searched_only_for_a_name_the_user_typed(here):
    with pytest.raises(InputError, match=r"myrules:rule: no module named 'myrules' \(./myrules.py is not imported "
                                         r"for a name read from a file; to trust it, run the command with PYTHONPATH=."):
        get_algorithm("myrules:rule")
    assert str(here) not in sys.path
    get_algorithm("myrules:rule", search_cwd=True)
    assert sys.path[-1] == str(here)  # last: an installed module of the same name comes first


def test_an_entry_point_of_a_third_party_distribution_is_found(third_party):
    assert "mine" in names() and "mine-both" in names()
    assert names()[:len(ALGORITHMS)] == tuple(ALGORITHMS) and names().count("paper") == 1
    alg = get_algorithm("mine")
    assert alg.name == "mine" and alg.grid_independent
    view = _views(4, 16)[7]
    assert alg.decide_circle(view) == get_algorithm("paper").decide_circle(view)
    # a built-in name comes first: the distribution's "paper" is not used
    assert get_algorithm("paper").rule.__class__.__name__ == "Paper"
    with pytest.raises(InputError, match=r"unknown algorithm 'nope' .*entry point of minsum_verify.algorithms: "
                                         r"mine, mine-both, mine-broken, mine-number"):
        get_algorithm("nope")


def test_a_name_two_distributions_register_is_refused(third_party, here):
    install_dist(here / "site2", "other_dist", {"mine": "other_rules:rule"})
    sys.path.insert(0, str(here / "site2"))
    with pytest.raises(InputError, match="the algorithm name 'mine' is registered twice in minsum_verify.algorithms: "):
        get_algorithm("mine")


def test_options_are_for_the_papers_algorithms(here):
    with pytest.raises(InputError, match=r"the myrules:rule algorithm has no interpretation options"):
        get_algorithm("myrules:rule", {"tiebreak": "conjunctive"}, search_cwd=True)


def test_a_plugin_pickles_as_its_name(here):
    alg = get_algorithm("myrules:both", search_cwd=True)
    alg.rule.inner.lambda_inside = lambda: None  # a user's object need not pickle: only the name travels
    back = pickle.loads(pickle.dumps(alg))
    assert back == alg and "rule" not in back.__dict__
    assert back.decide_circle(_views(3, 12)[5]) == alg.decide_circle(_views(3, 12)[5])


# --- every loop, every worker -----------------------------------------------------------------------------

def _snapshot(e):
    return (list(e.states), list(e.edges), e.violation_counts, e.complete, e.n_states, e.verdicts(),
            {p: e.trace(p) for p in e.violations})


@pytest.mark.parametrize("start", [(0, 1, 3, 5), (0, 1, 5, 6), (0, 2, 3, 7)])
def test_every_loop_runs_a_plugin_through_the_class_table(here, start):
    alg = get_algorithm("myrules:rule", search_cwd=True)
    settings = ExploreSettings(alg)
    if numba_available():
        assert choose_loop(settings, 4, 16) == "numba"  # no slower path for a plug-in
    spec = DomainSpec("circle", 16)
    got = {}
    for loop in (["numba"] if numba_available() else []) + ["python", "generic"]:
        oracle = CachedOracle(alg, spec)
        got[loop] = _snapshot(explore_with(start, settings, Semantics(spec, "async", False, 1), oracle, loop=loop))
    assert all(v == got["generic"] for v in got.values())
    # the plug-in is the paper's decision, so it explores exactly as the paper does, traces aside
    paper = explore_start(16, start, ExploreSettings(get_algorithm("paper")))
    assert (paper.n_states, paper.verdicts()) == (got["python"][4], got["python"][5])


def test_process_pools_load_the_plugin_by_name(here):
    """A forked pool (``make_mapper``) and a spawned one: each worker gets the settings' name and imports the
    user's file itself (a spawned worker inherits the search path, to which the current folder was added)."""
    from scheduler_explorer.sweeps.parallel import make_mapper

    settings = ExploreSettings(get_algorithm("myrules:rule", search_cwd=True))
    serial = run_sweep(3, 12, settings, with_traces=False).counts()
    with make_mapper(2) as mp:
        assert run_sweep(3, 12, settings, mapper=mp.map, with_traces=False).counts() == serial
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        assert run_sweep(3, 12, settings, mapper=lambda fn, xs: ex.map(fn, xs), with_traces=False).counts() == serial
    assert serial == run_sweep(3, 12, ExploreSettings(get_algorithm("paper")), with_traces=False).counts()


# --- every command that takes --algorithm -----------------------------------------------------------------

COMMANDS = {
    "check": lambda alg, out: ["check", "--n", "3", "--no-proofs", "--quiet", "--out", out, "--algorithm", alg, "--json"],
    "check --jobs 2": lambda alg, out: ["check", "--n", "3", "--no-proofs", "--quiet", "--jobs", "2", "--out", out,
                                        "--algorithm", alg, "--json"],
    "check A,B": lambda alg, out: ["check", "--n", "3", "--no-proofs", "--quiet", "--out", out,
                                   "--algorithm", f"paper,{alg}", "--json"],
    "explore": lambda alg, out: ["explore", "--ticks", "12", "0,1,3", "--out", out, "--algorithm", alg, "--json"],
    "export-promela": lambda alg, out: ["export-promela", "--ticks", "9", "0,1,3", "-o", f"{out}/m.pml", "--algorithm", alg],
    "crosscheck": lambda alg, out: ["crosscheck", "--ticks", "9", "0,1,3", "--out", out, "--algorithm", alg, "--json"],
    "simulate": lambda alg, out: ["simulate", "--ticks", "12", "0,1,3", "--runs", "4", "--out", f"{out}/s.json",
                                  "--algorithm", alg, "--json"],
}


def _needs(cmd):
    import shutil
    if cmd == "crosscheck" and not (shutil.which("spin") and shutil.which("gcc")):
        pytest.skip("spin and gcc are needed (apt-get install spin)")


@pytest.mark.parametrize("cmd", list(COMMANDS))
@pytest.mark.parametrize("name", ["myrules:rule", "myrules:both", "mine", "mine-both"])
def test_every_command_takes_an_import_path_and_an_entry_point(third_party, cmd, name):
    _needs(cmd)
    rc, out, err = run(*COMMANDS[cmd](name, "r"))
    assert rc in (0, 1) and "error" not in err, (rc, err)
    if cmd == "export-promela":
        assert "wrote r/m.pml" in out and f"--algorithm {name}" in (third_party.parent / "r" / "m.pml").read_text()
        return
    d = json.loads(out)
    if cmd == "check A,B":
        assert d["algorithms"] == ["paper", name]
        return
    if cmd.startswith("check"):
        # the paper's decisions under another name: the paper's verdicts on every claim that runs it
        paper = json.loads(run("check", "--n", "3", "--no-proofs", "--quiet", "--out", "p", "--json")[1])
        segment = {"l-1", "l-2"}
        mine = {c["id"]: c["verdict"] for c in d["claims"]}
        theirs = {c["id"]: c["verdict"] for c in paper["claims"]}
        circle_only = name in ("myrules:rule", "mine")
        assert {k: v for k, v in mine.items() if k not in segment} == {k: v for k, v in theirs.items() if k not in segment}
        assert all((mine[k] == "UNKNOWN") if circle_only else (mine[k] == theirs[k]) for k in segment)
        return
    assert d["algorithm"] == name


def test_a_plugins_trace_replays_when_its_module_is_importable(here, monkeypatch):
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", "r", "--algorithm", "myrules:rule", "--json")
    traces = [p["trace"] for p in json.loads(out)["properties"].values() if p["trace"]]
    assert traces
    # a later process has not searched the current folder: the trace alone does not make it importable
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p != str(here)])
    del sys.modules["myrules"]
    one_line_exit_2(*run("replay", traces[0]), "./myrules.py is not imported for a name read from a file")
    sys.path.append(str(here))  # PYTHONPATH=.
    rc, out, err = run("replay", traces[0])
    assert rc == 0 and "reproduces" in out, (out, err)


def test_a_circle_only_plugin_leaves_the_segment_out(here):
    rc, out, _ = run("check", "--n", "3", "--no-proofs", "--quiet", "--out", "r", "--algorithm", "myrules:rule")
    assert "segment [0,6] (19 starts, not explored)" in out
    report = json.loads((here / "r" / "report.json").read_text())
    rows = {c["id"]: c for c in report["claims"]}
    assert rows["l-1"]["verdict"] == "UNKNOWN"
    one_line_exit_2(*run("explore", "--ticks", "6", "0,1,3", "--segment", "--algorithm", "myrules:rule", "--out", "r"),
                    "--segment: myrules:rule is an algorithm for the circle (it has no decide_segment)")
    rc, out, _ = run("explore", "--ticks", "6", "0,1,3", "--segment", "--algorithm", "myrules:both", "--out", "r")
    assert rc == 0, out


def test_an_unclaimed_plugin_is_this_grid_only(here):
    rc, out, _ = run("explore", "--ticks", "16", "0,1,5,6", "--out", "r", "--algorithm", "myrules:unclaimed", "--json")
    texts = {p["real_circle"] for p in json.loads(out)["properties"].values()}
    assert texts == {"this grid only (myrules:unclaimed does not declare grid_independent = True)"}
    one_line_exit_2(*run("simulate", "--ticks", "16", "0,1,5,6", "--algorithm", "myrules:unclaimed", "--out", "s.json"),
                    "algorithm 'myrules:unclaimed' is grid-dependent (myrules:unclaimed does not declare "
                    "grid_independent = True), so it has no decision on real positions")


# --- what can be wrong: one line, exit 2 -------------------------------------------------------------------

BAD = [
    ("nosuch.module:f", "nosuch.module:f: no module named 'nosuch'"),
    ("myrules.sub:f", "myrules.sub:f: no module named 'myrules.sub'"),
    ("myrules:nothing", "myrules:nothing: myrules has no attribute 'nothing'"),
    ("myrules:Both.nothing", "myrules:Both.nothing: myrules:Both has no attribute 'nothing'"),
    ("myrules:number", "myrules:number is an int, not an algorithm: it has no decide_circle(view) method"),
    ("myrules:Both", "myrules:Both is a class: name an instance of it (for example rule = Both())"),
    ("myrules:two_args", "myrules:two_args: the function must take one argument, the robot's view, not (view, extra)"),
    ("myrules:says_yes", "myrules:says_yes: grid_independent must be True or False, got 'yes'"),
    ("myrules:returns_a_tuple", "myrules:returns_a_tuple on the view [0, 1, 2] of 12 ticks returned (1, 1): an "
                                "algorithm returns a Decision or None"),
    ("myrules:float_target", "myrules:float_target on the view [0, 1, 2] of 12 ticks: the target is 1.5, not a whole "
                             "number or a Fraction"),
    ("myrules:stays_in_place", "the target is the robot's own position (return None to stay)"),
    ("myrules:raises", "myrules:raises on the view [0, 1, 2] of 12 ticks raised ValueError: my bug ("),
    ("myrules:", "'myrules:' is not an import path MODULE:NAME"),
    (":rule", "':rule' is not an import path MODULE:NAME"),
    ("my-rules:rule", "'my-rules:rule' is not an import path MODULE:NAME"),
    ("nope", "unknown algorithm 'nope' (known: paper, "),
    ("mine-broken", "'mine-broken' (entry point no_such_module:rule of mine_dist): no module named 'no_such_module'"),
    ("mine-number", "mine-number is an int, not an algorithm"),
]


@pytest.mark.parametrize("name, fragment", BAD, ids=[b[0] or "empty" for b in BAD])
@pytest.mark.parametrize("cmd", ["check", "explore", "simulate"])
def test_a_bad_algorithm_is_one_line_and_exit_2(third_party, cmd, name, fragment):
    argv = {"check": ["check", "--n", "3", "--no-proofs", "--quiet", "--out", "r"],
            "explore": ["explore", "--ticks", "12", "0,1,2", "--out", "r"],
            "simulate": ["simulate", "--ticks", "12", "0,1,2", "--runs", "2", "--out", "s.json"]}[cmd]
    line = one_line_exit_2(*run(*argv, "--algorithm", name), fragment)
    if name == "myrules:raises":
        assert "myrules.py, line " in line


def test_a_module_that_fails_to_import_says_where(here):
    (here / "broken_syntax.py").write_text("def rule(view):\n    return None +\n")
    (here / "broken_code.py").write_text("x = 1\ny = 1 / 0\n")
    (here / "broken_import.py").write_text("import json\nimport no_such_dependency\n")
    for name, fragment in [("broken_syntax:rule", "broken_syntax:rule: broken_syntax is not valid Python: invalid syntax"),
                           ("broken_code:rule", "broken_code:rule: importing broken_code failed: ZeroDivisionError: "
                                                "division by zero ("),
                           ("broken_import:rule", "broken_import:rule: importing broken_import failed: "
                                                  "ModuleNotFoundError: No module named 'no_such_dependency'")]:
        line = one_line_exit_2(*run("explore", "--ticks", "12", "0,1,2", "--out", "r", "--algorithm", name), fragment)
        assert f"{name.split(':')[0]}.py, line 2" in line, line


def test_a_file_that_an_installed_module_hides_is_named(here):
    (here / "json.py").write_text(textwrap.dedent(RULES))
    one_line_exit_2(*run("explore", "--ticks", "12", "0,1,2", "--out", "r", "--algorithm", "json:rule"),
                    "json:rule: json has no attribute 'rule' (json is ")
    assert "which comes before ./json.py: rename your file" in run("explore", "--ticks", "12", "0,1,2", "--algorithm",
                                                                   "json:rule")[2]
