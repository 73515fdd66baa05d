"""The experiment spec: data model, NRP XML and YAML spellings, validation, diagnostics.

Public API::

    load(path, overrides=()) -> Spec       # raises SpecError(.diagnostics) on any error
    validate(path, overrides=()) -> list[Diagnostic]   # never raises for a user's mistake

Pure data: nothing heavy (pybullet, NEST, numpy, the runtime) is imported, so ``bibikit
validate`` starts fast.
"""

from __future__ import annotations

from bibikit.spec.diagnostics import Diagnostic, Location, SpecError
from bibikit.spec.loader import Spec, SpecFile, load, validate
from bibikit.spec.model import SpecModel

__all__ = [
    "Diagnostic",
    "Location",
    "Spec",
    "SpecError",
    "SpecFile",
    "SpecModel",
    "load",
    "validate",
]
