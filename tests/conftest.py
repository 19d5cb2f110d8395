"""Fixtures shared by the command-line tests."""

import pytest


@pytest.fixture
def no_runs(monkeypatch):
    """Every long run fails the test if it starts: bad input must be reported before it."""
    def ran(*a, **k):
        raise AssertionError("the run started before the bad input was reported")
    monkeypatch.setattr("verify.cmd_check.run_check", ran)
    monkeypatch.setattr("verify.cmd_explore.explore_start", ran)
    import proofs
    monkeypatch.setattr(proofs, "run_claims", ran)
