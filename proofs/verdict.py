"""Outcome of one claim for one n."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any


class Verdict(enum.Enum):
    PROVED = "PROVED"        # the negation is unsat
    REFUTED = "REFUTED"      # a model of the negation, re-checked in model/
    UNKNOWN = "UNKNOWN"      # timeout, solver unknown, or a witness that failed the re-check

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class ClaimResult:
    """``witness`` is None or {"ticks": m, "positions": [...], "fractions": ["a/b", ...], "moves": {...}, "detail": {...}}."""

    id: str
    n: int
    verdict: Verdict
    seconds: float
    witness: dict | None
    reason: str
    statistics: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict:
        return {"id": self.id, "n": self.n, "verdict": self.verdict.value, "seconds": round(self.seconds, 3),
                "witness": self.witness, "reason": self.reason}
