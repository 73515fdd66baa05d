"""Errors of transfer functions: bad definitions and exceptions raised while running."""

from __future__ import annotations

import traceback

from bibikit.errors import UserError


class TransferFunctionError(UserError):
    """A transfer function that cannot be loaded, or raised while running.

    The message names the TF, its file and line and, for run-time errors, the simulated time.

    Args:
        message: the full message.
        tf_name: the TF's name (its function name).
        filename: the file the TF was defined in.
        line: the line in that file (the failing line, or the ``def``).
        time_s: simulated time of the failure (s), for run-time errors.
    """

    def __init__(
        self, message: str, *, tf_name: str = "", filename: str = "", line: int = 0,
        time_s: float | None = None, hint: str | None = None,
    ) -> None:
        super().__init__(message, hint=hint)
        self.tf_name = tf_name
        self.filename = filename
        self.line = line
        self.time_s = time_s


def failing_line(error: BaseException, filename: str, default: int) -> int:
    """The deepest line of ``filename`` in the traceback of ``error`` (``default`` if none)."""
    line = default
    for frame in traceback.extract_tb(error.__traceback__):
        if frame.filename == filename and frame.lineno is not None:
            line = frame.lineno
    return line
