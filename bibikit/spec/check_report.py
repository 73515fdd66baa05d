"""The reporting half of the spec checks: locating model paths, recording diagnostics, and
resolving the files a spec references (inside its folder only)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from bibikit.spec import model as m
from bibikit.spec.diagnostics import Diagnostic, Location, did_you_mean, make
from bibikit.spec.files import EscapesRoot, ReadFailure, Resolved, read_capped, resolve_ref
from bibikit.spec.sourcemap import PathKey, dotted

if TYPE_CHECKING:
    from bibikit.spec.loader import _Context
    from bibikit.spec.robot_files import RobotFile


class Reporter:
    """Shared state of one run of the checks: the spec, the loading context, findings."""

    def __init__(self, spec: m.SpecModel, ctx: _Context):
        self.spec = spec
        self.ctx = ctx
        self.out: list[Diagnostic] = []
        self.extended = uses_extension(spec)
        self.links: dict[str, frozenset[str]] = {}
        """Link names of each robot model, by robot id (filled by the body checks)."""

    def where(self, path: PathKey) -> Location:
        """Where ``path`` (or its nearest ancestor) was written."""
        return self.ctx.where.locate(path, Location(self.ctx.entry))

    def error(self, path: PathKey, message: str, hint: str | None = None) -> None:
        """Record an error at ``path``."""
        self.out.append(make(self.where(path), dotted(path), message, hint))

    def warn(self, path: PathKey, message: str, hint: str | None = None) -> None:
        """Record a warning at ``path``."""
        self.out.append(make(self.where(path), dotted(path), message, hint, "warning"))

    def unknown(self, path: PathKey, what: str, name: str, valid: Iterable[str]) -> None:
        """Record that ``name`` names no known ``what``, with the closest valid name."""
        valid = list(valid)
        self.error(path, f"unknown {what} '{name}'", did_you_mean(name, valid))

    def unique(self, items: Iterable[tuple[PathKey, str]], what: str) -> None:
        """Record every repeated name among ``items`` (path, name)."""
        seen: dict[str, PathKey] = {}
        for path, name in items:
            if name in seen:
                first = self.where(seen[name])
                self.error(path, f"duplicate {what} '{name}'", f"first defined at {first}")
            else:
                seen[name] = path

    def inside(self, path: PathKey, ref: str, what: str) -> Resolved | None:
        """``ref`` resolved in the spec folder, or None after an error if it escapes it."""
        try:
            return resolve_ref(self.ctx.root, self.ctx.root, ref)
        except EscapesRoot as escape:
            self.error(
                path,
                f"{what} reference escapes the spec folder: {escape}",
                "keep every file of a spec inside the folder of its .exc/.yaml",
            )
            return None

    def file(
        self, path: PathKey, ref: str, what: str, required: bool, collect: bool = True
    ) -> Path | None:
        """Resolve a referenced file; report escapes (error) and absence (error or warning)."""
        if ref.startswith("storage:"):
            self.warn(path, f"{what} '{ref}' is in the NRP storage, which bibikit does not have")
            return None
        resolved = self.inside(path, ref, what)
        if resolved is None:
            return None
        if not resolved.path.is_file():
            if required:
                self.error(path, f"{what} '{ref}' does not exist")
            else:
                self.warn(
                    path,
                    f"{what} '{ref}' is not present (NRP models lived in the NRP Models "
                    "repository)",
                )
            return None
        if collect:
            try:
                self.ctx.add_file(resolved.relpath, read_capped(resolved.path))
            except ReadFailure as failure:
                self.error(path, str(failure))
                return None
        return resolved.path

    def read_model(self, path: PathKey, model_path: Path, what: str) -> RobotFile | None:
        """The links, joints and meshes of the model file ``model_path`` (``what``: how the
        messages name it), or None after an error: not XML, an overlay that cannot be
        assembled, or one whose base is not installed."""
        from lxml import etree

        from bibikit.spec.robot_files import ModelUnavailable, OverlayError, read_robot

        try:
            return read_robot(read_capped(model_path))
        except (etree.XMLSyntaxError, ReadFailure) as error:
            self.error(path, f"{what} is not valid XML: {error}")
        except OverlayError as error:
            self.error(path, f"{what}: {error}")
        except ModelUnavailable as error:
            self.error(path, f"{what}: {error.message}", error.hint)
        return None

    def unsupported_file(
        self, path: PathKey, ref: str, what: str, why: str, hint: str | None = None
    ) -> None:
        """One warning for an NRP file bibikit does not use, saying also if it is absent."""
        if ref.startswith("storage:"):
            self.warn(
                path,
                f"{what} '{ref}' is in the NRP storage, which bibikit does not have; {why}",
                hint,
            )
            return
        resolved = self.inside(path, ref, what)
        if resolved is None:
            return
        absent = (
            ""
            if resolved.path.is_file()
            else (" (not present: NRP models lived in the NRP Models repository)")
        )
        self.warn(path, f"{what} '{ref}'{absent}: {why}", hint)


def uses_extension(spec: m.SpecModel) -> bool:
    """Whether the spec says anything only bibikit understands (then it is meant to run)."""
    e, b = spec.experiment, spec.bibi
    if e and (e.events or (e.environment and e.environment.world)):
        return True
    if b and (b.brain or b.recording or any(body.robot for body in b.bodies)):
        return True
    return bool(b and any(not isinstance(tf, (m.PythonTF, m.XmlTF)) for tf in b.transfer_functions))
