"""Compile a spec into a run plan, and run it: ``compile_spec`` then ``Experiment``."""

from __future__ import annotations

from bibikit.runtime.compile import CompileError, compile_spec
from bibikit.runtime.experiment import Experiment

__all__ = ["CompileError", "Experiment", "compile_spec"]
