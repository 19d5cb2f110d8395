"""``verify replay``: re-execute a counterexample trace and show it step by step."""

from __future__ import annotations

import argparse
import os

from model.errors import InputError
from scheduler_explorer.codecs.trace import ReplayError, replay, state_dicts
from verify.common import check_output_file, load_json, write_json
from verify.itf import itf_trace

# What a trace that passed the format check can still trip on when it is replayed or drawn: the file's fault.
MALFORMED = (KeyError, TypeError, ValueError, IndexError, AttributeError)


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "replay", help="re-execute a counterexample trace against the model and confirm its violation",
        description="Replays a minsum-verify/trace@1 JSON file: every step must be legal, every Look must commit "
                    "to what the named algorithm really returns, and the violation must be there. "
                    "Exit 0 when the trace reproduces, 1 when it does not, 2 for an unreadable file.")
    p.add_argument("trace", help="trace JSON file")
    p.add_argument("--quiet", action="store_true", help="print only the verdict")
    p.add_argument("--itf", metavar="FILE", help="write the replayed trace as ITF (Apalache's Informal Trace Format), "
                                                 "when it reproduces")
    return p


def strip(positions, targets, ticks: int, width: int = 80) -> str:
    """One line picture of the ring (or segment): robot ids at their ticks, '*' for a pending target."""
    cells = ["."] * ticks if ticks <= width else None
    if cells is None:
        return "  ".join(f"r{i}@{p}" + (f"->{t}" if t is not None else "") for i, (p, t) in enumerate(zip(positions, targets)))
    for t in targets:
        if t is not None and 0 <= t < ticks:
            cells[t] = "*"
    for i, p in enumerate(positions):
        if 0 <= p < ticks:
            cells[p] = "X" if cells[p] not in (".", "*") else (str(i) if i < 10 else chr(ord("a") + i - 10))
    return "".join(cells)


def describe(step) -> str:
    if step is None:
        return "start"
    if step.action == "look":
        if step.target is None:
            return f"r{step.robot} looks: no move"
        return f"r{step.robot} looks: go to {step.target} {'clockwise' if step.direction == 1 else 'counter-clockwise'}"
    if step.action == "move":
        return f"r{step.robot} moves to {step.to}"
    return f"r{step.robot} is stopped"


def _whole(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def check_robot_numbers(trace) -> None:
    """InputError naming the field, where a trace's robot numbers or counts disagree with its ``n``.

    These rules tie one field to another, which the format's shape does not; replay would only meet
    them as a failed lookup deep inside (``9 is not in list``).  Fields of the wrong type are left
    to replay's check of the format, which names them.
    """
    if not isinstance(trace, dict) or not _whole(trace.get("n")):
        return
    n = trace["n"]
    robots = f"the trace has {n} robot{'s' if n != 1 else ''}" + (f" (0 to {n - 1})" if n > 1 else "")
    initial, steps, states = trace.get("initial"), trace.get("steps"), trace.get("states")
    if isinstance(initial, list) and len(initial) != n:
        raise InputError(f"initial has {len(initial)} position(s), but n is {n}")
    if isinstance(steps, list):
        for k, st in enumerate(steps):
            r = st.get("robot") if isinstance(st, dict) else None
            if _whole(r) and not 0 <= r < n:
                raise InputError(f"steps[{k}].robot is {r}, but {robots}")
    if isinstance(states, list):
        for k, robots_k in enumerate(states):
            if isinstance(robots_k, list) and len(robots_k) != n:
                raise InputError(f"states[{k}] has {len(robots_k)} robot(s), but n is {n}")
        loop = trace.get("loop_start")
        if _whole(loop) and not 0 <= loop < len(states):
            raise InputError(f"loop_start is {loop}, but the trace has {len(states)} state(s)")


def replayed_trace(trace: dict, records: list[dict]) -> dict:
    """``trace`` with the states and D* that replay computed (equal to the file's, which replay compares)."""
    return trace | {"states": [state_dicts(r["state"]) for r in records], "d_star": [r["d_star"] for r in records]}


def run(args, out, err) -> int:
    trace = load_json(args.trace)
    check_robot_numbers(trace)
    if args.itf is not None:
        check_output_file(args.itf, "--itf")
    try:
        records = replay(trace)
    except ReplayError as e:
        print(f"does not reproduce: {e}" + ("; no ITF written" if args.itf is not None else ""), file=out)
        return 1
    except InputError:
        raise
    except MALFORMED as e:
        raise InputError(f"malformed trace: {type(e).__name__}: {e}") from None
    m = int(trace["ticks"])
    if not args.quiet:
        print(f"{trace['domain']} of {m} ticks, n = {trace['n']}, {trace['scheduler']}, algorithm {trace['algorithm']}, "
              f"property {trace['property']}", file=out)
        loop = trace.get("loop_start")
        for k, rec in enumerate(records):
            s = rec["state"]
            pos = [r[0] for r in s]
            tg = [None if r[1] < 0 else r[1] for r in s]
            mark = " <- cycle starts" if loop is not None and k == loop else ""
            ds = "" if rec["d_star"] is None else f"D*={rec['d_star']:<3}"
            print(f"{k:4d} {ds:7} {strip(pos, tg, m if trace['domain'] == 'circle' else m + 1)}  {describe(rec['step'])}{mark}", file=out)
    print(f"reproduces: {trace['property']} violated: {trace['violation'].get('text', '')}", file=out)
    if args.itf is not None:
        write_json(args.itf, itf_trace(replayed_trace(trace, records), source=os.path.basename(args.trace)))
    return 0
