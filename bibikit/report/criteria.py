"""The learning criteria over sweeps: a learning experiment against its controls and the PD
baseline, each seed judged on the same windows (the 300 s criterion by default, the hour
criterion with ``--late 1800 --max-pinned 0.1 --min-motor-hz 5``; docs/self_balancing.md).

- the experiment passes a seed with >= 2 falls in the first 20 s, 0 falls in the last
  ``late`` seconds and a pitch RMS over them of at most 2x the PD baseline's (same pushes,
  same window); with ``--max-pinned``, no synapse at a bound of its projection for more than
  that share of the run; with ``--min-motor-hz``, every motor neuron firing at least that
  rate over the late window;
- a control fails a seed when it still falls in the late window or its pitch RMS there is
  >= 3 deg;
- a transfer run (trained weights, frozen, on other seeds) passes a seed when it never falls
  and its pitch RMS over the late window is within 2x the PD baseline's.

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
from dataclasses import asdict, dataclass, replace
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
PIN_TOLERANCE = 0.01  # a weight within this share of its range from a bound sits at it


@dataclass(frozen=True)
class Criteria:
    """What a seed is judged on.

    Args:
        late_s: the late window (s): no falls there, and the pitch RMS over it.
        max_pinned: the largest share of the run one synapse may sit at a bound (None: not
            judged).
        min_motor_hz: the least rate every motor neuron must fire at over the late window
            (None: not judged).
    """

    late_s: float = LATE_S
    max_pinned: float | None = None
    min_motor_hz: float | None = None


@dataclass(frozen=True)
class Window:
    """A run on the criteria's windows.

    Args:
        falls_early: falls in the first :data:`EARLY_S` seconds.
        falls_late: falls in the late window.
        pitch_rms_late: pitch RMS over the late window (rad).
        last_fall_s: time of the last fall (s), None without falls.
    """

    falls_early: int
    falls_late: int
    pitch_rms_late: float
    last_fall_s: float | None


def windows_of(series: RunSeries, late_s: float = LATE_S) -> Window:
    """The criteria's numbers of one run, its late window the last ``late_s`` seconds."""
    end = series.duration_s
    falls = series.fall_times_s
    return Window(
        falls_early=int(metric_value(series, "falls", 0.0, EARLY_S)),
        falls_late=int(metric_value(series, "falls", end - late_s, math.inf)),
        pitch_rms_late=metric_value(series, "pitch_rms", end - late_s, math.inf),
        last_fall_s=float(falls.max()) if falls.size else None,
    )


@dataclass(frozen=True)
class Pinning:
    """How long the synapses sat at their bounds: the largest share of the weight samples any
    one synapse spent within :data:`PIN_TOLERANCE` of its range from each bound.

    Args:
        at_max: share of the run at Wmax, of the synapse that spent longest there.
        at_min: the same at Wmin.
    """

    at_max: float
    at_min: float

    @property
    def worst(self) -> float:
        """The longest stay at either bound."""
        return max(self.at_max, self.at_min)


@dataclass(frozen=True)
class SeedRow:
    """One seed of one sweep, on the criteria's windows.

    Args:
        seed: the run's seed.
        metrics: falls and RMS on the early / late windows.
        motor_hz: mean rate of each motor neuron over the late window (Hz).
        max_weight_fraction: largest final weight / its projection's Wmax (None without a spec).
        pinning: the synapses' stays at their bounds (None without a spec or weights).
    """

    seed: int
    metrics: Window
    motor_hz: tuple[float, ...]
    max_weight_fraction: float | None
    pinning: Pinning | None = None


Bounds = dict[str, tuple[float, float]]
"""Projection name → (Wmin, Wmax)."""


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


def weight_fraction(series: RunSeries, bounds: Bounds) -> float | None:
    """The largest last recorded weight as a fraction of its projection's Wmax."""
    fractions = [float(np.max(np.abs(trace.weights[-1]))) / bounds[name][1]
                 for name, trace in series.weights.items() if name in bounds and trace.weights.size]
    return max(fractions) if fractions else None


def pinning(series: RunSeries, bounds: Bounds) -> Pinning | None:
    """How long the recorded synapses sat at their projections' bounds (None without any)."""
    at_max, at_min = [], []
    for name, trace in series.weights.items():
        if name not in bounds or not trace.weights.size:
            continue
        low, high = bounds[name]
        tolerance = PIN_TOLERANCE * (high - low)
        at_max.append(float(np.max(np.mean(trace.weights >= high - tolerance, axis=0))))
        at_min.append(float(np.max(np.mean(trace.weights <= low + tolerance, axis=0))))
    return Pinning(max(at_max), max(at_min)) if at_max else None


def sweep_rows(folder: Path, *, motor: str | None = None, bounds: Bounds | None = None,
               late_s: float = LATE_S) -> list[SeedRow]:
    """One row per recording of a sweep folder, sorted by seed."""
    recordings = sorted(folder.glob("*.mcap"))
    if not recordings:
        raise UserError(f"{folder}: no .mcap recordings", hint="a bibikit sweep --out folder")
    rows = []
    for path in recordings:
        series = load_series(path)
        rows.append(SeedRow(
            seed=int(read_manifest(path)["seed"]),
            metrics=windows_of(series, late_s),
            motor_hz=motor_rates(series, motor, late_s),
            max_weight_fraction=weight_fraction(series, bounds or {}),
            pinning=pinning(series, bounds or {}),
        ))
    return sorted(rows, key=lambda row: row.seed)


def experiment_passes(metrics: Window, baseline_rms: float) -> bool:
    """Learned on this seed: fell early, not late, and stood within 2x the PD's pitch RMS."""
    return (metrics.falls_early >= MIN_EARLY_FALLS and metrics.falls_late == 0
            and metrics.pitch_rms_late <= BASELINE_FACTOR * baseline_rms)


def row_passes(row: SeedRow, baseline_rms: float, criteria: Criteria) -> bool:
    """:func:`experiment_passes`, and the bounds and motor rates when ``criteria`` judge them
    (a run without the numbers to judge fails)."""
    if not experiment_passes(row.metrics, baseline_rms):
        return False
    if criteria.max_pinned is not None and (
            row.pinning is None or row.pinning.worst > criteria.max_pinned):
        return False
    return criteria.min_motor_hz is None or (
        bool(row.motor_hz) and min(row.motor_hz) >= criteria.min_motor_hz)


def control_fails(metrics: Window) -> bool:
    """The control does not balance: it still falls late, or wobbles by 3 degrees or more."""
    return metrics.falls_late > 0 or metrics.pitch_rms_late >= CONTROL_RMS_RAD


def transfer_passes(metrics: Window, baseline_rms: float) -> bool:
    """Frozen trained weights balance this seed: no fall at all, and within 2x the PD's RMS."""
    return (metrics.last_fall_s is None
            and metrics.pitch_rms_late <= BASELINE_FACTOR * baseline_rms)


def _cell(value: float | None, form: str) -> str:
    return "-" if value is None else format(value, form)


def _table(rows: list[SeedRow], verdict: str, judge: object, late_s: float) -> list[str]:
    lines = [f"| seed | falls, first {EARLY_S:g} s | falls, last {late_s:g} s | last fall (s) | "
             f"pitch RMS, last {late_s:g} s (deg) | motor rates, last {late_s:g} s (Hz) | "
             f"max weight / Wmax | share of the run at Wmax / at Wmin | {verdict} |",
             "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        m = row.metrics
        rates = " / ".join(f"{r:.1f}" for r in row.motor_hz) or "-"
        pinned = "-" if row.pinning is None else (
            f"{row.pinning.at_max:.2f} / {row.pinning.at_min:.2f}")
        mark = "yes" if judge(row) else "no"  # type: ignore[operator]
        lines.append(f"| {row.seed} | {m.falls_early} | {m.falls_late} | "
                     f"{_cell(m.last_fall_s, '.1f')} | {math.degrees(m.pitch_rms_late):.2f} | "
                     f"{rates} | {_cell(row.max_weight_fraction, '.2f')} | {pinned} | {mark} |")
    return lines


def _folder_data(folder: Path, rows: list[SeedRow], **values: object) -> dict[str, object]:
    """A sweep folder's part of the JSON: its name, ``values`` (its verdict), each seed's row."""
    return {"folder": folder.name, **values, "seeds": [_row_dict(row) for row in rows]}


def _row_dict(row: SeedRow) -> dict[str, object]:
    values = asdict(row)
    if math.isnan(row.metrics.pitch_rms_late):
        values["metrics"]["pitch_rms_late"] = None
    return values


def _criteria_text(criteria: Criteria) -> str:
    extra = []
    if criteria.max_pinned is not None:
        extra.append(f"no synapse at a bound for more than {criteria.max_pinned:.0%} of the run")
    if criteria.min_motor_hz is not None:
        extra.append(f"every motor neuron at >= {criteria.min_motor_hz:g} Hz over the last "
                     f"{criteria.late_s:g} s")
    return "".join(f"; {item}" for item in extra)


def report(experiment: Path | None, controls: dict[str, Path], baseline: Path | None, *,
           motor: str | None, bounds: Bounds, criteria: Criteria = Criteria(),
           transfers: dict[str, Path] | None = None) -> tuple[str, dict[str, object]]:
    """The criteria as a Markdown page and as JSON-ready values."""
    late = criteria.late_s
    text: list[str] = []
    data: dict[str, object] = {"early_s": EARLY_S, "late_s": late,
                               "max_pinned": criteria.max_pinned,
                               "min_motor_hz": criteria.min_motor_hz}
    baseline_rms = math.nan
    if baseline is not None:
        rows = sweep_rows(baseline, late_s=late)
        baseline_rms = float(np.mean([row.metrics.pitch_rms_late for row in rows]))
        data["baseline"] = _folder_data(baseline, rows, pitch_rms_late_mean=baseline_rms)
        text += [f"PD baseline ({baseline.name}): pitch RMS over the last {late:g} s, mean of "
                 f"{len(rows)} seeds: {math.degrees(baseline_rms):.3f} deg; the experiment must "
                 f"stay within {BASELINE_FACTOR:g}x = "
                 f"{math.degrees(BASELINE_FACTOR * baseline_rms):.3f} deg.", ""]
    if experiment is not None:
        rows = sweep_rows(experiment, motor=motor, bounds=bounds, late_s=late)
        passed = sum(row_passes(row, baseline_rms, criteria) for row in rows)
        data["experiment"] = _folder_data(experiment, rows, passed=passed)
        text += [f"**Experiment ({experiment.name}): {passed}/{len(rows)} seeds pass** "
                 f"(>= {MIN_EARLY_FALLS} falls in the first {EARLY_S:g} s, none in the last "
                 f"{late:g} s, pitch RMS there within {BASELINE_FACTOR:g}x the PD's"
                 f"{_criteria_text(criteria)}).", ""]
        text += _table(rows, "passes", lambda r: row_passes(r, baseline_rms, criteria),
                       late) + [""]
    groups = (("controls", controls, "fails", lambda r: control_fails(r.metrics)),
              ("transfers", transfers or {}, "passes",
               lambda r: transfer_passes(r.metrics, baseline_rms)))
    for key, folders, verdict, judge in groups:
        data[key] = {}
        for name, folder in folders.items():
            rows = sweep_rows(folder, motor=motor, bounds=bounds, late_s=late)
            count = sum(judge(row) for row in rows)
            data[key][name] = _folder_data(  # type: ignore[index]
                folder, rows, **{"failed" if key == "controls" else "passed": count})
            kind = "Control" if key == "controls" else "Trained weights, frozen"
            text += [f"**{kind} {name} ({folder.name}): {verdict[:-1]}s on {count}/{len(rows)} "
                     f"seeds.**", ""]
            text += _table(rows, verdict, judge, late) + [""]
    return "\n".join(text), data


def _bounds(spec: Path | None) -> Bounds:
    if spec is None:
        return {}
    from bibikit.spec import load

    bounds = {}
    for projection in load(spec).model.bibi.brain.projections:  # type: ignore[union-attr]
        params = (projection.synapse.params or {}) if projection.synapse else {}
        if params.get("Wmax") is not None:
            bounds[projection.name] = (float(params.get("Wmin", 0.0)), float(params["Wmax"]))
    return bounds


def _named(items: list[str], option: str) -> dict[str, Path]:
    named = {}
    for item in items:
        name, sep, folder = item.partition("=")
        if not sep or not name or not folder:
            raise UserError(f"{option} {item}: expected NAME=DIR",
                            hint=f"e.g. {option} frozen=sweep_frozen")
        named[name] = Path(folder)
    return named


def main(argv: Sequence[str] | None = None) -> None:
    """Print (or write) the criteria of an experiment sweep, its controls and the baseline."""
    parser = argparse.ArgumentParser(prog="python -m bibikit.report.criteria",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--experiment", type=Path, help="the learning experiment's sweep")
    parser.add_argument("--control", action="append", default=[], metavar="NAME=DIR",
                        help="a control's sweep (repeatable)")
    parser.add_argument("--transfer", action="append", default=[], metavar="NAME=DIR",
                        help="a sweep of trained weights, frozen, on other seeds (repeatable)")
    parser.add_argument("--baseline", type=Path, help="the PD baseline's sweep")
    parser.add_argument("--motor", help="the motor population, for its late firing rates")
    parser.add_argument("--spec", type=Path, help="the experiment spec, for the weights' bounds")
    parser.add_argument("--late", type=float, default=LATE_S,
                        help=f"the late window, seconds [{LATE_S:g}]")
    parser.add_argument("--max-pinned", type=float,
                        help="largest share of the run a synapse may sit at a bound")
    parser.add_argument("--min-motor-hz", type=float,
                        help="least rate of every motor neuron over the late window")
    parser.add_argument("--out", type=Path, help="write OUT.md and OUT.json instead of printing")
    args = parser.parse_args(argv)
    criteria = replace(Criteria(), late_s=args.late, max_pinned=args.max_pinned,
                       min_motor_hz=args.min_motor_hz)
    text, data = report(args.experiment, _named(args.control, "--control"), args.baseline,
                        motor=args.motor, bounds=_bounds(args.spec), criteria=criteria,
                        transfers=_named(args.transfer, "--transfer"))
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
