"""Running NRP-core's Python files and calling what they define, with errors that name the
file and line (a traceback only with ``--debug``), in the run's sandbox."""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

from bibikit.errors import UserError
from bibikit.sandbox import (
    TRUST_HINT,
    LimitExceeded,
    Refused,
    Sandbox,
    failing_line,
    located_call,
)


class ScriptError(UserError):
    """NRP-core Python of the spec failed (the message names the file and line)."""


def located(error: BaseException, filename: str, doing: str) -> ScriptError:
    """``error`` as a ScriptError at the innermost line of ``filename`` it passed through."""
    line = failing_line(error, filename)
    place = f"{filename}:{line}" if line else filename
    if isinstance(error, UserError):
        message = error.message
        if message.startswith(f"{filename}:"):
            return ScriptError(message, hint=error.hint)
        return ScriptError(f"{place}: {doing}: {message}", hint=error.hint)
    hint = error.hint if isinstance(error, LimitExceeded) else (
        TRUST_HINT if isinstance(error, Refused) else None)
    text = str(error) or type(error).__name__
    return ScriptError(f"{place}: {doing}: {type(error).__name__}: {text}", hint=hint)


def run_file(sandbox: Sandbox, source: str, filename: str, namespace: dict[str, Any],
             extra_imports: tuple[str, ...] = ()) -> None:
    """Compile and run a file's top level in ``namespace`` (within the load budget)."""
    sandbox.load(source, filename, namespace, fail=ScriptError,
                 locate=partial(located, filename=filename, doing="while loading"),
                 extra_imports=extra_imports)


def call(sandbox: Sandbox, function: Callable[..., Any], filename: str, doing: str,
         *args: Any, at_load: bool = False, **kwargs: Any) -> Any:
    """Call something the file defined, within the call budget (``at_load``: the load
    budget, for a one-off build such as an engine's ``initialize``)."""
    run = sandbox.call_at_load if at_load else sandbox.call
    return located_call(partial(located, filename=filename, doing=doing), run, function,
                        *args, **kwargs)
