"""The one exception type the model raises for bad input.

The command line turns it into exit code 2 and a one-line message, so every
message must make sense on its own, without a traceback.
"""


class InputError(ValueError):
    """A configuration, option or argument that the model cannot accept."""
