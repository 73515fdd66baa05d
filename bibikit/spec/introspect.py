"""What a model field holds, read from its type annotation, for the codecs and the checks.

The XML codec needs to know, per field, whether it is an attribute (a scalar or a list of
scalars), a child element (a model or a dict), or repeated child elements (a list of models).
"""

from __future__ import annotations

import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Union

from pydantic import BaseModel

from bibikit.spec.model import NeuronRef


@dataclass(frozen=True)
class Shape:
    """How a field is spelled.

    Args:
        kind: ``scalar``, ``scalars`` (list/tuple of scalars), ``model``, ``models`` (list of
            models), ``dict`` (name → scalar), or ``choice`` (a scalar or one of ``models``).
        models: the candidate model classes (one unless the field is a union).
    """

    kind: str
    models: tuple[type[BaseModel], ...] = ()


def _strip(tp: Any) -> Any:
    while typing.get_origin(tp) is typing.Annotated:
        tp = typing.get_args(tp)[0]
    return tp


def _members(tp: Any) -> list[Any]:
    tp = _strip(tp)
    if typing.get_origin(tp) in (Union, types.UnionType):
        out: list[Any] = []
        for arg in typing.get_args(tp):
            out.extend(_members(arg))
        return [m for m in out if m is not type(None)]
    return [tp]


def _is_model(tp: Any) -> bool:
    # the MRO, not issubclass: pydantic's metaclass is an ABCMeta, whose first subclass check
    # of each type costs ~40 us (its caches), and a spec's reading asks of ~150 annotations
    return isinstance(tp, type) and BaseModel in tp.__mro__ and tp is not NeuronRef


def shape_of(annotation: Any) -> Shape:
    """The :class:`Shape` of a field annotation."""
    members = _members(annotation)
    models = tuple(m for m in members if _is_model(m))
    if len(members) == 1:
        tp = members[0]
        origin = typing.get_origin(tp)
        if origin in (list, tuple):
            inner = [m for a in typing.get_args(tp) if a is not Ellipsis for m in _members(a)]
            inner_models = tuple(m for m in inner if _is_model(m))
            return Shape("models", inner_models) if inner_models else Shape("scalars")
        if origin is dict:
            return Shape("dict")
    if models and len(models) == len(members):
        return Shape("model", models)
    if models:
        return Shape("choice", models)
    return Shape("scalar")


def field_names(cls: type[BaseModel]) -> dict[str, str]:
    """Spelled name (alias or name) → attribute name, for every field of ``cls``."""
    return {(f.alias or name): name for name, f in cls.model_fields.items()}


def literal_value(cls: type[BaseModel], name: str) -> str | None:
    """The single literal value of field ``name`` (a discriminator), if it is one."""
    field = cls.model_fields.get(name)
    if field is None:
        return None
    tp = _strip(field.annotation)
    if typing.get_origin(tp) is Literal and len(typing.get_args(tp)) == 1:
        return typing.get_args(tp)[0]
    return None


def pick_model(candidates: tuple[type[BaseModel], ...], keys: set[str]) -> type[BaseModel]:
    """The candidate a dict with ``keys`` (and discriminator values) most likely is."""
    for cls in candidates:
        names = set(field_names(cls))
        if keys and keys <= names:
            return cls
    return candidates[0]


def field_at(
    root: type[BaseModel], path: tuple[Any, ...], data: Any
) -> tuple[type[BaseModel], str] | None:
    """The model class that owns the last key of ``path`` in ``data``, and that key."""
    candidates: tuple[type[BaseModel], ...] = (root,)
    for position, part in enumerate(path):
        if isinstance(part, int):
            data = data[part] if isinstance(data, list) and 0 <= part < len(data) else None
            continue
        if not candidates:
            return None
        cls = _choose(candidates, data)
        names = field_names(cls)
        if part not in names or position == len(path) - 1:
            return (cls, str(part))
        data = data.get(part) if isinstance(data, dict) else None
        candidates = shape_of(cls.model_fields[names[part]].annotation).models
    return None


def _choose(candidates: tuple[type[BaseModel], ...], item: Any) -> type[BaseModel]:
    if len(candidates) > 1 and isinstance(item, dict):
        for cls in candidates:
            for name in field_names(cls):
                value = literal_value(cls, name)
                if value is not None and item.get(name) == value:
                    return cls
        return pick_model(candidates, set(item))
    return candidates[0]
