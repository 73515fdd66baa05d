"""Typed errors the library raises for users' mistakes and failed runs.

The library never prints or exits; the CLI boundary (``bibikit.cli``) renders a
:class:`UserError` without a traceback and maps it to an exit code (``--debug`` shows one).
"""

from __future__ import annotations


class UserError(Exception):
    """A mistake in the user's input or environment, shown as a message, never a traceback.

    Args:
        message: what went wrong, naming the file, field or object concerned.
        hint: what would be valid, or how to fix it.
        exit_code: the CLI exit code (1 invalid input or failed run, 2 usage).
    """

    exit_code: int = 1

    def __init__(self, message: str, *, hint: str | None = None, exit_code: int | None = None):
        super().__init__(message)
        self.message = message
        self.hint = hint
        if exit_code is not None:
            self.exit_code = exit_code

    def render(self) -> str:
        """The text the CLI prints on stderr."""
        text = f"error: {self.message}"
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


class MissingDependency(UserError):
    """An optional dependency is not installed; the hint names the extra to install."""

    exit_code = 1
