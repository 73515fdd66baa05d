"""``bibikit report``: figures and an HTML page from real recordings."""

from __future__ import annotations

import html
import re
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from bibikit.record import read_manifest
from bibikit.report import compute_metrics, evaluate
from bibikit.report.build import build_report
from bibikit.report.series import load_series
from bibikit.report.sweep_table import RESULTS_FILE, read_results
from tests.report.cli import bibikit
from tests.report.conftest import PID_SPEC, TOPPLING_PUSHES


def _assert_real_image(path: Path) -> None:
    pixels = matplotlib.image.imread(path)
    assert pixels.shape[0] >= 200 and pixels.shape[1] >= 400
    assert float(np.std(pixels)) > 0.01, f"{path.name} is blank"
    assert path.stat().st_size > 10_000


def _image_sources(page: str) -> list[str]:
    return re.findall(r'<img src="([^"]+)"', page)


def test_report_of_one_run(balancing: Path, tmp_path: Path) -> None:
    report = build_report(balancing, tmp_path / "report")
    names = {path.name for path in report.figures}
    assert names == {"orientation.png", "tuning.png", "spikes.png", "motor_rates.png",
                     "weights.png", "falls.png"}
    for path in report.figures:
        _assert_real_image(path)
    page = report.index.read_text()
    assert sorted(_image_sources(page)) == sorted(names)
    assert read_manifest(balancing)["experiment"] in page
    metrics = compute_metrics(balancing)
    assert len(metrics.results) == 3
    for result in metrics.results:
        assert html.escape(result.label) in page
    assert f"<td>{metrics.results[0].value:.0f}</td>" in page
    assert f"{metrics.results[2].value:.4f}" in page and f"{metrics.last_fall_s:.2f}" in page


def test_report_without_weights_or_brain(pushed_pid: Path, tmp_path: Path) -> None:
    report = build_report(pushed_pid, tmp_path)
    assert {path.name for path in report.figures} == {"orientation.png", "falls.png"}
    for path in report.figures:
        _assert_real_image(path)
    assert set(_image_sources(report.index.read_text())) == {p.name for p in report.figures}


def test_report_command_on_a_file(balancing: Path, tmp_path: Path) -> None:
    done = bibikit("report", str(balancing), "--out", str(tmp_path / "r"))
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()) == tmp_path / "r" / "index.html"
    assert (tmp_path / "r" / "orientation.png").exists()


def test_report_command_on_a_sweep_folder(balancing: Path, pushed_pid: Path,
                                          tmp_path: Path) -> None:
    folder = tmp_path / "runs"
    folder.mkdir()
    for path in (balancing, pushed_pid):
        (folder / path.name).symlink_to(path)
    done = bibikit("report", str(folder))
    assert done.returncode == 0, done.stderr
    index = folder / "report" / "index.html"
    page = index.read_text()
    assert _image_sources(page) == ["sweep_falls.png"]
    _assert_real_image(folder / "report" / "sweep_falls.png")
    criterion = read_manifest(sorted((balancing, pushed_pid), key=_seed)[0])["success"]
    for path in (balancing, pushed_pid):
        assert path.name in page
        judged = evaluate(load_series(path), criterion)
        assert f"{judged.results[-1].value:.4f}" in page


def _seed(path: Path) -> tuple[int, str]:
    return read_manifest(path)["seed"], path.name


@pytest.mark.parametrize("target", ["missing.mcap", "empty_dir", "not_mcap.mcap"])
def test_report_of_bad_input_is_a_clear_error(tmp_path: Path, target: str) -> None:
    (tmp_path / "empty_dir").mkdir()
    (tmp_path / "not_mcap.mcap").write_text("not an MCAP file\n" * 20)
    done = bibikit("report", str(tmp_path / target))
    assert done.returncode == 1
    assert "Traceback" not in done.stderr and target in done.stderr


def test_matplotlib_only_imported_by_report_code() -> None:
    code = ("import sys, bibikit, bibikit.report, bibikit.report.build, bibikit.runtime.sweep, "
            "bibikit.cli.experiment_commands; print('matplotlib' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip() == "False"


@pytest.fixture(scope="module")
def grid_sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A sweep of a PD baseline copy over its transfer function (one raises) × two push
    forces, 3 s each, pushed every second: two points fall, two fail."""
    root = tmp_path_factory.mktemp("grid")
    shutil.copytree(PID_SPEC.parent, root / "spec")
    tf = root / "spec" / "pd_balance.py"
    (root / "spec" / "broken.py").write_text(tf.read_text().replace(
        "reading = imu.value", "reading = imu.value\n    1 / 0 if t > 0.1 else None"))
    done = bibikit("sweep", str(root / "spec" / PID_SPEC.name), "--seeds", "0", "--duration",
                   "3", "--set", TOPPLING_PUSHES[0], "--set", TOPPLING_PUSHES[1],
                   "--grid", "bibi.transfer_functions.0.src=pd_balance.py,broken.py",
                   "--grid", "experiment.events.pushes.0.force=[2,0,0],[20,0,0]",
                   "--out", str(root / "out"))
    assert done.returncode == 1, done.stderr  # the broken points failed
    return root / "out"


def test_report_of_a_grid_sweep(grid_sweep: Path) -> None:
    done = bibikit("report", str(grid_sweep))
    assert done.returncode == 0, done.stderr
    report = grid_sweep / "report"
    page = (report / "index.html").read_text()
    figures = ["sweep_falls.png", "falls_vs_0_bibi.transfer_functions.0.src.png",
               "falls_vs_1_experiment.events.pushes.0.force.png"]
    assert _image_sources(page) == figures
    for name in figures:
        _assert_real_image(report / name)
    rows = read_results(grid_sweep / RESULTS_FILE).rows
    assert [row["status"] for row in rows] == ["completed", "completed", "failed", "failed"]
    assert page.count("ZeroDivisionError") == 2
    falls = [compute_metrics(grid_sweep / row["recording"]).total_falls for row in rows[:2]]
    assert falls[0] == 0 < falls[1]  # the force matters
    for force, count in zip(("[2,0,0]", "[20,0,0]"), falls, strict=True):
        # the grid-value table: values, points, completed, meeting the criterion, mean falls
        assert (f"<td>pd_balance.py</td><td>{force}</td><td>1</td><td>1</td>"
                f"<td>{int(count == 0)}</td><td>{count:.2f}</td>") in page
    assert "points</b>: 4: 2 completed, 2 failed" in page


def test_report_of_a_sweep_with_a_missing_recording(grid_sweep: Path, tmp_path: Path) -> None:
    copy = tmp_path / "out"
    shutil.copytree(grid_sweep, copy)
    first = read_results(copy / RESULTS_FILE).rows[0]["recording"]
    (copy / first).unlink()
    done = bibikit("report", str(copy))
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert first in done.stderr and "missing" in done.stderr
