"""Running the real ``bibikit`` command line in a subprocess, with the sweep and report
commands registered."""

from __future__ import annotations

import subprocess
import sys

_MAIN = "import bibikit.cli.experiment_commands; from bibikit.cli import main; main()"


def bibikit(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run ``bibikit ARGS...`` and capture its output."""
    return subprocess.run([sys.executable, "-c", _MAIN, *args], capture_output=True, text=True,
                          timeout=timeout, check=False)
