"""Command line of minsum-verify: each command is a function returning an exit code."""

__version__ = "0.1.0"
