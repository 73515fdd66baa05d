"""Brain engines: the spiking network of a spec, on the built-in engine or on NEST.

``get_engine(name)`` returns the engine class registered under ``name``. Everything here is
imported lazily (module ``__getattr__``), so importing the package imports neither numpy nor
the engines; NEST and numba are imported only when an engine that needs them is built. The
models the engines know are data in ``bibikit.catalogue``, below this package, so the spec
validator reads them without importing any engine.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from bibikit.brain.engine import Engine, EngineOptions, SpikeBatch

ENGINE_MODULES: dict[str, tuple[str, str]] = {
    "numpy": ("bibikit.brain.numpy_engine", "NumpyEngine"),
    "nest": ("bibikit.brain.nest_engine", "NestEngine"),
}
"""Where each engine class lives, by the name a spec or ``--engine`` uses."""

_LAZY: dict[str, tuple[str, str]] = {
    "Engine": ("bibikit.brain.engine", "Engine"),
    "EngineOptions": ("bibikit.brain.engine", "EngineOptions"),
    "SpikeBatch": ("bibikit.brain.engine", "SpikeBatch"),
}


def get_engine(name: str) -> type[Engine]:
    """The engine class called ``name``; a UserError lists the valid names otherwise."""
    if name not in ENGINE_MODULES:
        from bibikit.errors import UserError

        raise UserError(
            f"unknown brain engine '{name}'", hint=f"valid: {', '.join(ENGINE_MODULES)}"
        )
    module, attribute = ENGINE_MODULES[name]
    return getattr(import_module(module), attribute)


def __getattr__(name: str) -> Any:
    """``ENGINES`` (engine classes by name) and the engine-side names, imported on first use."""
    if name == "ENGINES":
        return {engine: get_engine(engine) for engine in ENGINE_MODULES}
    if name in _LAZY:
        module, attribute = _LAZY[name]
        return getattr(import_module(module), attribute)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["ENGINES", "ENGINE_MODULES", "Engine", "EngineOptions", "SpikeBatch", "get_engine"]
