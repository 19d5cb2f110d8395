"""Seconds per Z3 claim for n = 3..8 (a script, not a test).

    python bench/bench_z3.py                              # every claim, n = 3..8
    python bench/bench_z3.py --n 7 --n 8 --claim r-2:value --timeout 120

One row per claim, one column per n: the seconds ``verify prove`` reports for
the claim (query building, solving, tidying the witness, the vacuity check)
and its verdict (P proved, R refuted, ? unknown); then, per n, the slowest
claim and the total.  Claims run one after another in this process, each
with the same per-claim timeout as ``verify prove`` (default 60 s), so an
UNKNOWN row shows about the timeout.  On a shared machine run it under
``nice``; the numbers are wall time.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from model.verdicts import Verdict  # noqa: E402
from proofs.registry import Z3_IDS  # noqa: E402
from proofs.runner import run_claim  # noqa: E402

MARK = {Verdict.HOLDS: "P", Verdict.REFUTED: "R", Verdict.UNKNOWN: "?"}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, action="append", help="number of robots (repeatable; default 3..8)")
    ap.add_argument("--claim", action="append", help="claim id (repeatable; default: every Z3 claim)")
    ap.add_argument("--timeout", type=float, default=60, help="solver time per claim (default 60)")
    args = ap.parse_args(argv)
    ns = args.n or list(range(3, 9))
    ids = args.claim or list(Z3_IDS)
    unknown = sorted(set(ids) - set(Z3_IDS))
    if unknown:
        ap.error(f"unknown claim(s) {', '.join(unknown)}")
    width = max(len(c) for c in ids)
    print(f"{'claim':{width}}" + "".join(f"  {'n=' + str(n):>9}" for n in ns), flush=True)
    table: dict[int, dict[str, float]] = {n: {} for n in ns}
    t0 = time.perf_counter()
    for cid in ids:
        cells = []
        for n in ns:
            r = run_claim(cid, n, timeout=args.timeout)
            table[n][cid] = r.seconds
            cells.append(f"  {r.seconds:8.2f}{MARK[r.verdict]}")
        print(f"{cid:{width}}" + "".join(cells), flush=True)
    print()
    for n in ns:
        worst = max(table[n], key=table[n].get)
        print(f"n={n}: slowest {worst} ({table[n][worst]:.2f} s), total {sum(table[n].values()):.1f} s")
    print(f"wall time {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
