"""NRP brain scripts as a spec references them, found and read without running them.

An NRP BIBI names its brain as ``brain_model/braitenberg.py``. bibikit looks in the experiment
folder, then in ``$NRP_MODELS_DIRECTORY``, then in its own library of NRP brain scripts (the
package data ``bibikit/brainscript/library``), as the NRP looked in the experiment and then in
its Models repository. ``bibikit validate`` only finds the file and parses it (:func:`scan`:
does it parse, does it call PyNEST, does it define a ``circuit``); ``bibikit run`` executes it
(``bibikit.brainscript``).
"""

from __future__ import annotations

import ast
import os
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from bibikit.spec.files import EscapesRoot, resolve_ref

MODELS_ENV = "NRP_MODELS_DIRECTORY"
"""The NRP's own variable naming its Models folder."""
LIBRARY = Path(__file__).resolve().parents[1] / "brainscript" / "library"
"""bibikit's brain scripts for the NRP names its Husky experiments use (package data of
``bibikit.brainscript``, located by path so that validating imports nothing of it)."""


@dataclass(frozen=True)
class FoundScript:
    """A brain script found for a BIBI reference.

    Args:
        path: the file.
        relpath: where it sits inside the spec as attached to recordings (the reference,
            for a script found outside the experiment folder).
        origin: ``experiment``, ``models`` or ``library``.
        described: where it was found, for messages.
    """

    path: Path
    relpath: str
    origin: str
    described: str


def search_places(root: Path) -> list[tuple[str, Path, str]]:
    """(origin, folder, description) in lookup order."""
    places = [("experiment", root, "the experiment folder")]
    models = os.environ.get(MODELS_ENV)
    if models:
        places.append(("models", Path(models), f"${MODELS_ENV} ({models})"))
    places.append(("library", LIBRARY, "bibikit's library of NRP brain scripts"))
    return places


def is_library_script(ref: str, data: bytes) -> bool:
    """Whether ``data`` is bibikit's own library script for ``ref`` (byte for byte): bibikit's
    code, not the spec's, so it runs trusted (also when a replay unpacked it from a
    recording)."""
    try:
        copy = LIBRARY.joinpath(*PurePosixPath(ref).parts).resolve()
    except (OSError, ValueError):
        return False
    return copy.is_relative_to(LIBRARY) and copy.is_file() and copy.read_bytes() == data


def find_brain_script(ref: str, root: Path) -> FoundScript | None:
    """The brain script ``ref`` names for the spec in ``root``, or None.

    Raises:
        EscapesRoot: if ``ref`` leads outside the experiment folder.
    """
    if ref.startswith("storage:"):
        return None
    for origin, folder, described in search_places(root):
        try:
            resolved = resolve_ref(folder, folder, ref)
        except EscapesRoot:
            if origin == "experiment":
                raise
            continue
        if resolved.path.is_file():
            return FoundScript(resolved.path, resolved.relpath, origin, described)
    return None


def searched(root: Path) -> str:
    """The places looked in, for a "not found" message."""
    return ", ".join(described for _, _, described in search_places(root))



@dataclass(frozen=True)
class ScriptScan:
    """What :func:`scan` found.

    Args:
        syntax_error: ``(line, message)`` when the script does not parse.
        nest_import_line: the line of the first ``import nest`` / ``from nest import``.
        defines_circuit: a module-level ``circuit = ...`` (or ``def circuit``).
        defines_create_brain: a module-level ``def create_brain``.
    """

    syntax_error: tuple[int, str] | None = None
    nest_import_line: int | None = None
    defines_circuit: bool = False
    defines_create_brain: bool = False

    @property
    def calls_nest(self) -> bool:
        """Whether the script uses PyNEST itself (then it runs only on the NEST engine)."""
        return self.nest_import_line is not None


def scan(source: str, filename: str = "<brain>") -> ScriptScan:
    """Parse ``source`` and report what it is."""
    try:
        tree = ast.parse(source, filename)
    except SyntaxError as error:
        return ScriptScan(syntax_error=(error.lineno or 1, error.msg))
    nest_line = None
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and not node.level:
            names = [node.module or ""]
        if any(name == "nest" or name.startswith("nest.") for name in names):
            nest_line = node.lineno if nest_line is None else min(nest_line, node.lineno)
    assigned = set()
    for node in tree.body:
        if isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            assigned |= {t.id for t in targets if isinstance(t, ast.Name)}
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            assigned.add(node.name)
    return ScriptScan(None, nest_line, "circuit" in assigned, "create_brain" in assigned)
