"""The committed JSON Schema matches the model, and YAML specs validate against it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import yaml

from bibikit.spec.schema import SCHEMA_FILE, is_current, schema_text

from .conftest import BALANCER, REPO


def test_committed_schema_is_current() -> None:
    assert is_current(REPO / "schemas"), "schemas/ is stale: run 'bibikit schema'"


def test_schema_says_generated() -> None:
    schema = json.loads(schema_text())
    assert "Do not edit" in schema["$comment"]


def test_yaml_specs_validate_against_the_schema() -> None:
    schema = json.loads(schema_text())
    merged = {
        **yaml.safe_load((BALANCER / "balancer.yaml").read_text()),
        **yaml.safe_load((BALANCER / "balancer.bibi.yaml").read_text()),
    }
    jsonschema.validate(merged, schema)
    merged["bibi"]["brain"]["populations"][0]["sise"] = 3
    try:
        jsonschema.validate(merged, schema)
    except jsonschema.ValidationError as error:
        assert "sise" in error.message
    else:
        raise AssertionError("the schema accepted an unknown key")


def test_schema_check_command(tmp_path: Path) -> None:
    code = "import sys; from bibikit.cli import main; sys.argv = ['bibikit', *sys.argv[1:]]; main()"

    def run(*args: str) -> int:
        done = subprocess.run([sys.executable, "-c", code, "schema", *args], check=False)
        return done.returncode

    assert run("--out", str(tmp_path), "--check") == 1
    assert run("--out", str(tmp_path)) == 0
    assert (tmp_path / SCHEMA_FILE).read_text() == schema_text()
    assert run("--out", str(tmp_path), "--check") == 0
