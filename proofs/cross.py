"""cvc5 re-decides every query Z3 decided for ``verify prove`` (issue 28), from the SMT-LIB2 of ``--smt2``.

``cross_check(n, claim_ids, timeout)`` runs ``proofs.runner.run_claim`` for each claim with a private
``smt2_dir``, so the texts are exactly the files ``verify prove --smt2`` writes (one per case of a split
query), and hands each file to cvc5 through its own SMT-LIB2 parser (``cvc5.InputParser``).

What Z3 answered on each file follows from the runner's loop, which writes a case's file just before it
solves it and stops at the first case that is not unsat: every file but the last was unsat; the last is
unsat for a PROVED claim, sat for a REFUTED one (and for an UNKNOWN one whose witness failed its
re-check), and otherwise counted undecided (the result does not say whether Z3's time ran out on that
case or just after it).  Later cases of a refuted claim were never decided by Z3 and are not re-decided;
nor is the vacuity check of a hypothesis, which ``--smt2`` does not write and which decides no verdict.
The runner reports its solver time per claim, not per case, so Z3's seconds are per claim only
(``solve_seconds``: the checks alone, without building the query or tidying a witness).

Per case, an answer is a ``Verdict`` of the claim in that case: HOLDS (the negation is unsat), REFUTED
(sat; cvc5's is a bare sat, without a witness or its re-check) or UNKNOWN.  The agreement of the two is a
``Verdict`` too, of the statement "cvc5 answers as Z3 did": HOLDS when both decided alike, REFUTED when
they decided opposite ways, UNKNOWN when either did not decide.  A claim's agreement combines its cases'
(``model.verdicts.combine``).

Two constructs of Z3's printer are not SMT-LIB 2.6, and cvc5 rejects them: pseudo-Boolean constraints
(``((_ pbeq k c1 .. cn) b1 .. bn)``, and ``pble``, ``pbge``, ``at-most``, ``at-least``) and the empty
``or`` / ``and``, printed as the bare symbols.  ``standard_smt2`` rewrites exactly these, each into the
standard term of the same meaning (a sum of ``(ite b c 0)`` compared with k; ``false`` / ``true``), and
leaves every other character of the text as it is.  The files declare no logic; their terms are linear
arithmetic over reals and integers without quantifiers, so cvc5 is given ``QF_LIRA`` (at n = 6 about
four times faster than ``ALL`` on l-3, its slowest query).  Z3's own
``set-option :smt.*`` lines reach cvc5, which answers "unsupported" to them and goes on.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
import time
from dataclasses import dataclass
from typing import Callable

from model.errors import InputError
from model.verdicts import Verdict, combine
from proofs.registry import Z3_IDS
from proofs.runner import _smt2_name, _z3_claim, run_claim
from proofs.verdict import ClaimResult

CVC5 = "cvc5"
LOGIC = "QF_LIRA"

# how the command line writes an agreement
AGREEMENT_WORDS = {Verdict.HOLDS: "agree", Verdict.REFUTED: "DISAGREE", Verdict.UNKNOWN: "undecided"}


@dataclass(frozen=True)
class Decision:
    """One solver's answer on one query: the claim's verdict in that case, and why it is UNKNOWN."""

    verdict: Verdict
    seconds: float  # solving alone, as Z3's ``solve_seconds``
    reason: str = ""
    parse_seconds: float = 0.0  # rewriting and parsing the text


@dataclass(frozen=True)
class CaseCheck:
    """One query (one case of a split claim): Z3's answer, cvc5's, and whether they agree."""

    case: int | None  # None: the claim is one unsplit query
    file: str  # its name as ``--smt2`` writes it
    z3: Verdict
    cvc5: Decision

    @property
    def agreement(self) -> Verdict:
        return agreement(self.z3, self.cvc5.verdict)

    def to_json(self) -> dict:
        return {"case": self.case, "file": self.file, "z3": self.z3.word, "cvc5": self.cvc5.verdict.word,
                "cvc5_seconds": round(self.cvc5.seconds, 3), "cvc5_parse_seconds": round(self.cvc5.parse_seconds, 3),
                "cvc5_reason": self.cvc5.reason,
                "agreement": AGREEMENT_WORDS[self.agreement]}


@dataclass(frozen=True)
class CrossResult:
    """One claim: Z3's result as ``verify prove`` reports it, and cvc5 on every query Z3 decided."""

    z3: ClaimResult
    cases: tuple[CaseCheck, ...]
    note: str = ""  # why there are no cases to compare, if so

    @property
    def id(self) -> str:
        return self.z3.id

    @property
    def z3_seconds(self) -> float:
        return float(self.z3.statistics.get("solve_seconds", self.z3.seconds))

    @property
    def cvc5_seconds(self) -> float:
        return sum(c.cvc5.seconds for c in self.cases)

    @property
    def cvc5_verdict(self) -> Verdict:
        """The claim by cvc5's answers: REFUTED at a sat case, HOLDS when every query is unsat."""
        vs = [c.cvc5.verdict for c in self.cases]
        if Verdict.REFUTED in vs:
            return Verdict.REFUTED
        if not vs or Verdict.UNKNOWN in vs or len(vs) < self.z3.statistics.get("cases", 1):
            return Verdict.UNKNOWN
        return Verdict.HOLDS

    @property
    def agreement(self) -> Verdict:
        return combine(c.agreement for c in self.cases)

    def to_json(self) -> dict:
        return {"id": self.id, "n": self.z3.n, "z3": self.z3.verdict.word, "z3_reason": self.z3.reason,
                "cvc5": self.cvc5_verdict.word,
                "z3_seconds": round(self.z3_seconds, 3), "cvc5_seconds": round(self.cvc5_seconds, 3),
                "agreement": AGREEMENT_WORDS[self.agreement], "note": self.note,
                "cases": [c.to_json() for c in self.cases]}


def agreement(a: Verdict, b: Verdict) -> Verdict:
    if Verdict.UNKNOWN in (a, b):
        return Verdict.UNKNOWN
    return Verdict.HOLDS if a is b else Verdict.REFUTED


# ---- Z3's printer -> SMT-LIB 2.6 -------------------------------------------------------------------

_TOKEN = re.compile(r'\s+|;[^\n]*|\(|\)|\|[^|]*\||"(?:[^"]|"")*"|[^\s()|";]+')
_PB = {"pbeq": "=", "pble": "<=", "pbge": ">=", "at-most": "<=", "at-least": ">="}
_EMPTY = {"or": "false", "and": "true"}
# a filter only: whatever it lets through is parsed, so it may match too much but never too little
_NEEDS_REWRITE = re.compile(r"\(_ (?:pbeq|pble|pbge|at-most|at-least)\b|(?<=\s)(?:or|and)(?=[\s)])")


def standard_smt2(text: str) -> str:
    """``text`` with Z3's pseudo-Boolean terms and empty ``or`` / ``and`` in standard SMT-LIB 2.6 (module doc)."""
    if not _NEEDS_REWRITE.search(text):
        return text
    # A list is [tokens...], each token a string (whitespace kept) or a closed list; no recursion, as
    # Z3's lets nest hundreds deep.
    stack: list[list] = [[]]
    at = 0
    for m in _TOKEN.finditer(text):
        if m.start() != at:  # an unterminated |symbol| or "string": nothing may be dropped
            raise ValueError(f"cannot read the SMT-LIB2 text at character {at}")
        tok, at = m.group(), m.end()
        if tok == "(":
            stack.append(["("])
        elif tok == ")":
            if len(stack) == 1:
                raise ValueError("unbalanced parentheses")
            node = stack.pop()
            node.append(")")
            stack[-1].append(_rewrite(node))
        else:
            stack[-1].append(tok)
    if at != len(text):
        raise ValueError(f"cannot read the SMT-LIB2 text at character {at}")
    if len(stack) != 1:
        raise ValueError("unbalanced parentheses")
    return _render(stack[0])


def _is_word(t) -> bool:
    """A list or a token other than whitespace and comments."""
    return not isinstance(t, str) or bool(t.strip()) and not t.startswith(";")


def _words(node: list) -> list:
    """The elements of a list node, without its parentheses."""
    return [t for t in node[1:-1] if _is_word(t)]


def _num(p: str) -> str:
    """A numeral of Z3's index as an SMT-LIB term (a negative one is ``(- k)``)."""
    return f"(- {p[1:]})" if p.startswith("-") else p


def _rewrite(node: list):
    """A closed list with its arguments already rewritten: itself, or its standard form."""
    head_at = next((i for i, t in enumerate(node[1:-1], 1) if _is_word(t)), None)
    for i in range(head_at + 1 if head_at else len(node), len(node) - 1):
        if isinstance(node[i], str) and node[i] in _EMPTY:  # (assert or), (and x or)
            node[i] = _EMPTY[node[i]]
    words = _words(node)
    head = words[0] if words else None
    if isinstance(head, list):
        index = _words(head)
        if len(index) >= 2 and index[0] == "_" and isinstance(index[1], str) and index[1] in _PB:
            op, params, args = index[1], index[2:], words[1:]
            if not params or not all(isinstance(p, str) for p in params):
                raise ValueError(f"malformed {op} term")
            k, coefs = params[0], (params[1:] if op.startswith("pb") else ["1"] * len(args))
            if len(coefs) != len(args):
                raise ValueError(f"malformed {op} term")
            terms = [f"(ite {_render(a)} {_num(c)} 0)" for a, c in zip(args, coefs)]
            total = "0" if not terms else terms[0] if len(terms) == 1 else f"(+ {' '.join(terms)})"
            return f"({_PB[op]} {total} {_num(k)})"
    return node


def _render(node) -> str:
    out: list[str] = []
    todo = [node]
    while todo:
        x = todo.pop()
        if isinstance(x, str):
            out.append(x)
        else:
            todo.extend(reversed(x))
    return "".join(out)


# ---- cvc5 ----------------------------------------------------------------------------------------------

def decide_cvc5(text: str, seconds: float, name: str = "query.smt2") -> Decision:
    """cvc5's answer on one SMT-LIB2 text (a negation: unsat is HOLDS), in at most ``seconds``."""
    import cvc5  # only when cross-checking

    t0 = time.perf_counter()
    solving = 0.0
    try:
        tm = cvc5.TermManager()
        solver = cvc5.Solver(tm)
        solver.setOption("tlimit-per", str(max(1, int(seconds * 1000))))
        solver.setLogic(LOGIC)
        sm = cvc5.SymbolManager(tm)
        parser = cvc5.InputParser(solver, sm)
        parser.setStringInput(cvc5.InputLanguage.SMT_LIB_2_6, standard_smt2(text), name)
        result = None
        while True:
            cmd = parser.nextCommand()
            if cmd.isNull():
                break
            if cmd.getCommandName() != "check-sat":
                cmd.invoke(solver, sm)
            elif result is not None:
                raise ValueError("more than one check-sat")
            else:
                t1 = time.perf_counter()
                result = solver.checkSat()
                solving = time.perf_counter() - t1
    except (RuntimeError, ValueError) as e:  # cvc5's parse and API errors are RuntimeError, the text's own ValueError
        why = f"cvc5 error: {str(e).strip()}" if isinstance(e, RuntimeError) else str(e)
        return Decision(Verdict.UNKNOWN, solving, why, time.perf_counter() - t0 - solving)
    parsing = time.perf_counter() - t0 - solving
    if result is None:
        return Decision(Verdict.UNKNOWN, solving, "no check-sat", parsing)
    if result.isUnsat():
        return Decision(Verdict.HOLDS, solving, "", parsing)
    if result.isSat():
        return Decision(Verdict.REFUTED, solving, "", parsing)
    why = result.getUnknownExplanation()
    return Decision(Verdict.UNKNOWN, solving, f"cvc5: {getattr(why, 'name', str(why)).lower()}", parsing)


# ---- the cross-check -----------------------------------------------------------------------------------

def _z3_answers(r: ClaimResult, files: int) -> list[Verdict]:
    """Z3's answer on each file the runner wrote, in order (module doc)."""
    if files == 0:
        return []
    if r.verdict is Verdict.UNKNOWN:
        last = Verdict.REFUTED if r.examples else Verdict.UNKNOWN
    else:
        last = r.verdict
    return [Verdict.HOLDS] * (files - 1) + [last]


def _cross_claim(claim_id: str, n: int, timeout: float, decide, smt2_dir: str | None, z3_run) -> CrossResult:
    with tempfile.TemporaryDirectory(prefix="minsum-cross-") as tmp:
        r = z3_run(claim_id, n, timeout=timeout, smt2_dir=tmp)
        cases = int(r.statistics.get("cases", 1))
        names = []  # the runner writes cases in order and stops at the first it does not find unsat
        for i in range(cases):
            nm = _smt2_name(claim_id, n, i if cases > 1 else None)
            if not os.path.exists(os.path.join(tmp, nm)):
                break
            names.append(nm)
        if smt2_dir is not None:
            os.makedirs(smt2_dir, exist_ok=True)
            for nm in names:
                shutil.copyfile(os.path.join(tmp, nm), os.path.join(smt2_dir, nm))
        if r.statistics.get("weaker_query_model_rejected"):
            # the exact query's files replaced the weaker one's under the same names: which is which is lost
            return CrossResult(r, (), "not cross-checked: the exact query was run after the weaker one's model "
                                      "was rejected, over the same file names")
        texts = []
        for nm in names:
            with open(os.path.join(tmp, nm), encoding="utf-8") as fh:
                texts.append(fh.read())
    checks, t0 = [], time.perf_counter()
    for idx, (nm, text, z3_answer) in enumerate(zip(names, texts, _z3_answers(r, len(names)))):
        # cvc5 gets what Z3 got: ``timeout`` seconds for the claim, shared by its cases in order
        left = timeout - (time.perf_counter() - t0)  # parsing counts, as building the query does for Z3
        d = decide(text, left, nm) if left > 0 else Decision(Verdict.UNKNOWN, 0.0, "timeout before this case")
        checks.append(CaseCheck(idx if cases > 1 else None, nm, z3_answer, d))
    return CrossResult(r, tuple(checks), "" if checks else "Z3 decided no query")


# the solvers ``--cross`` names, each by the function that decides one SMT-LIB2 text (looked up per call,
# so that a test can put a wrong answer in its place)
DECIDERS: dict[str, Callable[[str, float, str], Decision]] = {CVC5: decide_cvc5}


def cross_check(n: int, claim_ids=None, timeout: float = 60, solver: str = CVC5, smt2_dir: str | None = None,
                z3_run=run_claim) -> list[CrossResult]:
    """Every claim Z3 decides (or those named), in registry order, each query re-decided by ``solver``.

    ``timeout``: seconds per claim for each solver, as ``verify prove --timeout``.  ``smt2_dir``: the
    queries' files are also copied there (``--smt2``).  ``z3_run``: the runner's ``run_claim``, or a
    stand-in with its signature.
    """
    if solver not in DECIDERS:
        raise InputError(f"no cross-check with '{solver}' (known: {', '.join(DECIDERS)})")
    ids = list(Z3_IDS if claim_ids is None else claim_ids)
    for cid in ids:  # the runner's check, before any work (run_claim checks n before it solves)
        _z3_claim(cid)
    return [_cross_claim(cid, n, timeout, DECIDERS[solver], smt2_dir, z3_run) for cid in ids]
