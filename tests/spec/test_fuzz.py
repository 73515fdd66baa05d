"""Property-based fuzzing: any mutation that makes a valid spec invalid gives errors with a
location inside the spec's files, and never an exception (a traceback for the user)."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lxml import etree

from bibikit.spec import validate
from bibikit.spec.convert import convert

from .conftest import BALANCER

SPEC_FILES = ("balancer.yaml", "balancer.bibi.yaml")


def _nodes(data: Any, path: tuple = ()) -> list[tuple[tuple, Any]]:
    """Every (path, node) of plain YAML data."""
    out = [(path, data)]
    if isinstance(data, dict):
        for key, value in data.items():
            out += _nodes(value, path + (key,))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            out += _nodes(value, path + (index,))
    return out


def _set(data: Any, path: tuple, value: Any) -> None:
    for part in path[:-1]:
        data = data[part]
    data[path[-1]] = value


def _assert_errors_located(folder: Path, entry: str) -> None:
    diagnostics = validate(folder / entry)
    errors = [d for d in diagnostics if d.severity == "error"]
    assert errors, "the mutated spec was accepted"
    for d in errors:
        assert d.line >= 1 and d.column >= 1
        assert d.file.startswith("--set") or Path(d.file).resolve().parent == folder.resolve()


@settings(max_examples=35, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    file_index=st.integers(0, 1),
    pick=st.integers(0, 10_000),
    mutation=st.sampled_from(["unknown_key", "dict_for_scalar", "nested_list_for_scalar"]),
)
def test_mutated_yaml_is_rejected_with_a_location(file_index: int, pick: int, mutation: str):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "spec"
        shutil.copytree(BALANCER, folder)
        target = folder / SPEC_FILES[file_index]
        data = yaml.safe_load(target.read_text())
        if mutation == "unknown_key":
            mappings = [p for p, n in _nodes(data) if isinstance(n, dict)]
            path = mappings[pick % len(mappings)]
            node = data
            for part in path:
                node = node[part]
            node["zzz_unknown"] = 1.0
        else:
            leaves = [p for p, n in _nodes(data) if p and not isinstance(n, (dict, list))]
            path = leaves[pick % len(leaves)]
            _set(data, path, {"bad": 1} if mutation == "dict_for_scalar" else [[1]])
        target.write_text(yaml.safe_dump(data, sort_keys=False))
        _assert_errors_located(folder, "balancer.yaml")


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(file_index=st.integers(0, 1), pick=st.integers(0, 10_000))
def test_mutated_xml_is_rejected_with_a_location(file_index: int, pick: int):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "spec"
        convert(BALANCER / "balancer.yaml", "xml", folder)
        target = folder / ("balancer.exc", "balancer.bibi")[file_index]
        tree = etree.fromstring(target.read_bytes())
        elements = [el for el in tree.iter() if isinstance(el.tag, str)]
        elements[pick % len(elements)].set("zzz_unknown", "1")
        target.write_bytes(etree.tostring(tree))
        _assert_errors_located(folder, "balancer.exc")
