"""Helpers for closed-loop tests: the shipped specs and short recorded runs."""

from __future__ import annotations

from pathlib import Path

from bibikit.runtime import Experiment, RunSummary

SPECS = Path(__file__).resolve().parents[2] / "specs"


def run_spec(
    path: Path,
    out: Path,
    *,
    duration: float,
    seed: int | None = None,
    engine: str = "numpy",
    overrides: tuple[str, ...] = (),
    trust: bool = False,
) -> RunSummary:
    """Load, compile and run a spec for ``duration`` simulated seconds; the run summary."""
    with Experiment(path, seed=seed, engine=engine, out=out, duration=duration,
                    overrides=overrides, trust=trust) as experiment:
        return experiment.run()


