"""Fixtures for closed-loop tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.runtime.helpers import SPECS


@pytest.fixture
def spec_copy(tmp_path: Path):
    """Copy a shipped spec folder into a temporary folder, so a test may change its files."""

    def copy(name: str) -> Path:
        target = tmp_path / name
        shutil.copytree(SPECS / name, target)
        return target

    return copy
