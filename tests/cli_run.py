"""The command line run in memory, and the check of a refusal, shared by the CLI tests (pytest puts tests/ on
the path): ``run(*argv)`` -> (exit code, stdout, stderr); ``one_line_exit_2`` asserts exit 2, nothing on
stdout, one line on stderr naming the command, no traceback, and returns that line."""

from __future__ import annotations

import io

from verify.cli import main


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    rc = main([str(a) for a in argv], out, err)
    return rc, out.getvalue(), err.getvalue()


def one_line_exit_2(rc, out, err, fragment=""):
    assert rc == 2, (rc, out, err)
    assert out == "", out
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("verify") and "Traceback" not in err, err
    assert fragment in lines[0], (fragment, lines[0])
    return lines[0]
