"""The tag and attribute column scans find what the regular expressions they replace find."""

from __future__ import annotations

import re

from hypothesis import given, settings
from hypothesis import strategies as st

from bibikit.spec.xml_columns import attribute_start, tag_start

# characters that matter to the patterns (word, name, prefix, space, '=', '<') and others
_TEXT = st.text(alphabet="<>:=ab_.-1é \t\"'/x", max_size=40)
_NAME = st.text(alphabet="ab_.-1é", min_size=1, max_size=4)


def _regex_tag(text: str, name: str) -> int | None:
    found = re.search(r"<([\w.-]+:)?" + re.escape(name) + r"\b", text)
    return found.start() if found else None


def _regex_attribute(text: str, name: str) -> int | None:
    found = re.search(r"(?<![\w:.-])([\w.-]+:)?" + re.escape(name) + r"\s*=", text)
    return found.start() if found else None


@settings(max_examples=600, deadline=None)
@given(_TEXT, _NAME)
def test_tag_start_matches_the_regex(text: str, name: str) -> None:
    assert tag_start(text, name) == _regex_tag(text, name)


@settings(max_examples=600, deadline=None)
@given(_TEXT, _NAME)
def test_attribute_start_matches_the_regex(text: str, name: str) -> None:
    assert attribute_start(text, name) == _regex_attribute(text, name)


def test_real_lines() -> None:
    line = '  <bk:population name="motor" bibi:size="4" xsi:type="x" sized = "1"/>'
    for name in ("population", "pop", "name", "size", "type", "sized", "motor"):
        assert tag_start(line, name) == _regex_tag(line, name)
        assert attribute_start(line, name) == _regex_attribute(line, name)
    assert tag_start(line, "population") == 2
    assert attribute_start(line, "size") == line.index("bibi:size")
