"""Entry point: ``verify COMMAND ...``.

Every command is ``run(args, out, err) -> int`` in its own module, so tests
call it with in-memory streams.  Exit codes: 0 all good, 1 a property or claim
failed (or a trace did not reproduce), 2 bad usage or input.  Bad input is
one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import threading
import time
from typing import Sequence, TextIO

from model.errors import InputError
from verify import __version__

COMMANDS = ("classify", "explore", "replay", "view", "prove", "synthesize", "check", "export_promela", "crosscheck", "simulate",
            "continuous")


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse takes "-1,1,5,6" for an option: to it only a plain "-1" looks like a number.  No
        # option here starts with a digit, so every word that does is a value (positions, --ticks -5).
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message):  # argparse would print usage and exit; we want one line and exit 2
        raise UsageError(f"{self.prog}: error: {message}")


class _CommandParser(_Parser):
    """A command's parser: what it does not know is reported under its name ("verify check: ...")."""

    def parse_known_args(self, args=None, namespace=None):
        # argparse hands a command's leftovers back to the top parser, which would blame "verify:".
        namespace, extras = super().parse_known_args(args, namespace)
        if extras:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return namespace, extras


# Whatever a message quotes (a file name, a word of the command line) it stays one line: the
# characters str.splitlines breaks at are shown escaped.
_LINE_BREAKS = str.maketrans({c: repr(c)[1:-1] for c in "\n\r\v\f\x1c\x1d\x1e\x85\u2028\u2029"})


def one_line(message: str) -> str:
    return message.translate(_LINE_BREAKS)


def interrupted(command: str | None) -> str:
    """The one line an interrupted run ends with (``command`` None: before the command was known)."""
    return f"verify {command}: interrupted" if command else "verify: interrupted"


# After Ctrl-C a run normally stops by itself (KeyboardInterrupt: check ends its workers and reports
# what it finished).  But the main thread may be inside one long call that Python cannot interrupt
# (a Z3 query, numba's compiler, a big enumeration in C), where KeyboardInterrupt waits for the call.
GRACE_SECONDS = 1.5


def _stop_soon_after_sigint(command: str) -> None:
    """Ends the process (exit 130) GRACE_SECONDS after SIGINT if it has not ended by then."""
    r, w = os.pipe()
    os.set_blocking(w, False)
    # The interpreter's C-level handler writes the signal number here at once, whatever the main thread is doing.
    signal.set_wakeup_fd(w)

    def watch():
        while True:
            got = os.read(r, 64)
            if not got:
                return
            if signal.SIGINT in got:
                break
        time.sleep(GRACE_SECONDS)
        import multiprocessing

        for child in multiprocessing.active_children():
            child.kill()
        os.write(2, (interrupted(command) + "\n").encode())
        os._exit(130)

    threading.Thread(target=watch, name="sigint-deadline", daemon=True).start()


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="verify", description="Model checking and Z3 proofs for the min-sum uniform coverage paper.")
    p.add_argument("--version", action="version", version=f"minsum-verify {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_CommandParser)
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
    as_program = argv is None
    out = sys.stdout if out is None else out
    err = sys.stderr if err is None else err
    try:
        # building the parser imports every command: a Ctrl-C this early is an interrupt too
        parser = build_parser()
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    except KeyboardInterrupt:
        print(interrupted(None), file=err)
        return 130
    except UsageError as e:
        print(one_line(str(e)), file=err)
        return 2
    except SystemExit as e:  # --help / --version
        return int(e.code or 0)
    if as_program and threading.current_thread() is threading.main_thread():
        _stop_soon_after_sigint(args.command)
    try:
        return args._run(args, out, err)
    except InputError as e:
        print(one_line(f"verify {args.command}: error: {e}"), file=err)
        return 2
    except KeyboardInterrupt:
        print(interrupted(args.command), file=err)
        return 130
    except BrokenPipeError:
        # The reader went away (verify ... | head): nothing is wrong, and the interpreter's own flush
        # of stdout at exit must not fail again and print a traceback.
        if as_program:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


if __name__ == "__main__":
    sys.exit(main())
