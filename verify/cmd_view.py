"""``verify view``: an HTML page that steps through one counterexample trace."""

from __future__ import annotations

import argparse
import os

from model.errors import InputError
from scheduler_explorer.codecs.trace import ReplayError, replay, validate_trace_shape
from verify.cmd_replay import MALFORMED, check_robot_numbers
from verify.common import cannot_write, check_output_file, load_json
from verify.html import trace_html


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "view", help="write an HTML page that steps through a counterexample trace",
        description="Writes one self-contained HTML file (no network needed) with an interactive viewer of a "
                    "minsum-verify/trace@1 trace: the circle or segment at every state, step by step, per-robot "
                    "lanes, D* per state and the violation. It draws the trace as the file gives it, and warns on stderr "
                    "when the trace does not replay (verify replay says why).",
        epilog="example: verify view verify-report/counterexamples/circle-m16-0_1_4_6-terminates.json")
    p.add_argument("trace", help="trace JSON file")
    p.add_argument("--out", metavar="FILE.html", help="page to write (default: the trace's file name with .html)")
    return p


def default_page(trace_path: str) -> str:
    root, ext = os.path.splitext(trace_path)
    return (root if ext.lower() == ".json" else trace_path) + ".html"


def write_page(path: str, text: str) -> None:
    try:
        os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        raise cannot_write(path, e) from None


def run(args, out, err) -> int:
    page = args.out if args.out is not None else default_page(args.trace)
    check_output_file(page, "--out")
    if os.path.exists(page) and os.path.exists(args.trace) and os.path.samefile(page, args.trace):
        raise InputError(f"--out {page} is the trace itself")
    trace = load_json(args.trace)
    check_robot_numbers(trace)
    validate_trace_shape(trace)
    try:
        text = trace_html(trace, os.path.basename(args.trace))
    except InputError:
        raise
    except MALFORMED as e:
        # What the format check let through and drawing tripped on: still the file's fault.
        raise InputError(f"malformed trace: {type(e).__name__}: {e}") from None
    write_page(page, text)
    problem = replay_problem(trace)
    if problem is not None:  # still drawn: a trace that does not reproduce is worth looking at
        print(f"verify view: warning: the trace does not replay (verify replay says so too), the page shows it as "
              f"written: {problem}", file=err)
    print(f"wrote {page}", file=out)
    return 0


def replay_problem(trace: dict) -> str | None:
    """Why ``trace`` does not replay, or None when it does."""
    try:
        replay(trace)
    except (ReplayError, InputError) as e:
        return str(e)
    except MALFORMED as e:
        return f"malformed trace: {type(e).__name__}: {e}"
    return None
