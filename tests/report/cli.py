"""Running the real ``bibikit`` command line in a subprocess."""

from __future__ import annotations

import subprocess
import sys


def bibikit(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """Run ``bibikit ARGS...`` and capture its output."""
    return subprocess.run([sys.executable, "-m", "bibikit", *args], capture_output=True, text=True,
                          timeout=timeout, check=False)
