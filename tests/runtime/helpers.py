"""Helpers for closed-loop tests: the shipped specs and short recorded runs."""

from __future__ import annotations

from pathlib import Path

from bibikit.runtime import Experiment, compile_spec
from bibikit.spec import load

SPECS = Path(__file__).resolve().parents[2] / "specs"


def run_spec(
    path: Path,
    out: Path,
    *,
    duration: float,
    seed: int | None = None,
    engine: str = "numpy",
    overrides: tuple[str, ...] = (),
) -> dict:
    """Load, compile and run a spec for ``duration`` simulated seconds; the run summary."""
    plan = compile_spec(load(path, overrides=overrides), seed=seed, duration_s=duration, entry=path)
    return Experiment(plan, out=out, engine=engine).run()


