"""An experiment next to its controls: several sweep folders in one report.

``bibikit report EXPERIMENT_SWEEP CONTROL_SWEEP...`` writes one learning-curve figure (every
seed thin, the mean of each folder thick) and one table per folder. Every run is measured on
the windows of the experiment's own success criterion (the first folder's), so the numbers
line up, and judged twice: by the experiment's criterion, and by its own spec's (for a control
that is "it balances": a control meeting its own criterion is one the experiment's claim does
not survive).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from bibikit.errors import UserError
from bibikit.record import read_manifest
from bibikit.report import html
from bibikit.report.metrics import Condition, Metrics, evaluate, success_conditions
from bibikit.report.series import RunSeries, load_series
from bibikit.report.tables import columns, criterion_text, metric_cells


@dataclass(frozen=True)
class Arm:
    """One folder of the comparison.

    Args:
        label: the folder's name and its experiment's name.
        seeds: the seed of each run, in seed order.
        judged: each run judged by the experiment's criterion.
        own: each run judged by its own spec's criterion.
        series: each run's falls (spikes and weights dropped to keep memory small).
    """

    label: str
    seeds: tuple[int, ...]
    judged: tuple[Metrics, ...]
    own: tuple[Metrics, ...]
    series: tuple[RunSeries, ...]


def _arm(folder: Path, conditions: Sequence[Condition] | None
         ) -> tuple[Arm, Sequence[Condition]]:
    """One folder's runs, measured on ``conditions`` (its own criterion's when None, for the
    experiment's folder); the arm and the conditions used."""
    recordings = sorted(folder.glob("*.mcap"))
    if not recordings:
        raise UserError(f"{folder}: no .mcap recordings in this folder")
    rows = []
    for path in recordings:
        manifest = read_manifest(path)
        series = load_series(path)
        own_conditions = success_conditions(manifest)
        if conditions is None:
            conditions = own_conditions
        rows.append((int(manifest.get("seed", -1)), evaluate(series, conditions),
                     evaluate(series, own_conditions),
                     replace(series, spikes={}, weights={}), str(manifest.get("experiment", ""))))
    rows.sort(key=lambda row: row[0])
    name = rows[0][4]
    arm = Arm(f"{folder.name}: {name}" if name else folder.name, tuple(r[0] for r in rows),
              tuple(r[1] for r in rows), tuple(r[2] for r in rows), tuple(r[3] for r in rows))
    return arm, conditions or []


def build_comparison_report(folders: Sequence[Path], out: Path) -> Path:
    """Write the comparison of an experiment's sweep (first) with its controls' sweeps into
    ``out``; the HTML page's path."""
    from bibikit.report import figures

    arms: list[Arm] = []
    conditions: Sequence[Condition] | None = None
    for folder in folders:
        arm, conditions = _arm(folder, conditions)
        arms.append(arm)
    out.mkdir(parents=True, exist_ok=True)
    curve = figures.grid_falls([(arm.label, arm.series) for arm in arms],
                               out / "compare_falls.png",
                               "Falls over time: each seed, and the mean of each sweep")
    summary = [(arm.label, str(len(arm.seeds)), str(sum(bool(m.success) for m in arm.judged)),
                str(sum(bool(m.success) for m in arm.own))) for arm in arms]
    tables = [html.table(("sweep", "runs", "meeting the experiment's criterion",
                          "meeting their own spec's criterion"), summary)]
    header = ("seed", *columns(conditions or []), "own criterion")
    for arm in arms:
        tables.append(f"<h2>{html.escape(arm.label)}</h2>")
        tables.append(html.table(header, [
            (str(seed), *metric_cells(judged), {None: "-", True: "yes", False: "no"}[own.success])
            for seed, judged, own in zip(arm.seeds, arm.judged, arm.own, strict=True)]))
    facts = [("experiment's criterion", criterion_text(conditions or [])),
             ("sweeps", ", ".join(str(folder) for folder in folders))]
    page = html.page(f"{arms[0].label} and its controls", facts, tables,
                     [(curve.name, "Cumulative falls: every seed (thin) and the mean per sweep "
                                   "(thick)")])
    index = out / "index.html"
    index.write_text(page, encoding="utf-8")
    return index
