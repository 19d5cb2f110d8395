"""What every rendering of a run says alike: the text ledger, report.md, report.html and the JUnit XML.

``header`` is a check's scope (n, the circle and the segment, how many starts each has and how far the
run got, the semantics), its algorithm and options; ``narrate`` is a counterexample trace in words, one
line per step.  Pure functions of a ``verify.check.CheckResult`` or a ``trace@1`` dict, below every
module that renders them (``verify.report``, ``verify.html``, ``verify.junit``).
"""

from __future__ import annotations


def start_counts(res) -> dict:
    """How many starts each domain has and how many the run got through (``None``: too many to count exactly)."""
    circle = {"total": res.circle_total.exact, "classified": len(res.classifications),
              "explored": None if res.circle is None else len(res.circle.starts)}
    segment = {"total": res.segment_total.exact, "explored": None if res.segment is None else len(res.segment.starts)}
    return {"circle": circle, "segment": segment}


def _starts_text(total, counts: dict, complete: bool, skipped: bool = False) -> str:
    """``total`` (a ``verify.check.Count``) starts, and how far the run got when it did not finish."""
    if complete and counts["explored"] == counts["total"] and counts.get("classified", counts["total"]) == counts["total"]:
        return f"{total.text()} starts"
    if skipped:
        return f"{total.text()} starts, not explored"
    done = []
    if "classified" in counts and counts["classified"] != counts["total"]:
        done.append(f"{counts['classified']:,} classified")
    done.append("none explored" if not counts["explored"] else f"{counts['explored']:,} explored")
    return f"{total.text()} starts: {', '.join(done)}"


def scope_line(res) -> str:
    """n, the circle and the segment with their starts (and how far the run got), the scheduler and rigidity."""
    s = res.settings
    counts = start_counts(res)
    circle = _starts_text(res.circle_total, counts["circle"], not res.interrupted)
    segment = _starts_text(res.segment_total, counts["segment"], not res.interrupted, skipped=bool(res.segment_skipped))
    sched = f"{s.scheduler}, {'rigid' if s.rigid else f'non-rigid delta={s.delta}'}"
    return f"n = {res.n}: circle of {res.ticks} ticks ({circle}), segment [0,{res.segment_length}] ({segment}); {sched}"


def options_text(res) -> str:
    """The algorithm's interpretation options, "name=value, ..."."""
    return ", ".join(f"{k}={v}" for k, v in res.settings.algorithm.options.items())


def header(res) -> str:
    """The two lines every report of a check starts with: ``scope_line``, the algorithm, its options."""
    return f"{scope_line(res)}; algorithm {res.settings.algorithm.name}\noptions: {options_text(res)}"


def narrate(trace: dict) -> list[str]:
    """The trace in words, one line per step."""
    out = [f"start: robots at {trace['initial']} on {trace['ticks']} ticks ({trace['domain']})"]
    for k, st in enumerate(trace["steps"], 1):
        r = st["robot"]
        if st["action"] == "look":
            if st["target"] is None:
                out.append(f"{k}. r{r} looks and decides not to move")
            else:
                way = "clockwise" if st["direction"] == 1 else "counter-clockwise"
                out.append(f"{k}. r{r} looks and commits to {st['target']} ({way})")
        elif st["action"] == "move":
            out.append(f"{k}. r{r} moves one tick to {st['to']}")
        else:
            out.append(f"{k}. r{r} is stopped by the adversary")
    if trace.get("loop_start") is not None:
        out.append(f"... and from state {trace['loop_start']} the run repeats forever")
    out.append(f"violation ({trace['property']}): {trace['violation'].get('text', '')}")
    return out
