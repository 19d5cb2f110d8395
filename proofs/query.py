"""A claim's Z3 query, and the table of query builders that ``proofs.runner`` runs.

A ``Query`` is the NEGATION of a claim for one n: unsat -> PROVED; sat -> a
counterexample, re-checked in model/ (``proofs.recheck``).  ``@encodes(id)``
registers a builder ``n -> Query`` in ``QUERIES``, ``JOINTS`` holds the joint
queries; the builders are in the ``proofs.claims_*`` modules, which
``proofs.claims`` loads.  Also here: the small helpers every builder uses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import z3

from proofs.encoding import value
from proofs.registry import BY_ID


@dataclass
class Query:
    """The negation of a claim as the disjunction of ``cases`` (each a list of assertions).

    ``extract(case, model)`` gives exact values; ``recheck(n, values)`` the
    model/ re-check (witness, failure or None, description).
    """

    cases: list
    extract: Callable[[int, z3.ModelRef], dict]
    recheck: Callable[[int, dict], tuple]
    premise: list | None = None  # the claim's hypothesis alone: unsat means the claim holds vacuously
    # The hypothesis split as the cases are (``single``): the premise holds iff premise + [w] does for some w.
    # Unsplit, deciding the premise of thm-main:I3:premise took most of its time at n = 7.
    premise_split: list = field(default_factory=list)
    # A weaker negation may be tried first: its unsat proves the claim, but its model may not be a
    # counterexample; then the exact query ``fallback()`` decides.
    fallback: Callable[[], "Query"] | None = None
    params: dict = field(default_factory=dict)  # solver parameters (z3.Solver.set)


def single(assertions, extract, recheck, premise=None, params=None, split=()) -> Query:
    """One case, or one per assertion of ``split`` (a disjunction that loses nothing, see
    ``claims_symmetry.symmetric_start``)."""
    cases = [assertions + [w] for w in split] if split else [assertions]
    return Query(cases, lambda case, m: extract(m), recheck, premise, params=dict(params or {}), premise_split=list(split))


@dataclass(frozen=True)
class Joint:
    """Several claims decided by one query: the disjunction of their negations.

    Unsat proves every member; any other answer says nothing about which
    member fails, so the members are then run one by one.
    """

    id: str
    members: tuple[str, ...]
    build: Callable[[int], Query]


QUERIES: dict[str, Callable[[int], Query]] = {}
JOINTS: dict[str, Joint] = {}


def encodes(claim_id: str):
    """Register the decorated function as the query builder of a claim of ``proofs.registry``."""
    def deco(fn):
        if BY_ID.get(claim_id) is None or BY_ID[claim_id].z3_query != claim_id:
            raise AssertionError(f"{claim_id} is not a claim the registry has Z3 decide by its own query")
        QUERIES[claim_id] = fn
        return fn
    return deco


def joint(joint_id: str, members: tuple[str, ...], build: Callable[[int], Query]) -> Joint:
    """Register a joint query of ``members`` (claims with queries of their own)."""
    JOINTS[joint_id] = Joint(joint_id, members, build)
    return JOINTS[joint_id]


def positions(S, m) -> list:
    """The exact positions of configuration ``S`` (``encoding.start``) in model ``m``."""
    return [value(m, x) for x in S.p]


def absolute(e):
    """|e| as a Z3 term."""
    return z3.If(e >= 0, e, -e)
