"""Issue 11's criteria over sweeps: a learning experiment against its controls and the PD
baseline, each seed judged on the same windows.

- the experiment passes a seed with >= 2 falls in the first 20 s, 0 falls in the last 60 s and
  a pitch RMS over the last 60 s of at most 2x the PD baseline's (same pushes, same window);
- a control fails a seed when it still falls in the last 60 s or its pitch RMS there is >= 3 deg.

Usage (each folder a ``bibikit sweep --out`` folder)::

    python -m bibikit.report.criteria --experiment sweep_exp --baseline sweep_pd \\
        --control frozen=sweep_frozen --control constant=sweep_const --motor motor \\
        --spec specs/self_balancing/self_balancing.yaml --out docs/results/criteria
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from bibikit.errors import UserError
from bibikit.record import read_manifest
from bibikit.report.metrics import metric_value
from bibikit.report.series import RunSeries, load_series

EARLY_S = 20.0
LATE_S = 60.0
MIN_EARLY_FALLS = 2
BASELINE_FACTOR = 2.0
CONTROL_RMS_RAD = math.radians(3.0)


@dataclass(frozen=True)
class Window:
    """A run on the criteria's windows.

    Args:
        falls_early: falls in the first :data:`EARLY_S` seconds.
        falls_late: falls in the last :data:`LATE_S` seconds.
        pitch_rms_late: pitch RMS over the last :data:`LATE_S` seconds (rad).
        last_fall_s: time of the last fall (s), None without falls.
    """

    falls_early: int
    falls_late: int
    pitch_rms_late: float
    last_fall_s: float | None


def windows_of(series: RunSeries) -> Window:
    """The criteria's numbers of one run."""
    end = series.duration_s
    falls = series.fall_times_s
    return Window(
        falls_early=int(metric_value(series, "falls", 0.0, EARLY_S)),
        falls_late=int(metric_value(series, "falls", end - LATE_S, math.inf)),
        pitch_rms_late=metric_value(series, "pitch_rms", end - LATE_S, math.inf),
        last_fall_s=float(falls.max()) if falls.size else None,
    )


@dataclass(frozen=True)
class SeedRow:
    """One seed of one sweep, on the criteria's windows.

    Args:
        seed: the run's seed.
        metrics: falls and RMS on the early / late windows.
        motor_hz: mean rate of each motor neuron over the late window (Hz).
        max_weight_fraction: largest final weight / its projection's Wmax (None without a spec).
    """

    seed: int
    metrics: Window
    motor_hz: tuple[float, ...]
    max_weight_fraction: float | None


def motor_rates(series: RunSeries, population: str | None, late_s: float) -> tuple[float, ...]:
    """Mean rate of every neuron of ``population`` over the last ``late_s`` seconds (Hz)."""
    if population is None or population not in series.spikes:
        return ()
    train = series.spikes[population]
    start = series.duration_s - late_s
    late = train.times_s >= start
    size = int(train.neurons.max()) + 1 if train.neurons.size else 1
    counts = np.bincount(train.neurons[late], minlength=size)
    return tuple(float(c) / late_s for c in counts)


def weight_fraction(series: RunSeries, bounds: dict[str, float]) -> float | None:
    """The largest last recorded weight as a fraction of its projection's Wmax."""
    fractions = [float(np.max(np.abs(trace.weights[-1]))) / bounds[name]
                 for name, trace in series.weights.items() if name in bounds and trace.weights.size]
    return max(fractions) if fractions else None


def sweep_rows(folder: Path, *, motor: str | None = None,
               bounds: dict[str, float] | None = None) -> list[SeedRow]:
    """One row per recording of a sweep folder, sorted by seed."""
    recordings = sorted(folder.glob("*.mcap"))
    if not recordings:
        raise UserError(f"{folder}: no .mcap recordings", hint="a bibikit sweep --out folder")
    rows = []
    for path in recordings:
        series = load_series(path)
        rows.append(SeedRow(
            seed=int(read_manifest(path)["seed"]),
            metrics=windows_of(series),
            motor_hz=motor_rates(series, motor, LATE_S),
            max_weight_fraction=weight_fraction(series, bounds or {}),
        ))
    return sorted(rows, key=lambda row: row.seed)


def experiment_passes(metrics: Window, baseline_rms: float) -> bool:
    """Learned on this seed: fell early, not late, and stood within 2x the PD's pitch RMS."""
    return (metrics.falls_early >= MIN_EARLY_FALLS and metrics.falls_late == 0
            and metrics.pitch_rms_late <= BASELINE_FACTOR * baseline_rms)


def control_fails(metrics: Window) -> bool:
    """The control does not balance: it still falls late, or wobbles by 3 degrees or more."""
    return metrics.falls_late > 0 or metrics.pitch_rms_late >= CONTROL_RMS_RAD


def _table(rows: list[SeedRow], verdict: str, judge: object) -> list[str]:
    lines = [f"| seed | falls, first {EARLY_S:g} s | falls, last {LATE_S:g} s | last fall (s) | "
             f"pitch RMS, last {LATE_S:g} s (deg) | motor rates, last {LATE_S:g} s (Hz) | "
             f"max weight / Wmax | {verdict} |",
             "|---|---|---|---|---|---|---|---|"]
    for row in rows:
        m = row.metrics
        last = "-" if m.last_fall_s is None else f"{m.last_fall_s:.1f}"
        rates = " / ".join(f"{r:.1f}" for r in row.motor_hz) or "-"
        frac = "-" if row.max_weight_fraction is None else f"{row.max_weight_fraction:.2f}"
        mark = "yes" if judge(m) else "no"  # type: ignore[operator]
        lines.append(f"| {row.seed} | {m.falls_early} | {m.falls_late} | {last} | "
                     f"{math.degrees(m.pitch_rms_late):.2f} | {rates} | {frac} | {mark} |")
    return lines


def _row_dict(row: SeedRow) -> dict[str, object]:
    values = asdict(row)
    if math.isnan(row.metrics.pitch_rms_late):
        values["metrics"]["pitch_rms_late"] = None
    return values


def report(experiment: Path | None, controls: dict[str, Path], baseline: Path | None, *,
           motor: str | None, bounds: dict[str, float]) -> tuple[str, dict[str, object]]:
    """The criteria as a Markdown page and as JSON-ready values."""
    text: list[str] = []
    data: dict[str, object] = {"early_s": EARLY_S, "late_s": LATE_S}
    baseline_rms = math.nan
    if baseline is not None:
        rows = sweep_rows(baseline)
        baseline_rms = float(np.mean([row.metrics.pitch_rms_late for row in rows]))
        data["baseline"] = {"folder": str(baseline), "pitch_rms_late_mean": baseline_rms,
                            "seeds": [_row_dict(row) for row in rows]}
        text += [f"PD baseline ({baseline.name}): pitch RMS over the last {LATE_S:g} s, mean of "
                 f"{len(rows)} seeds: {math.degrees(baseline_rms):.3f} deg; the experiment must "
                 f"stay within {BASELINE_FACTOR:g}x = "
                 f"{math.degrees(BASELINE_FACTOR * baseline_rms):.3f} deg.", ""]
    if experiment is not None:
        rows = sweep_rows(experiment, motor=motor, bounds=bounds)
        passed = sum(experiment_passes(row.metrics, baseline_rms) for row in rows)
        data["experiment"] = {"folder": str(experiment), "passed": passed,
                              "seeds": [_row_dict(row) for row in rows]}
        text += [f"**Experiment ({experiment.name}): {passed}/{len(rows)} seeds pass.**", ""]
        text += _table(rows, "passes", lambda m: experiment_passes(m, baseline_rms)) + [""]
    data["controls"] = {}
    for name, folder in controls.items():
        rows = sweep_rows(folder, motor=motor, bounds=bounds)
        failed = sum(control_fails(row.metrics) for row in rows)
        data["controls"][name] = {"folder": str(folder), "failed": failed,  # type: ignore[index]
                                  "seeds": [_row_dict(row) for row in rows]}
        text += [f"**Control {name} ({folder.name}): fails on {failed}/{len(rows)} seeds.**", ""]
        text += _table(rows, "fails", control_fails) + [""]
    return "\n".join(text), data


def _bounds(spec: Path | None) -> dict[str, float]:
    if spec is None:
        return {}
    from bibikit.spec import load

    bounds = {}
    for projection in load(spec).model.bibi.brain.projections:  # type: ignore[union-attr]
        wmax = (projection.synapse.params or {}).get("Wmax") if projection.synapse else None
        if wmax is not None:
            bounds[projection.name] = float(wmax)
    return bounds


def main(argv: Sequence[str] | None = None) -> None:
    """Print (or write) the criteria of an experiment sweep, its controls and the baseline."""
    parser = argparse.ArgumentParser(prog="python -m bibikit.report.criteria",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--experiment", type=Path, help="the learning experiment's sweep")
    parser.add_argument("--control", action="append", default=[], metavar="NAME=DIR",
                        help="a control's sweep (repeatable)")
    parser.add_argument("--baseline", type=Path, help="the PD baseline's sweep")
    parser.add_argument("--motor", help="the motor population, for its late firing rates")
    parser.add_argument("--spec", type=Path, help="the experiment spec, for the weights' Wmax")
    parser.add_argument("--out", type=Path, help="write OUT.md and OUT.json instead of printing")
    args = parser.parse_args(argv)
    controls = dict(item.split("=", 1) for item in args.control)
    text, data = report(args.experiment, {k: Path(v) for k, v in controls.items()}, args.baseline,
                        motor=args.motor, bounds=_bounds(args.spec))
    if args.out is None:
        print(text)
        return
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".md").write_text(text + "\n", encoding="utf-8")
    args.out.with_suffix(".json").write_text(json.dumps(data, indent=1, sort_keys=True) + "\n",
                                             encoding="utf-8")


if __name__ == "__main__":
    try:
        main()
    except UserError as error:  # a message, never a traceback
        raise SystemExit(error.render()) from None
