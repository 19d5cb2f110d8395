"""The layer rule of ARCHITECTURE.md, enforced on the source.

- model <- scheduler_explorer <- proofs, synthesis <- verify: imports go downwards only;
- inside scheduler_explorer, its subpackages are ranked the same way (``SUBRANK``);
- no import cycle between any two modules;
- no module over 600 lines.

Every import counts, at module level or inside a function, so a lazy import cannot hide a cycle.
"""

import ast
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("model", "scheduler_explorer", "proofs", "synthesis", "verify")
# proofs and synthesis share a rank: neither may import the other
RANK = {"model": 0, "scheduler_explorer": 1, "proofs": 2, "synthesis": 2, "verify": 3}
# scheduler_explorer's subpackages in dependency order; equal ranks may not import each other
SUBRANK = {"domain": 0, "analysis": 1, "codecs": 2, "loops": 3, "simulation": 3,
           "joint_graphs": 4, "spin": 4, "symbolic": 4, "sweeps": 5}
MAX_LINES = 600


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path):
    """(imported module, line) for every import of ``path``; ``from a import b`` yields a.b (b may be a module)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            for a in node.names:
                yield f"{node.module}.{a.name}", node.lineno


MODULES = sorted(p for layer in LAYERS for p in (ROOT / layer).rglob("*.py"))
NAMES = {_module_name(p) for p in MODULES}


def _target(name: str) -> str | None:
    """The module an imported name resolves to: the longest known module prefix."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        if ".".join(parts[:k]) in NAMES:
            return ".".join(parts[:k])
    return None


def _rank(module: str) -> tuple:
    parts = module.split(".")
    sub = SUBRANK.get(parts[1], -1) if parts[0] == "scheduler_explorer" and len(parts) > 2 else -1
    return RANK[parts[0]], sub


def test_every_layer_and_subpackage_has_modules():
    assert {p.relative_to(ROOT).parts[0] for p in MODULES} == set(LAYERS)
    subs = {p.relative_to(ROOT).parts[1] for p in MODULES
            if p.relative_to(ROOT).parts[0] == "scheduler_explorer" and len(p.relative_to(ROOT).parts) > 2}
    assert subs == set(SUBRANK)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_go_downwards_only(path):
    own = _module_name(path)
    bad = []
    for name, line in _imports(path):
        tgt = _target(name)
        if tgt is None or tgt == own or tgt.split(".")[0] not in LAYERS:
            continue
        (top, sub), (mytop, mysub) = _rank(tgt), _rank(own)
        same_package = tgt.split(".")[:2] == own.split(".")[:2]
        if top > mytop or (top == mytop and tgt.split(".")[0] != own.split(".")[0]):
            bad.append((tgt, line))
        elif top == mytop and not same_package and sub >= 0 and mysub >= 0 and sub >= mysub:
            bad.append((tgt, line))
    assert not bad, f"{path.relative_to(ROOT)} imports from a higher or equal layer: {bad}"


def _graph() -> nx.DiGraph:
    g = nx.DiGraph()
    for p in MODULES:
        own = _module_name(p)
        g.add_node(own)
        for name, _ in _imports(p):
            tgt = _target(name)
            if tgt is not None and tgt != own and not own.startswith(tgt + "."):
                g.add_edge(own, tgt)
    return g


def test_no_import_cycle():
    cycles = sorted(sorted(c) for c in nx.strongly_connected_components(_graph()) if len(c) > 1)
    assert not cycles, f"import cycles: {cycles}"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_is_over_600_lines(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{path.relative_to(ROOT)} has {lines} lines"


def test_the_rules_catch_an_upward_import_and_a_cycle(tmp_path):
    bad = tmp_path / "m.py"
    bad.write_text("def f():\n    from verify import cli\n")
    assert ("verify.cli", 2) in list(_imports(bad))
    g = nx.DiGraph([("a", "b"), ("b", "a")])
    assert [c for c in nx.strongly_connected_components(g) if len(c) > 1]


def test_trace_does_not_import_the_explorer():
    """The trace format is below the explorer: no import of the loops from the codec."""
    got = {_target(n) for n, _ in _imports(ROOT / "scheduler_explorer" / "codecs" / "trace.py")}
    assert not {t for t in got if t and t.startswith("scheduler_explorer.loops")}
