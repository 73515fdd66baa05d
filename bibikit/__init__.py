"""bibikit: declarative, fast and reproducible embodied spiking-network experiments.

The Python API (docs/python.md)::

    import bibikit
    spec = bibikit.load("specs/pid_balancer/pid_balancer.yaml")   # bibikit.SpecError if invalid
    with bibikit.Experiment(spec, seed=1) as experiment:
        summary = experiment.run(duration=5.0)                    # a RunSummary
    recording = bibikit.open_recording(summary.recording)         # pandas tables, a Neo block

Names are imported on first use, so ``import bibikit`` (and ``bibikit validate``) stays light.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

__version__ = "0.3.0.dev0"

_PUBLIC: dict[str, str] = {
    "load": "bibikit.spec",
    "validate": "bibikit.spec",
    "Spec": "bibikit.spec",
    "SpecError": "bibikit.spec",
    "UserError": "bibikit.errors",
    "Experiment": "bibikit.runtime",
    "Observation": "bibikit.runtime",
    "RunSummary": "bibikit.runtime",
    "open_recording": "bibikit.record.recording",
    "Recording": "bibikit.record.recording",
    "Limits": "bibikit.sandbox",
}


def __getattr__(name: str) -> Any:
    """The public names, imported from their modules on first use."""
    if name in _PUBLIC:
        return getattr(import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'bibikit' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_PUBLIC])


__all__ = ["__version__", *_PUBLIC]
