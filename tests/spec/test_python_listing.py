"""``bibikit validate`` lists the Python a spec would run, with each file's sha256 (the one
the run's manifest records) and the restricted policy's verdict, without running any of it."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

from bibikit import Experiment
from bibikit.record import read_manifest

SPEC = """\
experiment: {name: listing, timeout: 0.1, seed: 1}
bibi:
  brain:
    populations:
      - {name: cells, model: iaf_psc_alpha, size: 2}
  transfer_functions:
    - {kind: python, src: good.py}
    - {kind: python, src: bad.py}
"""
GOOD = """\
@nrp.MapSpikeSource("drive", nrp.brain.cells, nrp.poisson)
@nrp.Robot2Neuron()
def good(t, drive):
    drive.rate = 20.0
"""
BAD = """\
import os
open(MARKER, "w").write("ran")

@nrp.Robot2Neuron()
def bad(t):
    os.getcwd()
"""


def _validate(spec: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "bibikit", "validate", str(spec), *args],
                          capture_output=True, text=True, check=False)


def _spec(tmp_path: Path) -> tuple[Path, Path]:
    marker = tmp_path / "marker"
    (tmp_path / "good.py").write_text(GOOD)
    (tmp_path / "bad.py").write_text(f"MARKER = {str(marker)!r}\n" + BAD)
    (tmp_path / "spec.yaml").write_text(SPEC)
    return tmp_path / "spec.yaml", marker


def test_validate_lists_each_file_with_its_sha256_and_the_policys_verdict(tmp_path):
    spec, marker = _spec(tmp_path)
    done = _validate(spec)
    assert done.returncode == 0, done.stdout  # refused code is still a valid spec
    lines = done.stdout.splitlines()
    good = hashlib.sha256((tmp_path / "good.py").read_bytes()).hexdigest()
    bad = hashlib.sha256((tmp_path / "bad.py").read_bytes()).hexdigest()
    good_py, bad_py = tmp_path / "good.py", tmp_path / "bad.py"
    assert f"{good_py}:1:1: info: runs Python (transfer function), sha256 {good}: passes the " \
        "restricted policy (at bibi.transfer_functions[0])" in lines
    assert f"{bad_py}:1:1: info: runs Python (transfer function), sha256 {bad}: refused by " \
        "the restricted policy (2 reason(s) below): it runs only with bibikit run --trust " \
        "(at bibi.transfer_functions[1])" in lines
    assert any(line.startswith(f"{bad_py}:2:1: warning: refused by the restricted policy: "
                               "import of 'os'") for line in lines)
    assert f"{bad_py}:3:1: warning: refused by the restricted policy: 'open' reaches files " \
        "(at bibi.transfer_functions[1])" in lines
    assert lines[-1] == f"{spec}: valid (0 error(s), 2 warning(s))"
    assert not marker.exists()  # nothing ran


def test_the_json_listing_and_the_manifest_agree(tmp_path):
    spec, marker = _spec(tmp_path)
    items = json.loads(_validate(spec, "--format", "json").stdout)
    listed = {Path(item["file"]).name: item["python"] for item in items if "python" in item}
    assert listed["good.py"]["restricted"] == "passes"
    assert listed["bad.py"]["restricted"] == "refused"
    assert {item["severity"] for item in items} == {"info", "warning"}
    assert all(set(item) >= {"file", "line", "column", "path", "severity", "message", "hint"}
               for item in items)
    with Experiment(spec, out=tmp_path / "run.mcap", trust=True) as run:
        run.run()
    recorded = {entry["file"]: entry["sha256"]
                for entry in read_manifest(tmp_path / "run.mcap")["transfer_functions"]}
    assert recorded == {name: item["sha256"] for name, item in listed.items()}
    assert marker.exists()  # with trust it ran
