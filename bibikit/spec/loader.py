"""Loading a spec: read and parse its files, apply overrides, build the model, run the checks.

One pass collects every problem (parse errors, model errors, cross-reference and file
checks) as :class:`Diagnostic` s; nothing in the spec is executed. The codecs, the checks and
the error translation are imported when first needed (an .exc spec never loads PyYAML), which
keeps ``bibikit validate`` fast.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from pydantic import BaseModel, ValidationError

from bibikit.errors import UserError
from bibikit.spec.diagnostics import Diagnostic, Location, SpecError, make, sort_key
from bibikit.spec.files import EscapesRoot, ReadFailure, display_name, read_capped, resolve_ref
from bibikit.spec.model import SpecModel
from bibikit.spec.python_files import PythonFile, PythonSource
from bibikit.spec.sourcemap import Parsed, PathKey, SourceMap, dotted
from bibikit.spec.versions import FORMAT_KEY, FORMAT_VERSION, migrate, read_version

if TYPE_CHECKING:
    from bibikit.spec.data_files import DataListing

XML_SUFFIXES = (".exc", ".bibi", ".xml")
YAML_SUFFIXES = (".yaml", ".yml")
JSON_SUFFIXES = (".json",)
"""NRP-core's ``simulation_config.json`` (:mod:`bibikit.spec.nrpcore`)."""


@dataclass(frozen=True)
class SpecFile:
    """One file of a spec, as attached to recordings.

    Args:
        relpath: posix path relative to the spec root.
        sha256: hex digest of ``data``.
        data: the file's bytes.
    """

    relpath: str
    sha256: str
    data: bytes


@dataclass
class Spec:
    """A validated spec: the model, its files, warnings, and where each node was written."""

    model: SpecModel
    root: Path
    files: list[SpecFile]
    warnings: list[Diagnostic]
    source_map: SourceMap
    entry: str
    overrides: tuple[str, ...] = ()
    documents: tuple[str, ...] = ()
    library: tuple[SpecFile, ...] = ()
    """Files of bibikit's model library the spec uses (``<robot>/<file>``; not spec files, so
    not in :attr:`digest`, but attached to recordings)."""
    _paths: dict[int, PathKey] = field(default_factory=dict, repr=False)

    @property
    def digest(self) -> str:
        """``sha256:`` over the files sorted by relpath (relpath, NUL, size, NUL, bytes each)."""
        h = hashlib.sha256()
        for f in sorted(self.files, key=lambda f: f.relpath):
            h.update(f.relpath.encode("utf-8") + b"\0" + str(len(f.data)).encode() + b"\0")
            h.update(f.data)
        return "sha256:" + h.hexdigest()

    @property
    def attachments(self) -> tuple[tuple[str, bytes], ...]:
        """(relpath, bytes) of what a recording attaches: the spec's files, then the library
        files it uses (a replay rebuilds the run from them)."""
        return tuple((f.relpath, f.data) for f in (*self.files, *self.library))

    def resolve(self, ref: str) -> Path:
        """The absolute path of a file reference of the spec (TF ``src``, robot ``model``):
        relative to the spec folder, as the NRP resolved them relative to the experiment
        folder (also when the BIBI sits in a subfolder)."""
        return resolve_ref(self.root, self.root, ref).path

    def robot_model(self, ref: str) -> Path:
        """The robot model file ``ref`` names: in the spec folder, else in the library."""
        from bibikit.spec.library import library_model

        path = self.resolve(ref)
        if path.is_file():
            return path
        found = library_model(ref)
        if found is None:
            raise KeyError(f"{ref} is neither a file of the spec nor a library robot")
        return found[1]

    def read(self, ref: str) -> bytes:
        """The bytes of a file the spec references, as they were checked, size-capped and
        digested when it was loaded (what runs is what was checked and recorded).

        Raises:
            KeyError: when the spec's files hold no such file.
        """
        relpath = resolve_ref(self.root, self.root, ref).relpath
        for file in self.files:
            if file.relpath == relpath:
                return file.data
        raise KeyError(f"{ref} is not one of the spec's files")

    @property
    def entry_relpath(self) -> str:
        """The file the spec was loaded from, relative to its folder."""
        return self.documents[0] if self.documents else ""

    def path_of(self, node: BaseModel) -> PathKey | None:
        """The model path of a node of :attr:`model` (compared by identity)."""
        if not self._paths:
            _index(self.model, (), self._paths)
        return self._paths.get(id(node))

    def location(self, node: BaseModel | str | Sequence[str | int]) -> Location:
        """Where a model node (or a path, dotted or as a tuple) was written."""
        if isinstance(node, BaseModel):
            path = self.path_of(node) or ()
        elif isinstance(node, str):
            path = _parse_dotted(node)
        else:
            path = tuple(node)
        return self.source_map.locate(path, Location(self.entry))


def _index(node: Any, path: PathKey, out: dict[int, PathKey]) -> None:
    if isinstance(node, BaseModel):
        out[id(node)] = path
        for name in type(node).model_fields:
            _index(getattr(node, name), path + (name,), out)
    elif isinstance(node, list):
        for i, item in enumerate(node):
            _index(item, path + (i,), out)


def _parse_dotted(text: str) -> PathKey:
    parts: list[str | int] = []
    for chunk in text.replace("[", ".[").split("."):
        if not chunk:
            continue
        if chunk.startswith("[") and chunk.endswith("]") and chunk[1:-1].isdigit():
            parts.append(int(chunk[1:-1]))
        elif chunk.isdigit():
            parts.append(int(chunk))
        else:
            parts.append(chunk)
    return tuple(parts)


@dataclass
class _Context:
    """What loading has gathered so far."""

    root: Path
    entry: str
    where: SourceMap = field(default_factory=SourceMap)
    problems: list[Diagnostic] = field(default_factory=list)
    files: dict[str, SpecFile] = field(default_factory=dict)
    documents: list[str] = field(default_factory=list)
    library: dict[str, SpecFile] = field(default_factory=dict)
    python: list[PythonSource] = field(default_factory=list)
    """The Python the spec would run, as the checks read it."""
    data: list[DataListing] = field(default_factory=list)
    """The data files the spec declares, as the checks read them."""

    def add_file(self, relpath: str, data: bytes) -> None:
        self.files.setdefault(relpath, SpecFile(relpath, hashlib.sha256(data).hexdigest(), data))

    def add_library_file(self, name: str, data: bytes) -> None:
        """A file of bibikit's model library the spec uses (``<robot>/<file>``)."""
        self.library.setdefault(name, SpecFile(name, hashlib.sha256(data).hexdigest(), data))


def parse_file(path: Path, shown: str) -> tuple[Parsed, bytes | None]:
    """Read and parse one spec file (XML, YAML or NRP-core's JSON by suffix)."""
    try:
        data = read_capped(path)
    except ReadFailure as failure:
        return Parsed(None, SourceMap(), [make(Location(shown), "", str(failure))]), None
    if path.suffix.lower() in JSON_SUFFIXES:
        from bibikit.spec.nrpcore.reading import parse_config

        return parse_config(data, shown), data
    if path.suffix.lower() in YAML_SUFFIXES:
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as error:
            return (
                Parsed(None, SourceMap(), [make(Location(shown), "", f"not UTF-8: {error}")]),
                data,
            )
        from bibikit.spec.yaml_codec import parse_yaml

        return parse_yaml(text, shown), data
    from bibikit.spec.xml_reader import parse_xml

    return parse_xml(data, shown), data


def check_spec_path(path: Path) -> None:
    """Raise a usage error (exit code 2) unless ``path`` is an existing spec file."""
    if path.suffix.lower() not in XML_SUFFIXES + YAML_SUFFIXES + JSON_SUFFIXES:
        raise UserError(
            f"'{path}' is not a spec file",
            hint="give an .exc, a .bibi, a YAML (.yaml/.yml) spec or an NRP-core "
            "simulation_config.json",
            exit_code=2,
        )
    if not path.exists():
        raise UserError(f"'{path}' does not exist", exit_code=2)


def collect(path: Path, overrides: Sequence[str] = ()) -> tuple[SpecModel | None, _Context]:
    """Parse the spec at ``path`` and its BIBI, apply overrides, build the model.

    Returns the model (``None`` when it could not be built) and the loading context with
    every problem found so far.
    """
    path = Path(path)
    check_spec_path(path)
    root = path.resolve().parent
    ctx = _Context(root=root, entry=display_name(path))
    parsed, raw = parse_file(path, ctx.entry)
    ctx.problems.extend(parsed.problems)
    if raw is not None:
        ctx.add_file(path.resolve().relative_to(root).as_posix(), raw)
        ctx.documents.append(path.resolve().relative_to(root).as_posix())
    if parsed.data is None:
        return None, ctx
    data = parsed.data
    if not isinstance(data, dict):
        ctx.problems.append(
            make(
                Location(ctx.entry), "", "a spec must be a mapping with 'experiment' and/or 'bibi'"
            )
        )
        return None, ctx
    ctx.where.update(parsed.where)
    version = _version(data, ctx)
    bibi_version = _follow_bibi(data, path, ctx)
    if version is not None and bibi_version is not None:
        version = min(version, bibi_version)
        if version < FORMAT_VERSION:
            ctx.problems.extend(migrate(data, version, root, _version_location(ctx)))
    for index, text in enumerate(overrides):
        _apply_override(data, text, index, ctx)
    try:
        model = SpecModel.model_validate(data)
    except ValidationError as error:
        from bibikit.spec.validation_errors import from_validation_error

        ctx.problems.extend(_spelled(ctx, from_validation_error(error, data, ctx.where,
                                                                Location(ctx.entry))))
        return None, ctx
    return model, ctx


def _spelled(ctx: _Context, problems: list[Diagnostic]) -> list[Diagnostic]:
    """Diagnostics of the model of a JSON spec name its JSON paths (NRP-core's keys)."""
    if not ctx.entry.lower().endswith(JSON_SUFFIXES):
        return problems
    from bibikit.spec.nrpcore.reading import spell

    return spell(problems, ctx.entry)


def _checked(model: SpecModel, ctx: _Context) -> list[Diagnostic]:
    """Every cross-reference, timing and file check of ``model`` (bibikit.spec.checks)."""
    from bibikit.spec.checks import check_all

    return _spelled(ctx, check_all(model, ctx))


def _version(data: dict[str, Any], ctx: _Context) -> int | None:
    """The format version a document declares (popped from its data), None if invalid."""
    version, problems = read_version(data, _version_location(ctx))
    ctx.problems.extend(problems)
    return version


def _version_location(ctx: _Context) -> Location:
    return ctx.where.locate((FORMAT_KEY,), Location(ctx.entry))


def _follow_bibi(data: dict[str, Any], path: Path, ctx: _Context) -> int | None:
    """Read the BIBI the ExD references into ``data["bibi"]``; its format version (the
    ExD's own when there is no separate BIBI)."""
    experiment = data.get("experiment")
    if not isinstance(experiment, dict):
        return FORMAT_VERSION
    conf = experiment.get("bibi_conf")
    src = conf.get("src") if isinstance(conf, dict) else None
    if not isinstance(src, str):
        return FORMAT_VERSION
    where = ctx.where.locate(("experiment", "bibi_conf", "src"), Location(ctx.entry))
    at = "experiment.bibi_conf.src"
    if "bibi" in data:
        ctx.problems.append(
            make(
                where,
                at,
                "the BIBI is given both inline ('bibi') and by reference",
                "keep one of them",
            )
        )
        return FORMAT_VERSION
    try:
        resolved = resolve_ref(ctx.root, path.resolve().parent, src)
    except EscapesRoot as escape:
        ctx.problems.append(
            make(
                where,
                at,
                f"reference escapes the spec folder: {escape}",
                "keep every file of a spec inside the folder of its .exc/.yaml",
            )
        )
        return FORMAT_VERSION
    if not resolved.path.exists():
        plain_nrp = not (
            experiment.get("events")
            or (
                isinstance(experiment.get("environment"), dict)
                and experiment["environment"].get("world")
            )
        )
        severity = "warning" if plain_nrp else "error"
        note = " (an NRP experiment: only its ExD is checked)" if plain_nrp else ""
        ctx.problems.append(
            make(where, at, f"BIBI file '{src}' does not exist{note}", severity=severity)
        )
        return FORMAT_VERSION
    shown = display_name(resolved.path)
    parsed, raw = parse_file(resolved.path, shown)
    ctx.problems.extend(parsed.problems)
    if raw is not None:
        ctx.add_file(resolved.relpath, raw)
        ctx.documents.append(resolved.relpath)
    if not isinstance(parsed.data, dict):
        return FORMAT_VERSION
    version, problems = read_version(parsed.data, Location(shown))
    ctx.problems.extend(problems)
    if "bibi" not in parsed.data or set(parsed.data) - {"bibi"}:
        ctx.problems.append(make(where, at, f"'{src}' is not a BIBI file"))
        return version
    data["bibi"] = parsed.data["bibi"]
    ctx.where.update(parsed.where)
    return version


def _apply_override(data: dict[str, Any], text: str, index: int, ctx: _Context) -> None:
    import yaml

    where = Location(f"--set {text}", 1, 1)
    key, sep, raw = text.partition("=")
    if not sep or not key.strip():
        ctx.problems.append(
            make(where, "", f"override '{text}' is not KEY=VALUE", "e.g. --set experiment.seed=3")
        )
        return
    path = _parse_dotted(key.strip())
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError:
        value = raw
    node: Any = data
    for depth, part in enumerate(path[:-1]):
        nxt = node[part] if _has(node, part) else None
        if nxt is None:
            if isinstance(node, dict) and isinstance(part, str):
                nxt = {}
                node[part] = nxt
            else:
                ctx.problems.append(
                    make(where, dotted(path[: depth + 1]), f"override path '{key}' does not exist")
                )
                return
        node = nxt
    last = path[-1]
    if (
        isinstance(node, dict)
        and isinstance(last, str)
        or isinstance(node, list)
        and isinstance(last, int)
        and 0 <= last < len(node)
    ):
        node[last] = value
    else:
        ctx.problems.append(make(where, dotted(path), f"override path '{key}' does not exist"))
        return
    ctx.where.set(path, where)


def _has(node: Any, part: str | int) -> bool:
    if isinstance(node, dict):
        return part in node
    return isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node)


def validate(path: str | Path, overrides: Overrides = ()) -> list[Diagnostic]:
    """Every problem of the spec at ``path`` (errors and warnings), sorted; never raises for
    a user's mistake (a path that is no spec file is one error diagnostic)."""
    return inspect(path, overrides)[0]


class Inspection(NamedTuple):
    """What ``bibikit validate`` reports of a spec."""

    diagnostics: list[Diagnostic]
    python: list[PythonFile]
    """The Python the spec would run, with the restricted policy's verdict on each."""
    data: list[DataListing]
    """The data files it declares (those that passed their checks)."""


def inspect(path: Path, overrides: Sequence[str] = ()) -> Inspection:
    """What ``bibikit validate`` reports: :func:`validate`'s diagnostics, the Python the spec
    would run with the restricted policy's verdict on each, and its data files (nothing is
    executed)."""
    try:
        model, ctx = collect(Path(path), override_texts(overrides))
    except UserError as error:
        return Inspection([make(Location(str(path)), "", error.message, error.hint)], [], [])
    if model is not None:
        ctx.problems.extend(_checked(model, ctx))
    python: list[PythonFile] = []
    if ctx.python:
        from bibikit.spec.python_files import inspect_source

        python = [inspect_source(source) for source in ctx.python]
    return Inspection(sorted(_dedupe(ctx.problems), key=sort_key), python, ctx.data)


def _dedupe(problems: list[Diagnostic]) -> list[Diagnostic]:
    seen: set[Diagnostic] = set()
    out = []
    for p in problems:
        if p not in seen:
            seen.add(p)
            out.append(p)
    return out


Overrides = Sequence[str] | Mapping[str, Any]
"""``dotted.key=VALUE`` strings (VALUE parsed as YAML, as ``--set`` takes them), or a dict
``{dotted.key: value}``."""


def override_texts(overrides: Overrides) -> tuple[str, ...]:
    """Overrides as ``dotted.key=VALUE`` strings (a dict's values written as JSON, which YAML
    reads back as the same value), the form recorded in manifests."""
    if isinstance(overrides, Mapping):
        return tuple(f"{key}={json.dumps(value)}" for key, value in overrides.items())
    if isinstance(overrides, str):
        raise TypeError("overrides: give a list of 'key=VALUE' strings or a dict, not a str")
    return tuple(overrides)


def load(path: str | Path, overrides: Overrides = ()) -> Spec:
    """Load, validate and resolve the spec at ``path``.

    Args:
        path: an .exc, a .bibi or a YAML spec.
        overrides: applied before validation: ``["experiment.seed=3"]`` (VALUE parsed as
            YAML, as ``bibikit run --set`` takes them) or ``{"experiment.seed": 3}``.

    Raises:
        SpecError: with every diagnostic, when there is at least one error.
    """
    overrides = override_texts(overrides)
    model, ctx = collect(Path(path), overrides)
    if model is not None:
        ctx.problems.extend(_checked(model, ctx))
    problems = sorted(_dedupe(ctx.problems), key=sort_key)
    if model is None or any(p.severity == "error" for p in problems):
        raise SpecError(problems)
    return Spec(
        model=model,
        root=ctx.root,
        files=sorted(ctx.files.values(), key=lambda f: f.relpath),
        warnings=problems,
        source_map=ctx.where,
        entry=ctx.entry,
        overrides=tuple(overrides),
        documents=tuple(ctx.documents),
        library=tuple(sorted(ctx.library.values(), key=lambda f: f.relpath)),
    )
