"""pydantic validation errors → diagnostics at the file, line and column the user wrote.

pydantic's ``loc`` mixes data keys with union branch tags; walking it through the data keeps
only the real keys, which index the source map.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from bibikit.spec.diagnostics import Diagnostic, Location, did_you_mean, make
from bibikit.spec.introspect import field_at, field_names
from bibikit.spec.model import SpecModel
from bibikit.spec.sourcemap import PathKey, SourceMap, dotted

XML_FILES = (".exc", ".bibi", ".xml")


def data_path(loc: tuple[Any, ...], data: Any) -> PathKey:
    """The part of ``loc`` that names keys and indices present in ``data`` (plus a last,
    missing key)."""
    out: list[str | int] = []
    node = data
    for position, part in enumerate(loc):
        last = position == len(loc) - 1
        if (
            isinstance(node, dict)
            and part in node
            or isinstance(node, list)
            and isinstance(part, int)
            and 0 <= part < len(node)
        ):
            out.append(part)
            node = node[part]
        elif last and isinstance(node, dict) and isinstance(part, str):
            out.append(part)
    return tuple(out)


def _show(value: Any) -> str:
    if isinstance(value, (dict, list)):
        return "a mapping" if isinstance(value, dict) else "a list"
    return repr(value)


def from_validation_error(
    error: ValidationError, data: Any, where: SourceMap, default: Location
) -> list[Diagnostic]:
    """One diagnostic per distinct problem in ``error``."""
    out: list[Diagnostic] = []
    seen: set[tuple[PathKey, str]] = set()
    for item in error.errors(include_url=False):
        path = data_path(tuple(item["loc"]), data)
        kind = item["type"]
        name = str(path[-1]) if path and isinstance(path[-1], str) else ""
        hint = None
        ctx = item.get("ctx") or {}
        at = where.locate(path[:-1] if kind == "missing" else path, default)
        if kind == "extra_forbidden":
            noun = "attribute" if at.file.endswith(XML_FILES) else "field"
            message = f"unknown {noun} '{name}'"
            owner = field_at(SpecModel, path, data)
            if owner is not None:
                hint = did_you_mean(name, [n for n in field_names(owner[0]) if n != name])
        elif kind == "missing":
            message = f"missing required field '{name}'"
        elif kind == "union_tag_invalid":
            tags = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
            message = (
                f"unknown {ctx.get('discriminator', 'kind').strip(chr(39))} '{ctx.get('tag')}'"
            )
            hint = did_you_mean(str(ctx.get("tag")), tags)
        elif kind == "union_tag_not_found":
            disc = str(ctx.get("discriminator", "kind")).strip("'")
            message = f"missing '{disc}'"
            owner = field_at(SpecModel, path, data)
            hint = f"say which kind this is with '{disc}: ...'" if owner else None
        elif kind == "literal_error":
            message = f"{name}: invalid value {_show(item.get('input'))}"
            hint = "valid: " + str(ctx.get("expected", ""))
        else:
            text = item["msg"]
            text = text[0].lower() + text[1:]
            text = text.removeprefix("value error, ")
            subject = f"{name}: " if name else ""
            shown = "" if kind == "value_error" else f", got {_show(item.get('input'))}"
            message = f"{subject}{text}{shown}"
        key = (path, message)
        if key in seen:
            continue
        seen.add(key)
        out.append(make(at, dotted(path), message, hint))
    return out
