"""Z3 is needed only by the commands that prove: ``verify explore`` and the HTML pages run without it.

Each check runs in a fresh interpreter in which z3 cannot be imported (a finder at the head of
``sys.meta_path`` refuses it, as a machine without z3-solver would) and which records every attempt
to import it, so that a guarded import that swallows the failure is caught too.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Run before the test's own code: refuse z3 and remember who asked for it.
PRELUDE = """
import importlib.abc, json, sys, traceback
ASKED = []
class _NoZ3(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "z3" or name.startswith("z3."):
            ASKED.append("".join(traceback.format_stack(limit=8)))
            raise ModuleNotFoundError(f"No module named {name!r} (refused by the test)", name=name)
        return None
sys.modules.pop("z3", None)
sys.meta_path.insert(0, _NoZ3())
"""

# The last line the child prints: whether z3 was asked for, and whether it is loaded.
EPILOGUE = """
print(json.dumps({"asked": ASKED, "loaded": "z3" in sys.modules}))
"""


def _run(code: str, cwd: Path) -> tuple[subprocess.CompletedProcess, dict]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep))
    p = subprocess.run([sys.executable, "-c", PRELUDE + code + EPILOGUE], cwd=cwd, env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.stdout.strip(), p.stderr
    return p, json.loads(p.stdout.strip().splitlines()[-1])


def test_the_prelude_refuses_z3(tmp_path):
    p, got = _run("try:\n    import z3\nexcept ModuleNotFoundError:\n    print('refused')\n", tmp_path)
    assert "refused" in p.stdout and len(got["asked"]) == 1 and not got["loaded"]


def test_explore_runs_without_z3(tmp_path):
    code = ("from verify.cli import main\n"
            "rc = main(['explore', '--ticks', '12', '0,1,3', '--out', 'traces'])\n"
            "print('exit', rc)\n")
    p, got = _run(code, tmp_path)
    assert p.returncode == 0, p.stderr
    assert "exit 0" in p.stdout, p.stdout + p.stderr
    assert got == {"asked": [], "loaded": False}, "\n".join(got["asked"])
    assert list(tmp_path.glob("traces/*/report.html"))


def test_the_html_and_report_modules_do_not_load_z3(tmp_path):
    p, got = _run("import verify.html, verify.report, verify.figures, verify.junit\n", tmp_path)
    assert p.returncode == 0, p.stderr
    assert got == {"asked": [], "loaded": False}, "\n".join(got["asked"])
