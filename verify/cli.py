"""Entry point: ``verify COMMAND ...``.

Every command is ``run(args, out, err) -> int`` in its own module, so tests
call it with in-memory streams.  Exit codes: 0 all good, 1 a property or claim
failed (or a trace did not reproduce), 2 bad usage or input.  Bad input is
one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence, TextIO

from model.errors import InputError
from verify import __version__

COMMANDS = ("classify", "explore", "replay", "prove", "check", "export_promela", "crosscheck")


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse would print usage and exit; we want one line and exit 2
        raise UsageError(f"{self.prog}: error: {message}")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="verify", description="Model checking and Z3 proofs for the min-sum uniform coverage paper.")
    p.add_argument("--version", action="version", version=f"minsum-verify {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    import importlib

    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"verify.cmd_{name}")
        except ModuleNotFoundError as e:
            if e.name == f"verify.cmd_{name}":
                continue
            raise
        sp = mod.add_parser(sub)
        sp.set_defaults(_run=mod.run)
    return p


def main(argv: Sequence[str] | None = None, out: TextIO | None = None, err: TextIO | None = None) -> int:
    out = sys.stdout if out is None else out
    err = sys.stderr if err is None else err
    parser = build_parser()
    try:
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    except UsageError as e:
        print(str(e), file=err)
        return 2
    except SystemExit as e:  # --help / --version
        return int(e.code or 0)
    try:
        return args._run(args, out, err)
    except InputError as e:
        print(f"verify {args.command}: error: {e}", file=err)
        return 2
    except KeyboardInterrupt:
        print(f"verify {args.command}: interrupted", file=err)
        return 130


if __name__ == "__main__":
    sys.exit(main())
