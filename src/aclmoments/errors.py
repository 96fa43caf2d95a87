"""The error class of expected input problems.

An :class:`InputError` is a problem of the user's input (a malformed file, a value outside the
physically possible, a case-sheet entry that does not fit the file), not of the code. The
workflow scripts report it as one line naming the case, the file and the line, frame or column,
without a Python traceback (:func:`aclmoments.runlog.configure`), and exit with status 1.
"""

from __future__ import annotations


class InputError(ValueError):
    """A problem of the input; the message names the file and the line, frame or column."""


class NoContactError(InputError):
    """No initial contact of the injured foot: the stages after the GRF cannot run."""
