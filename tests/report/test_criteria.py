"""Issue 11's criteria: the windows a run is judged on, the experiment's and the controls'
verdicts as the issue words them, and the page over sweep folders counting them."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest

from bibikit.report.criteria import (
    Window,
    control_fails,
    experiment_passes,
    report,
    windows_of,
)
from bibikit.report.metrics import metric_value
from bibikit.report.series import load_series

PD_RMS = 0.0095  # rad, the pushed PD baseline's order of magnitude


@pytest.mark.parametrize("window, passes", [
    (Window(2, 0, 0.018, 9.0), True),
    (Window(1, 0, 0.018, 9.0), False),    # it did not start untrained
    (Window(5, 1, 0.018, 290.0), False),  # still falling late
    (Window(5, 0, 0.020, 9.0), False),    # balanced, but wobbling beyond 2x the PD
    (Window(5, 0, math.nan, 9.0), False),
])
def test_the_experiment_passes_a_seed_as_the_issue_says(window, passes):
    assert experiment_passes(window, PD_RMS) is passes


@pytest.mark.parametrize("window, fails", [
    (Window(30, 1, 0.01, 299.0), True),
    (Window(30, 0, math.radians(3.0), 100.0), True),
    (Window(30, 0, math.radians(2.9), 100.0), False),  # a control that balances
])
def test_a_control_fails_a_seed_as_the_issue_says(window, fails):
    assert control_fails(window) is fails


def test_a_runs_windows_are_its_first_and_last_seconds(pushed_pid: Path):
    series = load_series(pushed_pid)
    window = windows_of(series)
    falls = series.fall_times_s
    assert falls.size >= 2
    assert window.falls_early == int((falls < 20.0).sum())  # a 4 s run: all of it, both ways
    assert window.falls_late == falls.size and window.last_fall_s == falls.max()
    assert window.pitch_rms_late == metric_value(series, "pitch_rms", 0.0, math.inf)


def test_the_page_counts_each_folders_verdicts(pushed_pid: Path, balancing: Path, tmp_path):
    folders = {name: tmp_path / name for name in ("baseline", "experiment", "control")}
    for folder in folders.values():
        folder.mkdir()
    shutil.copy(balancing, folders["baseline"] / "a.mcap")
    shutil.copy(pushed_pid, folders["experiment"] / "a.mcap")
    shutil.copy(pushed_pid, folders["control"] / "a.mcap")
    text, data = report(folders["experiment"], {"frozen": folders["control"]},
                        folders["baseline"], motor=None, bounds={})
    falling = windows_of(load_series(pushed_pid))
    assert data["experiment"]["passed"] == 0  # it falls in its last 60 s
    assert data["controls"]["frozen"]["failed"] == 1
    assert data["experiment"]["seeds"][0]["metrics"]["falls_late"] == falling.falls_late
    assert "**Control frozen (control): fails on 1/1 seeds.**" in text
