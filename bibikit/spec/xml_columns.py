"""Where on a line of XML source a tag or an attribute starts (lxml gives only the line).

Plain string scans, not one regular expression per name: a spec names some hundred distinct
elements and attributes, and compiling a pattern for each cost ``bibikit validate`` ~5 ms.
They find what these patterns would, at the same (0-based) position::

    tag:        <([\\w.-]+:)?NAME\\b                 (an optional namespace prefix)
    attribute:  (?<![\\w:.-])([\\w.-]+:)?NAME\\s*=
"""

from __future__ import annotations

import re

_PREFIX = re.compile(r"[\w.-]+:")


def _word(char: str) -> bool:
    """Whether ``char`` is a regex ``\\w`` character."""
    return char.isalnum() or char == "_"


def _name_char(char: str) -> bool:
    return _word(char) or char in ".-"


def _ends_word(text: str, end: int) -> bool:
    """Whether a regex ``\\b`` holds at ``end`` (``end`` > 0)."""
    return _word(text[end - 1]) != (end < len(text) and _word(text[end]))


def _name_at(text: str, at: int, name: str) -> bool:
    return text.startswith(name, at) and _ends_word(text, at + len(name))


def tag_start(text: str, name: str) -> int | None:
    """The index of the first ``<`` opening a tag called ``name`` (any prefix) in ``text``."""
    start = text.find("<")
    while start != -1:
        prefix = _PREFIX.match(text, start + 1)
        if _name_at(text, start + 1, name) or (prefix and _name_at(text, prefix.end(), name)):
            return start
        start = text.find("<", start + 1)
    return None


def attribute_start(text: str, name: str) -> int | None:
    """The index where the first attribute ``name=`` (any prefix) in ``text`` starts."""
    at = text.find(name)
    while at != -1:
        start = _attribute_at(text, at, name)
        if start is not None:
            return start
        at = text.find(name, at + 1)
    return None


def _attribute_at(text: str, at: int, name: str) -> int | None:
    """Where the attribute whose name ``name`` is found at ``at`` starts, if it is one."""
    end = at + len(name)
    while end < len(text) and text[end].isspace():
        end += 1
    if end == len(text) or text[end] != "=":
        return None
    start = at
    if at > 0 and text[at - 1] == ":":
        start = at - 1
        while start > 0 and _name_char(text[start - 1]):
            start -= 1
        if start == at - 1:
            return None
    if start > 0 and (_name_char(text[start - 1]) or text[start - 1] == ":"):
        return None
    return start
