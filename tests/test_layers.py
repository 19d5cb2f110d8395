"""The layer rule of ARCHITECTURE.md: model <- scheduler_explorer <- proofs, synthesis <- verify, imports downwards only.

Every import counts, at module level or inside a function, so a lazy import cannot hide a cycle.
"""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LAYERS = ("model", "scheduler_explorer", "proofs", "synthesis", "verify")
# proofs and synthesis share a rank: neither may import the other
RANK = {"model": 0, "scheduler_explorer": 1, "proofs": 2, "synthesis": 2, "verify": 3}


def _imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name.split(".")[0], node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module.split(".")[0], node.lineno


MODULES = sorted(p for layer in LAYERS for p in (ROOT / layer).rglob("*.py"))


def test_every_layer_has_modules():
    assert {p.relative_to(ROOT).parts[0] for p in MODULES} == set(LAYERS)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_go_downwards_only(path):
    own = path.relative_to(ROOT).parts[0]
    bad = [(top, line) for top, line in _imports(path)
           if top in LAYERS and (RANK[top] > RANK[own] or (RANK[top] == RANK[own] and top != own))]
    assert not bad, f"{path.relative_to(ROOT)} imports from a higher layer: {bad}"


def test_the_rule_catches_an_upward_import(tmp_path):
    bad = tmp_path / "m.py"
    bad.write_text("def f():\n    from verify import cli\n")
    assert ("verify", 2) in list(_imports(bad))


def test_trace_does_not_import_the_explorer():
    """The trace format is below the explorer: no import cycle between them."""
    got = {top for top, _ in _imports(ROOT / "scheduler_explorer" / "trace.py")}
    src = (ROOT / "scheduler_explorer" / "trace.py").read_text(encoding="utf-8")
    assert "scheduler_explorer" in got and "scheduler_explorer.explorer" not in src and "scheduler_explorer.results" not in src
