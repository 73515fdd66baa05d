"""Running a spec's Python: the one place that compiles it, builds its namespace and calls it.

Transfer functions, brain scripts and state machines all go through a :class:`Sandbox`:
``compile`` (restricted: RestrictedPython under bibikit's policy; trusted: Python's own),
``namespace`` (the names the code gets, its ``__import__`` and builtins), ``run`` (the file's
top level, under the load budget) and ``call`` (one call of a function it defined, under the
call budget); ``load`` and :func:`located_call` do the last two for a runner whose errors
name the file and line (brain scripts, NRP-core's files). ``--trust`` and
``Experiment(trust=True)`` make a trusted sandbox; the limits apply either way.
"""

from __future__ import annotations

import builtins
from collections.abc import Callable, Mapping
from functools import partial
from types import CodeType
from typing import Any

from bibikit.sandbox.guards import restricted_builtins, star_importer
from bibikit.sandbox.imports import Importer
from bibikit.sandbox.limits import CallGuard, Limits
from bibikit.sandbox.policy import TRUST_HINT, PolicyError, compile_restricted


class Sandbox:
    """Where one run's Python from the spec executes.

    Args:
        trusted: run it with the user's full rights (``bibikit run --trust``).
        limits: the call budget, load budget and memory ceiling [:class:`Limits` defaults].
    """

    def __init__(self, *, trusted: bool = False, limits: Limits | None = None) -> None:
        self.trusted = bool(trusted)
        self.limits = limits if limits is not None else Limits()
        self.guard = CallGuard(self.limits.memory_mb)

    def trusting(self) -> Sandbox:
        """A trusted sandbox with the same limits and guard (for bibikit's own code that
        runs where a spec's would: its library of NRP brain scripts)."""
        trusted = Sandbox(trusted=True, limits=self.limits)
        trusted.guard = self.guard
        return trusted

    @property
    def restricted(self) -> bool:
        """Whether the restricted policy applies."""
        return not self.trusted

    def compile(self, source: str, filename: str, extra_imports: tuple[str, ...] = ()
                ) -> CodeType:
        """Compile ``source`` (named ``filename`` in tracebacks); ``extra_imports``: packages
        its kind of code gets from bibikit beyond the policy's list.

        Raises:
            SyntaxError: when it is not Python.
            PolicyError: when restricted and the policy refuses it.
        """
        if self.trusted:
            return compile(source, filename, "exec")
        return compile_restricted(source, filename, extra_imports)

    def namespace(self, filename: str, names: Mapping[str, Any], modules: Mapping[str, Any],
                  *, what: str = "a spec's Python", module_name: str = "__spec__",
                  stand_ins: tuple[str, ...] = (),
                  missing: Callable[[str, bool, Callable[[str], Any]], Any] | None = None,
                  extra_imports: tuple[str, ...] = (),
                  ) -> dict[str, Any]:
        """The globals a file runs in.

        Args:
            filename: the file (its ``__file__``).
            names: what the code gets without importing it (``nrp``, ``np``, ...).
            modules: import name → what ``import`` gives (see :class:`Importer`).
            what: what the code is, for messages (``a transfer function``).
            module_name: the file's ``__name__``.
            stand_ins: packages bibikit stands in for entirely (see :class:`Importer`).
            missing: what their modules that are not provided import as.
            extra_imports: packages this code may import beyond the policy's list (what
                ``modules`` provides of them).
        """
        importer = Importer(modules, restricted=self.restricted, what=what,
                            stand_ins=stand_ins, missing=missing, extra_imports=extra_imports)

        def import_(*args: Any) -> Any:  # a library maps memory that is not the code's
            return self.guard.unlimited(partial(importer, *args))

        if self.trusted:
            file_builtins = dict(vars(builtins))
            file_builtins["__import__"] = import_
        else:
            file_builtins = restricted_builtins(import_, self.guard.check)
        namespace = {"__builtins__": file_builtins, "__name__": module_name,
                     "__file__": filename, **names}
        if self.restricted:
            namespace["_import_star_"] = star_importer(namespace, import_)
        return namespace

    def load(self, source: str, filename: str, namespace: dict[str, Any], *,
             fail: Callable[..., BaseException], locate: Callable[[BaseException], BaseException],
             extra_imports: tuple[str, ...] = ()) -> None:
        """Compile ``source`` and run its top level in ``namespace`` (within the load budget),
        for a runner whose errors name the file: a syntax error or the policy's refusal is
        raised as ``fail(message[, hint=...])``, a failure of the running code as
        ``locate(failure)`` (see :func:`located_call`)."""
        try:
            code = self.compile(source, filename, extra_imports)
        except SyntaxError as error:
            raise fail(f"{filename}:{error.lineno}: syntax error: {error.msg}") from None
        except PolicyError as error:
            raise fail(str(error), hint=TRUST_HINT) from None
        located_call(locate, self.run, code, namespace)

    def begin(self) -> None:
        """The run has been built: from now on memory growth counts against the limit."""
        self.guard.rebase()

    def run(self, code: CodeType, namespace: dict[str, Any]) -> None:
        """Execute a file's top level within the load budget."""
        self.guard.call(self.limits.load_s, exec, code, namespace)

    def call(self, function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        """Call a function the code defined, within the call budget."""
        return self.guard.call(self.limits.call_s, function, *args, **kwargs)

    def call_at_load(self, function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        """Call a function that builds something once (``create_brain()``), within the load
        budget."""
        return self.guard.call(self.limits.load_s, function, *args, **kwargs)

    def describe(self) -> dict[str, Any]:
        """What the manifest records: restricted or not, and the limits."""
        return {"restricted": self.restricted, "limits": self.limits.to_dict()}


def located_call(locate: Callable[[BaseException], BaseException],
                 function: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``function(*args, **kwargs)``, whatever the spec's code it runs raises (SystemExit too:
    it is the code's) raised as ``locate(error)``, which names the file and line;
    KeyboardInterrupt passes through, as it is the user's."""
    try:
        return function(*args, **kwargs)
    except KeyboardInterrupt:
        raise
    except BaseException as error:  # noqa: BLE001
        raise locate(error) from None


def failing_line(error: BaseException, filename: str, default: int = 0) -> int:
    """The deepest line of ``filename`` in the traceback of ``error`` (``default`` if none):
    where a spec's code was when it failed or was stopped."""
    line = default
    trace = error.__traceback__
    while trace is not None:
        if trace.tb_frame.f_code.co_filename == filename:
            line = trace.tb_lineno
        trace = trace.tb_next
    return line
