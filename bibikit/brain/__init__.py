"""Brain engines: the spiking network of a spec, on the built-in engine or on NEST.

``get_engine(name)`` returns the engine class registered under ``name``. Importing this package
imports neither NEST nor numba: each is imported when an engine that needs it is built.
"""

from __future__ import annotations

from bibikit.brain.engine import Engine, SpikeBatch
from bibikit.brain.nest_engine import NestEngine
from bibikit.brain.numpy_engine import NumpyEngine
from bibikit.errors import UserError

ENGINES: dict[str, type[Engine]] = {"numpy": NumpyEngine, "nest": NestEngine}
"""Engine classes by the name a spec or ``--engine`` uses."""


def get_engine(name: str) -> type[Engine]:
    """The engine class called ``name``; a UserError lists the valid names otherwise."""
    if name not in ENGINES:
        raise UserError(f"unknown brain engine '{name}'", hint=f"valid: {', '.join(ENGINES)}")
    return ENGINES[name]


__all__ = ["ENGINES", "Engine", "SpikeBatch", "get_engine"]
