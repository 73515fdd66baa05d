"""Reading spec files safely: size cap, references confined to the spec's folder, XML parsed
without entities, DTDs or network.

A spec is untrusted input: it may name any path. Every reference is resolved relative to the
file that makes it and must stay inside the spec's root folder (no absolute paths, no ``..``
or symlinks out), so a recording's attachments are exactly the files the spec consists of.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lxml import etree

MAX_FILE_BYTES = 5 * 1024 * 1024


class ReadFailure(Exception):
    """A file could not be read; the message says why."""


@dataclass(frozen=True)
class Resolved:
    """A reference resolved inside the spec root.

    Args:
        path: the absolute path of the file.
        relpath: posix path relative to the spec root.
    """

    path: Path
    relpath: str


class EscapesRoot(Exception):
    """A reference points outside the spec folder."""


def read_capped(path: Path) -> bytes:
    """The bytes of ``path``; ReadFailure when missing, not a file, or over the size cap."""
    try:
        size = path.stat().st_size
    except OSError as error:
        raise ReadFailure(f"cannot read '{path.name}': {error.strerror}") from None
    if not path.is_file():
        raise ReadFailure(f"'{path.name}' is not a file")
    if size > MAX_FILE_BYTES:
        raise ReadFailure(
            f"'{path.name}' is {size} bytes, over the {MAX_FILE_BYTES // (1024 * 1024)} MB limit"
        )
    try:
        return path.read_bytes()
    except OSError as error:
        raise ReadFailure(f"cannot read '{path.name}': {error.strerror}") from None


def resolve_ref(root: Path, base_dir: Path, ref: str) -> Resolved:
    """Resolve ``ref`` relative to ``base_dir``, which must stay inside ``root``.

    Raises:
        EscapesRoot: for an absolute path, one that leads (also through a symlink) outside, or
            one no file can have (a NUL character).
    """
    if "\0" in ref:
        raise EscapesRoot(f"{ref!r} holds a NUL character, which no file name can")
    if os.path.isabs(ref) or ref.startswith("~") or (len(ref) > 1 and ref[1] == ":"):
        raise EscapesRoot(f"'{ref}' is an absolute path")
    real_root = root.resolve()
    candidate = (base_dir / ref).resolve()
    try:
        relative = candidate.relative_to(real_root)
    except ValueError:
        raise EscapesRoot(f"'{ref}' leads outside the spec folder '{root}'") from None
    return Resolved(candidate, relative.as_posix())


def xml_parser(*, remove_comments: bool = False, remove_pis: bool = False) -> etree.XMLParser:
    """The lxml parser for XML a spec brings (every XML reader of bibikit uses it): no
    entities resolved, no DTD loaded, no network, no huge trees; comments and processing
    instructions dropped when asked."""
    from lxml import etree

    return etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                           dtd_validation=False, huge_tree=False,
                           remove_comments=remove_comments, remove_pis=remove_pis)


def display_name(path: Path) -> str:
    """The path as shown in diagnostics: relative to the working directory when inside it."""
    try:
        return path.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return str(path)
