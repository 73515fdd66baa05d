"""``bibikit sweep`` and ``report``: many runs of one experiment, and reports of recordings.

The runtime and matplotlib are imported inside the commands so the spec commands stay fast.
"""

from __future__ import annotations

import json
import sys
from argparse import ArgumentParser
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from bibikit.cli import at_least, command
from bibikit.cli.run_commands import add_run_arguments
from bibikit.errors import UserError

if TYPE_CHECKING:
    from bibikit.runtime.sweep_results import SweepProgress, SweepResult


def _sweep_text(result: SweepResult) -> str:
    """The per-point table, the errors of failed points, and the summary line."""
    from bibikit.report.tables import columns, criterion_text, metric_cells, text_table

    judged = [done.metrics for done in result.points if done.metrics is not None]
    conditions = [r.condition for r in judged[0].results] if judged else []
    keys = tuple(axis.key for axis in result.grid)
    header = ("seed", *keys, *columns(conditions), "digest")
    rows = []
    errors = []
    for done in result.points:
        named = (str(done.point.seed), *(value for _, value in done.point.grid))
        if done.metrics is None:
            rows.append((*named, *("-" for _ in header[len(named):-1]), "FAILED"))
            grid = "".join(f" {key}={value}" for key, value in done.point.grid)
            errors.append(f"seed {done.point.seed}{grid}: {done.error}")
        else:
            rows.append((*named, *metric_cells(done.metrics), (done.digest or "-")[:19]))
    summary = (
        f"{result.n_succeeded}/{len(result.points)} points meet the success criterion "
        f"({criterion_text(conditions)}); {result.n_failed} failed; "
        f"{result.n_reused} reused from earlier recordings"
    )
    return "\n".join([text_table(header, rows), *errors, summary])


def _progress_bar() -> Callable[[SweepProgress], None] | None:
    """A one-line progress bar on stderr (points done, failed, running, ETA), or None when
    stderr is not a terminal."""
    if not sys.stderr.isatty():
        return None

    def show(progress: SweepProgress) -> None:
        finished = progress.n_completed + progress.n_failed
        width = 30
        filled = round(width * finished / progress.n_points) if progress.n_points else width
        eta = "-" if progress.eta_s is None else _duration_text(progress.eta_s)
        line = (f"\r[{'#' * filled}{'.' * (width - filled)}] {finished}/{progress.n_points} "
                f"done, {progress.n_failed} failed, {progress.n_running} running, ETA {eta} ")
        end = "\n" if finished == progress.n_points else ""
        print(line, end=end, file=sys.stderr, flush=True)

    return show


def _duration_text(seconds: float) -> str:
    minutes, secs = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}"


def _sweep_arguments(parser: ArgumentParser) -> None:
    add_run_arguments(parser)
    parser.add_argument("--seeds", default="0-9", help="Seeds to run: 0-9, 1,3,5 or 0-3,7 [0-9].")
    parser.add_argument(
        "--grid", action="append", default=[], metavar="KEY=V1,V2,...",
        help="Sweep a spec field: dotted.key=V1,V2,... (each value YAML, as --set takes it; "
        "commas inside brackets or quotes stay in a value: 'key=[1,2],[3,4]'). Several --grid "
        "options make a product.")
    parser.add_argument("--scheduler", help="Run on the Dask cluster of this scheduler "
                        "(tcp://HOST:PORT; pip install 'bibikit[cluster]').")
    parser.add_argument("--jobs", type=at_least(1),
                        help="Points run at once [min(points, CPUs); on a cluster, twice its "
                        "worker threads].")
    parser.add_argument("--duration", type=float,
                        help="Simulated seconds per run [the experiment timeout].")
    parser.add_argument("--threads", type=at_least(1), default=1,
                        help="Brain engine threads of each run (NEST) [1].")
    parser.add_argument("--force", action="store_true",
                        help="Run every point again, also those whose recording is already "
                        "there.")
    parser.add_argument("--out", type=Path, help="Folder for the recordings and results.csv "
                        "[<spec stem>_sweep].")
    parser.add_argument("--json", dest="as_json", action="store_true",
                        help="Print the points and summary as JSON.")


@command(_sweep_arguments, "Run an experiment over seeds and grid values.")
def sweep(path: Path, engine: str, set_: list[str], seeds: str, grid: list[str],
          scheduler: str | None, jobs: int | None, duration: float | None, threads: int,
          force: bool, out: Path | None, as_json: bool) -> None:
    """Run one experiment over seeds and grid values, locally or on a Dask cluster; a point
    whose recording is already in the folder is not run again."""
    from bibikit.runtime.sweep import run_sweep
    from bibikit.runtime.sweep_points import parse_grid, parse_seeds

    result = run_sweep(
        path, parse_seeds(seeds), out_dir=out or Path(f"{path.stem}_sweep"),
        grid=parse_grid(grid, set_), jobs=jobs, scheduler=scheduler, duration=duration,
        engine=engine, threads=threads, overrides=set_, force=force, progress=_progress_bar(),
    )
    print(json.dumps(result.to_dict(), sort_keys=True) if as_json else _sweep_text(result))
    if result.n_failed:
        raise UserError(f"{result.n_failed} of {len(result.points)} points failed to run",
                        hint="each failed point's error is in its row")


def _report_arguments(parser: ArgumentParser) -> None:
    parser.add_argument("paths", type=Path, nargs="+",
                        help="A recording, several, a sweep's folder, or several folders (an "
                        "experiment's sweep first, then its controls).")
    parser.add_argument("--out", type=Path, help="Report folder [<recording stem>_report, or "
                        "<folder>/report].")


@command(_report_arguments, "Draw figures and an HTML page from recordings or sweeps.")
def report(paths: list[Path], out: Path | None) -> None:
    """Draw figures (PNG) and an HTML page from one recording, or compare a sweep's runs
    (for a sweep's folder: learning curves per grid value, falls against each grid key)."""
    from bibikit.report.build import (
        build_grid_report,
        build_report,
        build_sweep_report,
        collect_recordings,
        sweep_table_of,
    )

    results = sweep_table_of(paths)
    if results is not None:
        written = build_grid_report(results, out or paths[0] / "report")
        print(written.index)
        return
    if len(paths) > 1 and all(path.is_dir() for path in paths):
        from bibikit.report.compare import build_comparison_report

        print(build_comparison_report(paths, out or paths[0] / "compare"))
        return
    recordings = collect_recordings(paths)
    if len(paths) == 1 and paths[0].is_file():
        target = out or paths[0].with_name(f"{paths[0].stem}_report")
        written = build_report(recordings[0], target)
    else:
        target = out or (paths[0] / "report" if paths[0].is_dir() else Path("sweep_report"))
        written = build_sweep_report(recordings, target)
    print(written.index)
