"""Running a brain script: its module namespace, the import names it gets, and errors that
name its file and line.

A brain script is Python from an untrusted spec, so it runs only at ``bibikit run`` (validate
parses it with :mod:`.scan`), in the run's :class:`~bibikit.sandbox.Sandbox`: restricted by
default, within the load budget. :func:`script_globals` is the one place that builds what the
script sees — its globals and the ``__import__`` that resolves the NRP's import names
(``hbp_nrp_cle.brainsim.simulator``, ``pyNN.nest``) to the backend.
"""

from __future__ import annotations

import types
from collections.abc import Callable, Mapping
from functools import partial
from typing import Any

from bibikit.brainscript.errors import BrainScriptError
from bibikit.errors import UserError
from bibikit.sandbox import (
    TRUST_HINT,
    Facade,
    Lazy,
    LimitExceeded,
    Refused,
    Sandbox,
    failing_line,
    located_call,
)
from bibikit.sandbox.facades import library_modules, numpy_module

Provider = Callable[[], types.ModuleType]
"""Makes (or imports) a module the first time a script imports it."""

NOT_FOR_BRAINS = ("hbp_nrp_cle",)
"""Packages whose other modules (the TF framework, ROS adapters) brain scripts do not get:
they import as :class:`Unavailable` modules."""


class Overlay(types.ModuleType):
    """A package as a script sees it: some attributes replaced, the rest the real one's."""

    def __init__(self, name: str, base: types.ModuleType | None = None, **attributes: Any):
        super().__init__(name)
        self.__dict__["_base"] = base
        self.__dict__.update(attributes)

    def __getattr__(self, name: str) -> Any:
        base = self.__dict__["_base"]
        if base is None:
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        return getattr(base, name)  # also __version__, which NRP scripts check


class Unavailable(types.ModuleType):
    """An NRP module brain scripts do not get (the TF framework): importing it works, as NRP
    brains import it without using it; using it is a BrainScriptError."""

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        raise BrainScriptError(
            f"a brain script uses {self.__name__}.{name}, which bibikit gives transfer "
            "functions, not brain scripts",
            hint="brain scripts import hbp_nrp_cle.brainsim.simulator (or pyNN.nest)",
        )


def script_globals(filename: str, modules: Mapping[str, Provider], sandbox: Sandbox,
                   refuse: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The globals a brain script runs in: a fresh module namespace whose imports resolve
    ``modules`` (name → provider) and refuse ``refuse`` (name → message), made by the run's
    sandbox (restricted, the default, or trusted)."""
    provided: dict[str, Any] = {name: Lazy(make) for name, make in modules.items()}
    provided.update({name: Lazy(partial(_refused, message))
                     for name, message in (refuse or {}).items()})
    if sandbox.restricted:
        provided = {**script_libraries(), **provided}
    return sandbox.namespace(filename, {}, provided, what="a brain script",
                             module_name="__brain__", stand_ins=NOT_FOR_BRAINS,
                             missing=_unavailable)


def _unavailable(name: str, leaf_wanted: bool,
                 resolve: Callable[[str], Any]) -> types.ModuleType:
    """An :class:`Unavailable` module; for ``import a.b``, ``a`` leading to it."""
    module: types.ModuleType = Unavailable(name)
    if leaf_wanted:
        return module
    parts = name.split(".")
    for i in range(len(parts) - 1, 0, -1):
        prefix = ".".join(parts[:i])
        module = Overlay(prefix, resolve(prefix), **{parts[i]: module})
    return module


def script_libraries() -> dict[str, Any]:
    """numpy, ``random``, cv2, ``logging`` and ``pkg_resources`` as a restricted brain script
    gets them (a trusted one imports the real ones)."""
    import random

    import numpy as np

    numpy_random = Facade("numpy.random", base=np.random)
    return {**library_modules(restricted=True), "random": Facade("random", base=random),
            "numpy": numpy_module(numpy_random, restricted=True), "numpy.random": numpy_random}


def _refused(message: str) -> types.ModuleType:
    raise BrainScriptError(message)


def execute(source: str, filename: str, namespace: dict[str, Any], sandbox: Sandbox) -> None:
    """Run ``source`` in ``namespace`` within the sandbox's load budget; a failure becomes a
    BrainScriptError naming the script's line (KeyboardInterrupt passes through)."""
    sandbox.load(source, filename, namespace, fail=BrainScriptError,
                 locate=partial(located, filename=filename))


def call(function: Callable[[], Any], filename: str, sandbox: Sandbox) -> Any:
    """Call a function the script defined (``create_brain``), locating its errors."""
    return located_call(partial(located, filename=filename), sandbox.call_at_load, function)


def located(error: BaseException, filename: str) -> BrainScriptError:
    """``error`` as a BrainScriptError prefixed with the script's file and innermost line."""
    line = failing_line(error, filename)
    place = f"{filename}:{line}" if line else filename
    if isinstance(error, UserError):
        message = error.message
        if message.startswith(f"{filename}:"):  # located already (a nested build step)
            return BrainScriptError(message, hint=error.hint)
        return BrainScriptError(f"{place}: {message}", hint=error.hint)
    if isinstance(error, (Refused, LimitExceeded)):
        return BrainScriptError(f"{place}: {error}", hint=hint_for(error))
    text = str(error) or type(error).__name__
    return BrainScriptError(f"{place}: {type(error).__name__}: {text}")


def hint_for(error: BaseException) -> str:
    """How to lift a refusal or a limit."""
    return error.hint if isinstance(error, LimitExceeded) else TRUST_HINT
