"""What every recording's ``bibikit.manifest`` says about the software and the machine.

The runtime adds the experiment's own entries (seed, engine and its settings, spec digest,
``--set`` overrides, transfer-function files). No wall-clock time goes in: two runs of the
same spec and seed must write the same file.
"""

from __future__ import annotations

import platform
from importlib import metadata
from typing import Any

import bibikit

DEPENDENCIES = ("numpy", "pybullet", "mcap", "pydantic", "pyyaml", "lxml", "nest-simulator",
                "opencv-python-headless")


def package_versions() -> dict[str, str | None]:
    """Installed versions of bibikit's dependencies (None where not installed)."""
    versions: dict[str, str | None] = {}
    for name in DEPENDENCIES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def platform_info() -> dict[str, str]:
    """Interpreter, operating system and CPU architecture (results may differ across CPUs)."""
    return {
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        "system": platform.system(),
        "release": platform.release(),
        "machine": platform.machine(),
    }


def base_manifest(**entries: Any) -> dict[str, Any]:
    """The software part of a manifest, updated with the runtime's ``entries``."""
    manifest: dict[str, Any] = {
        "bibikit": bibikit.__version__,
        "dependencies": package_versions(),
        "platform": platform_info(),
    }
    manifest.update(entries)
    return manifest
