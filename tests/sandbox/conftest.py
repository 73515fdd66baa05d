"""A spec with one brain population and one Python transfer function, written per test."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

from bibikit.record import read_messages

SPEC = """\
experiment: {name: sandbox test, timeout: 0.2, seed: 1}
bibi:
  brain:
    populations:
      - {name: cells, model: iaf_psc_alpha, size: 2, params: {I_e: 400.0}}
  transfer_functions:
    - {kind: python, src: tf.py}
"""

TF_HEAD = """\
@nrp.MapSpikeSink("cells", nrp.brain.cells, nrp.spike_recorder)
@nrp.Neuron2Robot()
def hostile(t, cells):
"""
"""The transfer function's ``def``: its body is the test's code (line 4 of tf.py on)."""


@pytest.fixture
def tf_spec(tmp_path: Path) -> Callable[[str], Path]:
    """``tf_spec(body)`` writes the spec with ``body`` as the TF's body; returns its path."""

    def write(body: str, *, top: str = "") -> Path:
        folder = tmp_path / "spec"
        folder.mkdir(exist_ok=True)
        code = top + TF_HEAD + textwrap.indent(textwrap.dedent(body).strip("\n"), "    ")
        (folder / "tf.py").write_text(code + "\n")
        (folder / "spec.yaml").write_text(SPEC)
        return folder / "spec.yaml"

    return write


def events(path: Path) -> list[dict]:
    """The experiment events of a recording."""
    return [m for topic, _, m in read_messages(path) if topic == "/experiment/events"]


BRAIN_BIBI = """\
<?xml version="1.0" encoding="UTF-8"?>
<bibi xmlns="http://schemas.humanbrainproject.eu/SP10/2014/BIBI"
      xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <brainModel>
    <file>brain.py</file>
    <populations from="0" population="cells" to="1" xsi:type="Range"/>
  </brainModel>
</bibi>
"""
BRAIN_EXC = """\
<?xml version="1.0" encoding="UTF-8"?>
<ExD xmlns="http://schemas.humanbrainproject.eu/SP10/2014/ExDConfig">
  <name>brain script test</name>
  <timeout>0.1</timeout>
  <bibiConf src="brain.bibi"/>
</ExD>
"""


@pytest.fixture
def brain_spec(tmp_path: Path) -> Callable[[str], Path]:
    """``brain_spec(script)`` writes an NRP experiment whose brain is ``script``."""

    def write(script: str) -> Path:
        folder = tmp_path / "brain"
        folder.mkdir(exist_ok=True)
        (folder / "brain.py").write_text(textwrap.dedent(script))
        (folder / "brain.bibi").write_text(BRAIN_BIBI)
        (folder / "brain.exc").write_text(BRAIN_EXC)
        return folder / "brain.exc"

    return write
