"""The version a recording's manifest names is the one the package is built with."""

import tomllib
from pathlib import Path

import bibikit

ROOT = Path(__file__).resolve().parents[1]


def test_the_package_says_the_version_pyproject_builds() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert bibikit.__version__ == project["version"]


def test_the_version_comes_after_the_changelogs_newest_release() -> None:
    released = [line.split("[", 1)[1].split("]", 1)[0]
                for line in (ROOT / "CHANGELOG.md").read_text().splitlines()
                if line.startswith("## [") and not line.startswith("## [Unreleased]")]
    assert released, "CHANGELOG.md names no release"
    newest = tuple(int(part) for part in released[0].split("."))
    ours = tuple(int(part) for part in bibikit.__version__.split(".")[:3])
    assert ours > newest or bibikit.__version__ == released[0]
