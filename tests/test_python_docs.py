"""docs/python.md's examples run, in order, as written, from a copy of the repository's
specs (and the README's five lines do too)."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FENCE = re.compile(r"```python\n(.*?)```", re.DOTALL)


def blocks(path: Path) -> list[str]:
    """The Python code blocks of a Markdown file."""
    return FENCE.findall(path.read_text(encoding="utf-8"))


@pytest.fixture
def in_repository_copy(tmp_path, monkeypatch):
    shutil.copytree(ROOT / "specs", tmp_path / "specs")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    return tmp_path


def test_python_md_examples_run(in_repository_copy, capsys) -> None:
    code = blocks(ROOT / "docs" / "python.md")
    assert len(code) >= 8
    namespace: dict = {}
    for number, block in enumerate(code, 1):
        exec(compile(block, f"docs/python.md, block {number}", "exec"), namespace)
    assert (in_repository_copy / "pitch.png").stat().st_size > 0
    assert os.path.exists("steps.mcap") and "completed" in capsys.readouterr().out


def test_readme_five_lines_run(in_repository_copy) -> None:
    (snippet,) = [b for b in blocks(ROOT / "README.md") if "open_recording" in b]
    assert len(snippet.strip().splitlines()) == 5
    namespace: dict = {}
    exec(compile(snippet, "README.md", "exec"), namespace)
    assert namespace["summary"].status == "completed"
