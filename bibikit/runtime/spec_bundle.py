"""A spec as data: its files' bytes, unpacked into a folder where it is run.

Replay unpacks a recording's attachments; a sweep ships each point's spec to its worker the
same way, so a worker (a process on another machine) needs bibikit installed but not the
experiment's files. Library files (robots, stand-in worlds) are not shipped: the installed
library must hold the very files the spec was checked against, or the run is refused.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from bibikit.errors import UserError
from bibikit.spec import Spec
from bibikit.vocabulary import LIBRARY_PREFIXES


@dataclass(frozen=True)
class SpecBundle:
    """The files of a loaded spec, as recordings attach them.

    Args:
        entry: the spec file to load, relative to the spec folder.
        files: (relative posix path, bytes) of every spec file.
        library: (library name, sha256 hex) of every library file the spec uses, named as
            recordings attach them (``bibikit.robots/<robot>/<file>``,
            ``bibikit.worlds/<file>``).
    """

    entry: str
    files: tuple[tuple[str, bytes], ...]
    library: tuple[tuple[str, str], ...] = ()

    @classmethod
    def of(cls, spec: Spec) -> SpecBundle:
        """The bundle of a loaded spec (the checked, digested bytes)."""
        return cls(spec.entry_relpath, tuple((f.relpath, f.data) for f in spec.files),
                   tuple((f.relpath, f.sha256) for f in spec.library))

    @classmethod
    def from_attachments(cls, entry: str, attachments: Mapping[str, bytes]) -> SpecBundle:
        """The bundle a recording's attachments hold (library files among them by prefix)."""
        files, library = [], []
        for name, data in attachments.items():
            if name.startswith(LIBRARY_PREFIXES):
                library.append((name, hashlib.sha256(data).hexdigest()))
            else:
                files.append((name, data))
        return cls(entry, tuple(files), tuple(library))

    def unpack(self, folder: Path) -> Path:
        """Write the spec files into ``folder`` (refusing names that would land outside it),
        check the library files against the installed library, and return the entry's path."""
        for library_file, sha256 in self.library:
            check_library_file(library_file, sha256)
        for name in (*(name for name, _ in self.files), self.entry):
            relative = PurePosixPath(name)
            if not name or relative.is_absolute() or ".." in relative.parts:
                raise UserError(f"spec file {name!r} would be written outside {folder}")
        for name, data in self.files:
            target = folder.joinpath(*PurePosixPath(name).parts)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        return folder.joinpath(*PurePosixPath(self.entry).parts)


def check_library_file(name: str, sha256: str) -> None:
    """Refuse a run whose library file ``name`` differs from the installed one."""
    from bibikit.spec.library import library_file

    installed = library_file(name)
    if installed is None or hashlib.sha256(installed.read_bytes()).hexdigest() != sha256:
        raise UserError(f"the run uses the library file {name}, which this bibikit "
                        "does not have as it was checked",
                        hint="install the same bibikit version everywhere (the manifest "
                             "names it)")
