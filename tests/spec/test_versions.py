"""Spec format versions: an older spec is migrated with a note, a newer one refused, and
``bibikit convert --upgrade`` rewrites the file in the current format (real files, the real
command line)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from bibikit.spec import SpecError, load, validate
from bibikit.spec.versions import FORMAT_VERSION

SPECS = Path(__file__).resolve().parents[2] / "specs"


@pytest.fixture
def format_1_spec(tmp_path: Path) -> Path:
    """The PD baseline as bibikit 0.1 wrote it: no format version, and a robot model naming
    the copy its spec folder held (robot/balancer.urdf), which this folder does not have."""
    shutil.copytree(SPECS / "pid_balancer", tmp_path / "pid")
    path = tmp_path / "pid" / "pid_balancer.yaml"
    text = path.read_text()
    lines = [line for line in text.splitlines(keepends=True) if not line.startswith("bibikit:")]
    path.write_text("".join(lines).replace("model: bibikit_balancer",
                                           "model: robot/balancer.urdf"))
    return path


def _bibikit(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bibikit", *args], capture_output=True,
                          text=True)


def test_a_format_1_spec_is_migrated_with_a_note(format_1_spec: Path) -> None:
    diagnostics = validate(format_1_spec)
    assert [d.severity for d in diagnostics] == ["warning"]
    assert "spec format 1 migrated to 2" in diagnostics[0].message
    assert "'bibikit_balancer/balancer.urdf'" in diagnostics[0].message
    spec = load(format_1_spec)
    assert spec.model.bibi.bodies[0].robot.model == "bibikit_balancer/balancer.urdf"
    current = load(SPECS / "pid_balancer" / "pid_balancer.yaml")
    assert spec.model.experiment == current.model.experiment


def test_upgrade_rewrites_the_file_in_the_current_format(format_1_spec: Path) -> None:
    migrated = load(format_1_spec).model
    done = _bibikit("convert", str(format_1_spec), "--upgrade")
    assert done.returncode == 0, done.stderr
    assert f"bibikit: {FORMAT_VERSION}" in format_1_spec.read_text()
    assert validate(format_1_spec) == []
    assert load(format_1_spec).model == migrated


def test_upgrade_keeps_an_xml_spec_xml(tmp_path: Path) -> None:
    shutil.copytree(SPECS / "self_balancing", tmp_path / "sb")
    entry = tmp_path / "sb" / "self_balancing.exc"
    before = load(entry).model
    done = _bibikit("convert", str(entry), "--upgrade")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [str(entry), str(tmp_path / "sb" / "self_balancing.bibi")]
    assert f'bk:format="{FORMAT_VERSION}"' in (tmp_path / "sb" / "self_balancing.bibi").read_text()
    assert load(entry).model == before


@pytest.mark.parametrize(("spelling", "marker"), [
    ("yaml", "bibikit: 99\n"), ("xml", 'bk:format="99"')])
def test_a_newer_format_is_refused(tmp_path: Path, spelling: str, marker: str) -> None:
    shutil.copytree(SPECS / "self_balancing", tmp_path / "sb")
    if spelling == "yaml":
        path = tmp_path / "sb" / "self_balancing.yaml"
        path.write_text(path.read_text().replace(f"bibikit: {FORMAT_VERSION}", marker.strip()))
    else:
        path = tmp_path / "sb" / "self_balancing.exc"
        bibi = tmp_path / "sb" / "self_balancing.bibi"
        bibi.write_text(bibi.read_text().replace(f'bk:format="{FORMAT_VERSION}"', marker))
    with pytest.raises(SpecError) as raised:
        load(path)
    messages = [d.message for d in raised.value.diagnostics]
    assert f"spec format 99 is newer than this bibikit reads (format {FORMAT_VERSION})" in messages
    done = _bibikit("validate", str(path))
    assert done.returncode == 1 and "newer than this bibikit reads" in done.stdout


def test_a_version_that_is_no_number_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "x.yaml"
    path.write_text("bibikit: two\nexperiment: {name: x, timeout: 1}\n")
    assert [d.message for d in validate(path)] == ["format version 'two' is not a whole number"]


def test_shipped_specs_declare_the_current_format() -> None:
    for path in [*SPECS.glob("*/*.yaml"), *SPECS.glob("*/*.exc"), *SPECS.glob("*/*.bibi")]:
        text = path.read_text()
        assert (f"bibikit: {FORMAT_VERSION}" in text) or (
            f'bk:format="{FORMAT_VERSION}"' in text), path
