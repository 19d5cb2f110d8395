"""``verify prove``: Z3 verdicts on the paper's claims for one n (see ``proofs``); ``--cross``: cvc5 on its queries."""

from __future__ import annotations

import argparse

from model.errors import InputError
from verify.args import positive_seconds, robot_count
from verify.common import cannot_write, check_output_dir
from verify.jsonout import dumps


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "prove", help="prove or refute the paper's claims with Z3 for a fixed number of robots",
        description="For each claim, Z3 searches real positions for a counterexample: HOLDS when there is none, "
                    "REFUTED with a witness re-checked in the exact model, UNKNOWN on timeout or a witness that "
                    "fails its re-check.  With --cross cvc5, cvc5 re-decides every query Z3 decided (a split claim "
                    "case by case) from the SMT-LIB2 text --smt2 writes; per claim both answers and both solvers' "
                    "seconds (the checks alone), then every query they do not agree on, with both answers.",
        epilog="exit codes: 0 every claim HOLDS; 1 some claim is REFUTED or UNKNOWN (each line, or the JSON's "
               "\"verdict\", says which: exit 1 alone does not mean refuted); with --cross, 0 when cvc5 answers every "
               "query as Z3 did, else 1; 2 bad input; 130 interrupted.  "
               "examples: verify prove --n 4 --claim thm-main:I3:premise --json; verify prove --n 5 --cross cvc5")
    p.add_argument("--n", type=robot_count, help="number of robots (at least 2)")
    p.add_argument("--claim", action="append", metavar="ID",
                   help="claim to check (repeatable; default: all; --list shows the IDs)")
    p.add_argument("--list", action="store_true", help="list the claims with their statements and scopes, and exit")
    p.add_argument("--timeout", type=positive_seconds, default=60.0, metavar="SECONDS", help="solver time per claim (default 60)")
    p.add_argument("--smt2", metavar="DIR", help="also write every query as SMT-LIB2 into DIR")
    p.add_argument("--cross", metavar="SOLVER",
                   help="re-decide every query Z3 decided with SOLVER (cvc5) from the --smt2 text, and compare: "
                        "exit 0 when it answers every query as Z3 did, 1 when the two differ or either left one "
                        "undecided (its REFUTED is a bare sat, without a witness)")
    p.add_argument("--json", action="store_true", help="print a JSON list")
    return p


def _witness_text(w) -> str:
    if not w:
        return ""
    text = f" ticks={w['ticks']} positions={w['positions']} fractions=[{', '.join(w['fractions'])}]"
    mv = w.get("moves") or {}
    if mv.get("movers"):
        text += " moves=" + "; ".join(
            f"robot@{d['from']}->{d['to']} ({'cw' if d['direction'] > 0 else 'ccw'} {d['amount']}, target {d['target']})"
            for d in mv["movers"])
    return text


def run(args, out, err) -> int:
    from proofs import Verdict, run_claims  # z3 is imported only when proving

    if args.list:
        from proofs.registry import BY_ID, Z3_IDS
        for cid in Z3_IDS:
            print(f"{cid}: {BY_ID[cid].z3.reading}\n    scope: {BY_ID[cid].z3.scope}", file=out)
        return 0
    if args.n is None:
        raise InputError("--n is required (the number of robots)")
    if args.smt2 is not None:
        check_output_dir(args.smt2, "--smt2")
    import z3

    # Z3 catches Ctrl-C itself while it solves: it gives up that query and the run goes on with the
    # next one.  Without its handler SIGINT reaches the command line's, which ends the run.
    z3.set_param("ctrl_c", False)
    try:
        if args.cross is not None:
            return _cross(args, out)
        results = run_claims(args.n, args.claim, timeout=args.timeout, smt2_dir=args.smt2)
    except OSError as e:  # only the --smt2 files are written while proving
        raise cannot_write(e.filename or args.smt2, e) from None
    if args.json:
        print(dumps([r.to_json() for r in results]), file=out)
    else:
        for r in results:
            print(f"{r.id}  {r.verdict.word}  {r.seconds:.2f}s{_witness_text(r.witness)}  ({r.reason})", file=out)
    return 0 if all(r.verdict is Verdict.HOLDS for r in results) else 1


def _cross(args, out) -> int:
    """``--cross``: per claim both answers and both times; every query not agreed on, with both answers."""
    from proofs.cross import AGREEMENT_WORDS, cross_check
    from model.verdicts import Verdict

    results = cross_check(args.n, args.claim, timeout=args.timeout, solver=args.cross, smt2_dir=args.smt2)
    if args.json:
        print(dumps([r.to_json() for r in results]), file=out)
    else:
        w = max(len(r.id) for r in results)
        print(f"{'claim':{w}}  {'z3':7} {'seconds':>8}  {args.cross:7} {'seconds':>8}  queries  agreement", file=out)
        for r in results:
            print(f"{r.id:{w}}  {r.z3.verdict.word:7} {r.z3_seconds:8.2f}  {r.cvc5_verdict.word:7} "
                  f"{r.cvc5_seconds:8.2f}  {len(r.cases):7}  {AGREEMENT_WORDS[r.agreement]}"
                  + (f"  ({r.note})" if r.note else ""), file=out)
        for r in results:
            for c in r.cases:
                if c.agreement is not Verdict.HOLDS:
                    why = "; ".join(x for x in (r.z3.reason if c.z3 is Verdict.UNKNOWN else "", c.cvc5.reason) if x)
                    print(f"{AGREEMENT_WORDS[c.agreement]}: {r.id} {c.file}: z3 {c.z3.word}, "
                          f"{args.cross} {c.cvc5.verdict.word}" + (f" ({why})" if why else ""), file=out)
        cases = [c for r in results for c in r.cases]
        bad = sum(c.agreement is Verdict.REFUTED for c in cases)
        undecided = sum(c.agreement is Verdict.UNKNOWN for c in cases)
        unchecked = sum(not r.cases for r in results)
        parts = [f"DISAGREEMENT on {bad} queries"] * bool(bad) + [f"{undecided} queries undecided"] * bool(undecided) \
            + [f"{unchecked} claims without a query"] * bool(unchecked)
        verdict = ", ".join(parts) or f"{args.cross} agrees with z3 on every query"
        print(f"{len(results)} claims, {len(cases)} queries: z3 {sum(r.z3_seconds for r in results):.2f} s, "
              f"{args.cross} {sum(r.cvc5_seconds for r in results):.2f} s; {verdict}", file=out)
    return 0 if all(r.agreement is Verdict.HOLDS for r in results) else 1
