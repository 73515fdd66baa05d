"""Errors of transfer functions: bad definitions and exceptions raised while running."""

from __future__ import annotations

from bibikit.errors import UserError
from bibikit.sandbox import TRUST_HINT, LimitExceeded, Refused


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


def error_text(error: BaseException) -> str:
    """An error of a TF's code as its message says it: a policy refusal or a stopping limit
    as it is, any other error with its type."""
    if isinstance(error, (Refused, LimitExceeded)):
        return str(error)
    return f"{type(error).__name__}: {error}"


def hint_for(error: BaseException) -> str | None:
    """The hint that goes with an error of a TF's code (how to lift a refusal or a limit)."""
    if isinstance(error, Refused):
        return TRUST_HINT
    if isinstance(error, LimitExceeded):
        return error.hint
    return None
