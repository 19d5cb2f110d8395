"""Writes docs/results.md from the committed results of the benchmarks (a script, not a test).

    python bench/results_doc.py                  # write docs/results.md from bench/results/*.json
    python bench/results_doc.py --check          # exit 1 when docs/results.md is not what the inputs give
    python bench/results_doc.py --record ledger-n4 --title "..." -- verify check --n 4 --out report-n4
                                                 # run a command, keep its output as the input ledger-n4

Every number on that page comes from one input, bench/results/NAME.json, in the format
``minsum-verify/bench-result@1``: a JSON object with

* ``format``; ``title`` (the section's heading); ``command`` (what produced the numbers);
* ``date`` (ISO date, or date and time, of the run or of the record), ``commit`` (the code measured, or
  the commit that recorded the numbers: ``source`` says which), ``machine`` (cores, load, what else ran);
* ``source``: where the numbers come from, e.g. "measured by the command above", or "as recorded in the
  README before issue 27" with the README commit that wrote them;
* ``body``: a list of blocks, each one of ``{"p": markdown}``, ``{"list": [markdown, ...]}``,
  ``{"table": {"columns": [...], "rows": [[...], ...]}}`` (cells are strings, or numbers shown as
  they are; a ``|`` in a cell must be written ``\\|``), ``{"pre": text}``.

``bench/bench.py --json FILE`` writes such a file directly.  The page starts with a header naming every
input with its SHA-256, so an input changed without re-rendering, or the page edited by hand, no longer
matches: tests/test_results_doc.py renders the committed inputs again and compares byte for byte.
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
INPUTS = ROOT / "bench" / "results"
DOC = ROOT / "docs" / "results.md"
FORMAT = "minsum-verify/bench-result@1"
FIELDS = ("format", "title", "command", "date", "commit", "machine", "source", "body")
BLOCKS = ("p", "list", "table", "pre")

# The order of the sections on the page; an input not named here comes after these, by name.
ORDER = ("ledger-n4", "ledger-n5", "solvability-n4", "bench", "bench-redesign", "bench-636", "bench-z3",
         "cross-cvc5", "bench-synthesis", "bench-dask")

INTRO = """\
# Results and benchmarks

Measured verdicts, counts and times, each section from one input file in `bench/results/` that says
which command produced it, when, on which commit and machine, or where it was recorded before. This page
is written by `bench/results_doc.py`: to change a number, re-measure (for the explorer sweeps,
`python bench/bench.py --json bench/results/bench.json`) or edit the input, then run
`python bench/results_doc.py`. `tests/test_results_doc.py` fails when the page is not what its inputs
give, and when a recorded ledger or solvability table disagrees with the verdicts CI pins
(`verify/expectations/`).

Times are wall times on the machine named; on a shared machine they are upper bounds. Other
measurements are kept with the method they measure: the refinement ladder in
[real-circle.md](real-circle.md#measurements), the simulator in [simulator.md](simulator.md#throughput),
the symbolic explorer in [continuous.md](continuous.md), the repaired algorithm in
[repaired-algorithm.md](repaired-algorithm.md#what-it-solves).
"""


class InputError(ValueError):
    """An input that is not a valid ``minsum-verify/bench-result@1`` file."""


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def validate(doc, name: str = "input") -> dict:
    """``doc`` if it is a valid result record, else ``InputError`` saying what is wrong."""
    if not isinstance(doc, dict):
        raise InputError(f"{name}: not a JSON object")
    missing = [f for f in FIELDS if f not in doc]
    extra = sorted(set(doc) - set(FIELDS))
    if missing or extra:
        raise InputError(f"{name}: " + "; ".join(
            ([f"missing {', '.join(missing)}"] if missing else []) + ([f"unknown {', '.join(extra)}"] if extra else [])))
    if doc["format"] != FORMAT:
        raise InputError(f"{name}: format is {doc['format']!r}, not {FORMAT!r}")
    for f in ("title", "command", "date", "machine", "source"):
        if not isinstance(doc[f], str) or not doc[f].strip():
            raise InputError(f"{name}: {f} must be a non-empty string")
    if doc["commit"] is not None and not isinstance(doc["commit"], str):
        raise InputError(f"{name}: commit must be a string or null")
    if not isinstance(doc["body"], list) or not doc["body"]:
        raise InputError(f"{name}: body must be a non-empty list of blocks")
    for i, block in enumerate(doc["body"]):
        where = f"{name}: body[{i}]"
        if not isinstance(block, dict) or len(block) != 1 or next(iter(block)) not in BLOCKS:
            raise InputError(f"{where}: a block is one of {', '.join(BLOCKS)}")
        kind, value = next(iter(block.items()))
        if kind in ("p", "pre") and not isinstance(value, str):
            raise InputError(f"{where}: {kind} is a string")
        if kind == "list" and not (isinstance(value, list) and value and all(isinstance(x, str) for x in value)):
            raise InputError(f"{where}: list is a non-empty list of strings")
        if kind == "table":
            cols, rows = value.get("columns"), value.get("rows")
            if set(value) != {"columns", "rows"} or not isinstance(cols, list) or not isinstance(rows, list):
                raise InputError(f"{where}: table has columns and rows, both lists")
            for j, row in enumerate([cols] + rows):
                if not isinstance(row, list) or len(row) != len(cols):
                    raise InputError(f"{where}: row {j} has not {len(cols)} cells")
                for cell in row:
                    if isinstance(cell, bool) or not isinstance(cell, (str, int, float)):
                        raise InputError(f"{where}: row {j}: a cell is a string or a number")
                    if "|" in str(cell).replace("\\|", ""):
                        raise InputError(f"{where}: row {j}: write | in a cell as \\|")
    return doc


def inputs(folder: Path = INPUTS) -> list[Path]:
    """The input files, in page order."""
    files = {p.stem: p for p in folder.glob("*.json")}
    rank = {name: i for i, name in enumerate(ORDER)}
    return [files[k] for k in sorted(files, key=lambda k: (rank.get(k, len(ORDER)), k))]


def _cell(c) -> str:
    return c if isinstance(c, str) else str(c)


def _section(doc: dict, rel: str) -> str:
    out = [f"## {doc['title']}", "",
           f"- command: `{doc['command']}`",
           f"- date: {doc['date']}" + (f"; commit {doc['commit']}" if doc["commit"] else ""),
           f"- machine: {doc['machine']}",
           f"- source: {doc['source']}",
           f"- input: [{rel}](../{rel})", ""]
    for block in doc["body"]:
        kind, value = next(iter(block.items()))
        if kind == "p":
            out += [value, ""]
        elif kind == "list":
            out += [f"- {x}" for x in value] + [""]
        elif kind == "pre":
            out += ["```", value.rstrip("\n"), "```", ""]
        else:
            out.append("| " + " | ".join(map(_cell, value["columns"])) + " |")
            out.append("|" + "---|" * len(value["columns"]))
            out += ["| " + " | ".join(map(_cell, row)) + " |" for row in value["rows"]]
            out.append("")
    return "\n".join(out)


def render(files: list[Path] | None = None) -> str:
    """The text of docs/results.md from ``files`` (default: every input, in page order)."""
    files = inputs() if files is None else files
    named = []
    sections = []
    for p in files:
        data = p.read_bytes()
        rel = p.resolve().relative_to(ROOT).as_posix() if p.resolve().is_relative_to(ROOT) else f"bench/results/{p.name}"
        doc = validate(json.loads(data), rel)
        named.append(f"  {rel} sha256 {digest(data)}")
        sections.append(_section(doc, rel))
    header = ["<!-- Written by bench/results_doc.py from the inputs below; do not edit it by hand: change or",
              "     re-measure an input, then run `python bench/results_doc.py` (tests/test_results_doc.py checks).",
              "inputs:", *named, "-->", ""]
    return "\n".join(header) + INTRO + "\n" + "\n".join(sections).rstrip("\n") + "\n"


def header_inputs(text: str) -> dict[str, str]:
    """The inputs a page's header names: {path: sha256}."""
    head = text.split("-->", 1)[0]
    out = {}
    for line in head.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] == "sha256":
            out[parts[0]] = parts[2]
    return out


def git_commit(root: Path = ROOT) -> str | None:
    """The short commit of the work tree, with " (modified)" when tracked files differ from it; None without git."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None
    return head + (" (modified)" if dirty else "")


def machine_note(note: str | None = None) -> str:
    """What the numbers were measured on: ``note`` (what a person knows, e.g. "nothing else running"), the
    cores, the system, and the 1-minute load average now."""
    facts = [f"{os.cpu_count()} cores", f"{platform.system()} {platform.machine()}", f"Python {platform.python_version()}"]
    if hasattr(os, "getloadavg"):
        facts.append(f"load average {os.getloadavg()[0]:.1f} when written")
    return "; ".join(([note] if note else []) + facts)


def record(title: str, command: list[str], body: list[dict], *, machine: str | None = None,
           source: str = "measured by the command above", started: float | None = None) -> dict:
    """A result record for a run that just finished (``bench.py --json`` and ``--record`` write these)."""
    when = datetime.datetime.fromtimestamp(started or time.time(), datetime.timezone.utc)
    return validate({"format": FORMAT, "title": title, "command": " ".join(command),
                     "date": when.strftime("%Y-%m-%d %H:%M UTC"), "commit": git_commit(),
                     "machine": machine_note(machine), "source": source, "body": body})


def dumps(doc: dict) -> str:
    """A record as JSON text that reads and diffs well: one field, one paragraph, one table row a line."""
    def one(v) -> str:
        return json.dumps(v, ensure_ascii=False)

    out = ["{"]
    for k, v in doc.items():
        if k != "body":
            out.append(f" {one(k)}: {one(v)},")
    out.append(' "body": [')
    blocks = []
    for block in doc["body"]:
        kind, value = next(iter(block.items()))
        if kind == "list":
            blocks.append('  {"list": [\n' + ",\n".join(f"   {one(x)}" for x in value) + "\n  ]}")
        elif kind == "table":
            rows = ",\n".join(f"    {one(r)}" for r in value["rows"])
            blocks.append(f'  {{"table": {{\n   "columns": {one(value["columns"])},\n   "rows": [\n{rows}\n   ]\n  }}}}')
        else:
            blocks.append(f"  {{{one(kind)}: {one(value)}}}")
    out.append(",\n".join(blocks))
    out.append(" ]")
    out.append("}")
    text = "\n".join(out) + "\n"
    assert json.loads(text) == doc
    return text


def write_json(doc: dict, path: Path) -> None:
    """Write a record whole or not at all."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(dumps(validate(doc, path.name)), encoding="utf-8")
    tmp.replace(path)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="compare docs/results.md with the inputs; write nothing")
    p.add_argument("--out", type=Path, default=DOC, help="the page to write (default docs/results.md)")
    p.add_argument("--record", metavar="NAME", help="run the command after --, keep its output as bench/results/NAME.json")
    p.add_argument("--title", help="with --record: the section's heading")
    p.add_argument("--machine", help="with --record: a note on the machine (load, what else ran)")
    p.add_argument("command", nargs="*", help="with --record: the command to run")
    args = p.parse_args(argv)
    if args.record:
        if not args.command or not args.title:
            p.error("--record needs --title and a command after --")
        t = time.time()
        run = subprocess.run(args.command, capture_output=True, text=True)
        secs = time.time() - t
        body = [{"p": f"Exit code {run.returncode}, {secs:.1f} s of wall time. Its output:"}, {"pre": run.stdout}]
        write_json(record(args.title, args.command, body, machine=args.machine, started=t), INPUTS / f"{args.record}.json")
        print(f"wrote {INPUTS / (args.record + '.json')}; now run python bench/results_doc.py")
        return 0
    try:
        text = render()
    except (InputError, json.JSONDecodeError) as e:
        print(f"results_doc: {e}", file=sys.stderr)
        return 2
    if args.check:
        same = args.out.exists() and args.out.read_text(encoding="utf-8") == text
        print(f"{args.out}: {'up to date' if same else 'differs from its inputs; run python bench/results_doc.py'}")
        return 0 if same else 1
    args.out.write_text(text, encoding="utf-8")
    print(f"wrote {args.out} from {len(inputs())} inputs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
