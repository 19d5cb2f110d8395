"""docs/your-algorithm.md runs as written (issue 27, section 5).

The page is the source: its code blocks are read out of the markdown.  A block after ``<!-- file: PATH -->``
is written to PATH; every line of an ``sh`` block is a command, run by bash in a folder outside the
repository (a trailing ``# exits N`` gives the exit code it must have, else 0); a block after
``<!-- output -->`` is an excerpt of the output of the command before it, and one after
``<!-- excerpt: PATH -->`` an excerpt of that file: each of its lines must be there, in order (``...``
skips any number of lines; runs of spaces count as one).  No other code block is allowed, so that
nothing on the page goes unchecked.

``test_the_tutorial_runs_after_a_plain_install`` (slow: two pip installs and seven runs, about a minute)
installs this repository with a plain, non-editable ``pip install --target`` of a copy of it, puts that
first on the path, and runs the page with ``verify``, ``python`` and ``pip`` standing for the installed
command, the interpreter and ``pip install --target`` (dependencies are the test environment's).  The
fast test checks, on every run of the suite, that the page parses, its code compiles, its commands parse,
and that its first check prints what the page shows.
"""

from __future__ import annotations

import importlib.util
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "your-algorithm.md"
MARKER = re.compile(r"<!--\s*(file|output|excerpt)\s*:?\s*(.*?)\s*-->")
EXITS = re.compile(r"\s+#\s*exits\s+(\d+)\s*$")


@dataclass
class Step:
    kind: str  # "file", "run", "output", "excerpt"
    text: str  # the file's text, the command, or the excerpt
    path: str = ""  # file / excerpt: the path
    exits: int = 0  # run: the exit code it must have


def steps(markdown: str) -> list[Step]:
    """The page's steps in order (module docstring)."""
    out, marker, lines, k = [], None, markdown.splitlines(), 0
    while k < len(lines):
        line = lines[k]
        if (m := MARKER.fullmatch(line.strip())) is not None:
            marker = m.groups()
        elif line.startswith("```"):
            lang = line[3:].strip()
            end = next(j for j in range(k + 1, len(lines)) if lines[j].startswith("```"))
            body = "\n".join(lines[k + 1:end]) + "\n"
            if marker is not None:
                kind, path = marker
                out.append(Step(kind, body, path))
            elif lang == "sh":
                for cmd in body.splitlines():
                    if cmd.strip():
                        m = EXITS.search(cmd)
                        out.append(Step("run", EXITS.sub("", cmd).strip(), exits=int(m.group(1)) if m else 0))
            else:
                raise AssertionError(f"line {k + 1}: a ```{lang} block with no marker would go unchecked")
            marker, k = None, end
        elif line.strip():
            marker = None
        k += 1
    return out


def _norm(line: str) -> str:
    return " ".join(line.split())


def assert_excerpt(excerpt: str, text: str, what: str) -> None:
    """Every line of ``excerpt`` is a line of ``text``, in order; ``...`` skips lines."""
    have = [_norm(x) for x in text.splitlines()]
    at = 0
    for want in (_norm(x) for x in excerpt.splitlines()):
        if not want or want == "...":
            continue
        try:
            at = have.index(want, at) + 1
        except ValueError:
            raise AssertionError(f"{what}: the page shows\n  {want}\nwhich is not there (in order):\n{text}") from None


def _verify_argv(cmd: str) -> list[str] | None:
    """The arguments of a ``verify`` command of the page (environment assignments before it dropped)."""
    words = shlex.split(cmd)
    while words and re.fullmatch(r"[A-Z_]+=.*", words[0]):
        words.pop(0)
    return words[1:] if words and words[0] == "verify" else None


# --- on every run: the page parses, compiles, and its first check says what it shows ---------------------

def test_an_excerpt_must_be_there_in_order():
    assert_excerpt("a  b\n...\nd", "a b\nc\nd\n", "x")
    for excerpt in ("a b\nz", "d\na b"):
        with pytest.raises(AssertionError, match="which is not there"):
            assert_excerpt(excerpt, "a b\nc\nd\n", "x")
    with pytest.raises(AssertionError, match="would go unchecked"):
        steps("text\n```python\nprint(1)\n```\n")
    assert [s.exits for s in steps("```sh\nverify check --n 4  # exits 1\nls\n```\n")] == [1, 0]


def test_the_page_parses_and_its_code_compiles():
    from verify.cli import build_parser

    page = steps(DOC.read_text(encoding="utf-8"))
    kinds = [s.kind for s in page]
    assert kinds.count("file") >= 4 and kinds.count("run") >= 8 and "output" in kinds and "excerpt" in kinds
    for s in page:
        if s.kind == "file" and s.path.endswith(".py"):
            compile(s.text, s.path, "exec")
        elif s.kind == "file" and s.path.endswith(".toml"):
            eps = tomllib.loads(s.text)["project"]["entry-points"]["minsum_verify.algorithms"]
            assert eps == {"nearest": "nearest:nearest_first"}
        elif s.kind == "run" and (argv := _verify_argv(s.text)) is not None:
            build_parser().parse_args(argv)  # a UsageError otherwise
    rule = next(s for s in page if s.path == "nearest.py").text
    body = [x for x in rule.split("def nearest_first", 1)[1].splitlines() if x.strip()]
    assert len(body) <= 20, len(body)  # "a rule in about 20 lines"


def test_the_first_check_prints_what_the_page_shows(tmp_path, monkeypatch):
    from verify.cli import main

    page = steps(DOC.read_text(encoding="utf-8"))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", list(sys.path))
    (tmp_path / "nearest.py").write_text(next(s for s in page if s.path == "nearest.py").text)
    k = next(i for i, s in enumerate(page) if s.kind == "run" and _verify_argv(s.text) is not None)
    out, err = io.StringIO(), io.StringIO()
    try:
        assert main(_verify_argv(page[k].text), out, err) == page[k].exits, err.getvalue()
    finally:
        sys.modules.pop("nearest", None)
    assert page[k + 1].kind == "output"
    assert_excerpt(page[k + 1].text, out.getvalue(), page[k].text)


# --- slow: the whole page after a plain install -------------------------------------------------------------

COPY_IGNORE = shutil.ignore_patterns(".git", ".venv", "venv", "build", "dist", "*.egg-info", "__pycache__", ".hypothesis",
                                     ".pytest_cache", "verify-report", "ci-report*", "verify-traces")


def _pip_flags() -> list[str]:
    """pip's flags for a build without the network when the environment has the build requirements."""
    have = importlib.util.find_spec("setuptools") is not None and importlib.util.find_spec("wheel") is not None
    return ["--no-deps", "--no-cache-dir", "--quiet"] + (["--no-build-isolation"] if have else [])


def _shims(bin_dir: Path, target: Path, site: Path) -> None:
    """``verify``, ``python`` and ``pip`` as the page's commands use them: the installed command and the
    interpreter with the installed package first on the path (after whatever PYTHONPATH the command sets),
    and ``pip install`` into ``site``."""
    path = f"{target}{os.pathsep}{site}"
    env = f'PYTHONPATH="${{PYTHONPATH:+$PYTHONPATH{os.pathsep}}}{path}"'
    flags = " ".join(_pip_flags())
    scripts = {
        "verify": f'{env} exec "{target}/bin/verify" "$@"',
        "python": f'{env} exec "{sys.executable}" "$@"',
        "pip": (f'[ "$1" = install ] || {{ echo "the test runs pip install only" >&2; exit 99; }}\nshift\n'
                f'exec "{sys.executable}" -m pip install {flags} --target "{site}" "$@"'),
    }
    bin_dir.mkdir()
    for name, body in scripts.items():
        p = bin_dir / name
        p.write_text(f"#!/bin/sh\n{body}\n")
        p.chmod(0o755)


def _run(cmd: str, cwd: Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=900)


@pytest.mark.slow
def test_the_tutorial_runs_after_a_plain_install(tmp_path):
    src, target, site, work = tmp_path / "src", tmp_path / "installed", tmp_path / "site", tmp_path / "work"
    shutil.copytree(ROOT, src, ignore=COPY_IGNORE)  # a clean copy: the build leaves nothing in the repository
    got = subprocess.run([sys.executable, "-m", "pip", "install", *_pip_flags(), "--target", str(target), str(src)],
                         capture_output=True, text=True, timeout=900)
    assert got.returncode == 0, got.stdout + got.stderr
    assert (target / "bin" / "verify").exists() and not (target / "minsum_verify.egg-link").exists()
    _shims(tmp_path / "bin", target, site)
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "MINSUM_KERNEL")}
    env["PATH"] = f"{tmp_path / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    probe = _run('python -c "import model, verify; print(model.__file__); print(verify.__file__)"', work, env)
    assert probe.returncode == 0 and all(Path(p).is_relative_to(target) for p in probe.stdout.split()), probe

    last = None
    for s in steps(DOC.read_text(encoding="utf-8")):
        if s.kind == "file":
            (work / s.path).parent.mkdir(parents=True, exist_ok=True)
            (work / s.path).write_text(s.text)
        elif s.kind == "run":
            last = _run(s.text, work, env)
            assert last.returncode == s.exits, (s.text, last.returncode, last.stdout[-3000:], last.stderr[-3000:])
            assert "Traceback" not in last.stderr, (s.text, last.stderr)
        elif s.kind == "output":
            assert_excerpt(s.text, last.stdout + last.stderr, last.args[-1])
        else:
            assert_excerpt(s.text, (work / s.path).read_text(encoding="utf-8"), s.path)

    # what the page says of the report, from report.json
    import json

    report = json.loads((work / "report4" / "report.json").read_text())
    rows = {c["id"]: c for c in report["claims"]}
    assert report["algorithm"] == "nearest:nearest_first"
    assert rows["obs-02"]["verdict"] == "REFUTED" and rows["obs-02"]["counterexample_starts"] == 34
    assert rows["obs-01"]["verdict"] == rows["lem-correct-symu"]["verdict"] == "HOLDS"
    assert (work / "report4" / "counterexamples" / "circle-m16-0_1_3_10-terminates.json").exists()
    assert json.loads((work / "report4-nearest" / "report.json").read_text())["algorithm"] == "nearest"
    # the same file, by import path and by entry point: the same ledger
    by_ep = {c["id"]: c["verdict"] for c in json.loads((work / "report4-nearest" / "report.json").read_text())["claims"]}
    assert by_ep == {k: c["verdict"] for k, c in rows.items()}
