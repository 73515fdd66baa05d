"""What every recording's ``bibikit.manifest`` says about the software and the machine.

The runtime adds the experiment's own entries (seed, engine and its settings, spec digest,
``--set`` overrides, transfer-function files). No wall-clock time goes in: two runs of the
same spec and seed must write the same file.
"""

from __future__ import annotations

import platform
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import metadata
from typing import TYPE_CHECKING, Any

import bibikit

if TYPE_CHECKING:
    from bibikit.spec.loader import Spec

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


@dataclass(frozen=True)
class SpecOrigin:
    """What a recording keeps of the spec it ran, for a lock-step run and an NRP-core one
    alike: the files it attaches (a replay rebuilds the run from them), and the manifest's
    spec digest, entry file, ``--set`` overrides and the stand-ins run for NRP models."""

    attachments: tuple[tuple[str, bytes], ...] = ()
    spec_digest: str = ""
    entry: str = ""
    overrides: tuple[str, ...] = ()
    stand_ins: tuple[Mapping[str, str], ...] = ()

    @classmethod
    def of(cls, spec: Spec, stand_ins: tuple[Mapping[str, str], ...]) -> SpecOrigin:
        """The origin of a run of ``spec`` with ``stand_ins`` (their manifests)."""
        return cls(spec.attachments, spec.digest, spec.entry_relpath, tuple(spec.overrides),
                   stand_ins)

    def manifest(self) -> dict[str, Any]:
        """The manifest's entries for it."""
        return {"spec_digest": self.spec_digest, "entry": self.entry,
                "overrides": list(self.overrides), "stand_ins": list(self.stand_ins)}


def base_manifest(**entries: Any) -> dict[str, Any]:
    """The software part of a manifest, updated with the runtime's ``entries``."""
    manifest: dict[str, Any] = {
        "bibikit": bibikit.__version__,
        "dependencies": package_versions(),
        "platform": platform_info(),
    }
    manifest.update(entries)
    return manifest
