"""The spec format version: every spec carries one (``bibikit: 2`` in YAML, ``bk:format="2"``
on the XML root) or is read as format 1, the format bibikit 0.1 wrote, which carried none.

A spec of an older format is migrated on load, one format at a time, each change it makes
noted as a warning (``bibikit convert --upgrade`` writes the migrated spec back); a spec of a
newer format than this bibikit reads is refused, naming both. Migrations change plain data
(the YAML names, before the model is built), so both spellings migrate alike.

Formats:
    1. bibikit 0.1: robot models were copies in the spec folder (``robot/balancer.urdf``).
    2. bibikit 0.2: library robots (``model: bibikit_balancer``), ``recording.level``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from bibikit.spec.diagnostics import Diagnostic, Location, make

FORMAT_KEY = "bibikit"
"""The top-level key (YAML) or root attribute (``bk:format``, XML) of the format version."""
FORMAT_VERSION = 2
"""The format this bibikit writes and reads without migrating."""
UNVERSIONED = 1
"""The format of a spec that declares none (bibikit 0.1 wrote no version)."""


def read_version(data: dict[str, Any], where: Location) -> tuple[int | None, list[Diagnostic]]:
    """Pop the format version from a document's data; (version, problems). A version that
    is not a whole number ≥ 1 or is newer than :data:`FORMAT_VERSION` is an error."""
    raw = data.pop(FORMAT_KEY, None)
    if raw is None:
        return UNVERSIONED, []
    try:
        version = int(raw)
        if str(version) != str(raw).strip() or version < 1:
            raise ValueError
    except (TypeError, ValueError):
        return None, [make(where, FORMAT_KEY, f"format version {raw!r} is not a whole "
                                              "number", f"write {FORMAT_KEY}: {FORMAT_VERSION}")]
    if version > FORMAT_VERSION:
        return None, [make(where, FORMAT_KEY, f"spec format {version} is newer than this "
                           f"bibikit reads (format {FORMAT_VERSION})",
                           "install a newer bibikit (pip install -U bibikit)")]
    return version, []


def migrate(data: dict[str, Any], version: int, root: Path, where: Location
            ) -> list[Diagnostic]:
    """Bring ``data`` (a whole spec, YAML names) from ``version`` to :data:`FORMAT_VERSION`
    in place; one warning per change made."""
    notes: list[str] = []
    for step in range(version, FORMAT_VERSION):
        notes += MIGRATIONS[step](data, root)
    return [make(where, FORMAT_KEY, f"spec format {version} migrated to {FORMAT_VERSION}: "
                 f"{note}", "bibikit convert --upgrade rewrites the spec in the current format",
                 severity="warning") for note in notes]


def _library_robots(data: dict[str, Any], root: Path) -> list[str]:
    """1 → 2: a robot model naming a file the spec folder no longer has, whose name is a
    library robot's model file (0.1's ``robot/balancer.urdf``), names that library file."""
    from bibikit.spec.library import robot_names, robots_root

    library = {path.name: f"{robot}/{path.name}" for robot in robot_names()
               for path in sorted((robots_root() / robot).iterdir()) if path.is_file()}
    notes = []
    bibi = data.get("bibi")
    for body in (bibi.get("bodies") if isinstance(bibi, dict) else None) or []:
        robot = body.get("robot") if isinstance(body, dict) else None
        model = robot.get("model") if isinstance(robot, dict) else None
        if not isinstance(model, str) or "/" not in model or (root / model).is_file():
            continue
        named = library.get(Path(model).name)
        if named is not None:
            robot["model"] = named
            notes.append(f"robot model '{model}' (not in the spec folder) is the library's "
                         f"'{named}'")
    return notes


MIGRATIONS: dict[int, Callable[[dict[str, Any], Path], list[str]]] = {1: _library_robots}
"""Format n → n + 1, for every n below :data:`FORMAT_VERSION`."""
