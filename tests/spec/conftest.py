"""Shared helpers for the spec tests: locating the NRP corpus and writing small specs."""

from __future__ import annotations

import shutil
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared"
CORPUS = SHARED / "nrp" / "experiments"
DATA = Path(__file__).resolve().parent / "data"
BALANCER = DATA / "balancer"


def corpus_specs() -> list[Path]:
    """Every .exc and .bibi of the NRP corpus, sorted."""
    return sorted([*CORPUS.rglob("*.exc"), *CORPUS.rglob("*.bibi")])


@pytest.fixture
def write(tmp_path: Path):
    """``write(name, text)`` writes dedented text into the test folder and returns its path."""

    def _write(name: str, text: str) -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n"))
        return path

    return _write


@pytest.fixture
def balancer(tmp_path: Path) -> Path:
    """A copy of the balancer fixture folder (safe to edit); returns the folder."""
    target = tmp_path / "balancer"
    shutil.copytree(BALANCER, target)
    return target
