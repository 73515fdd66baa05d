"""bibikit's own library of NRP brain scripts is bibikit's code, not a spec's: byte for byte
it runs trusted in a restricted run (also unpacked from a recording); a changed copy is a
spec's Python like any other."""

from __future__ import annotations

import pytest

from bibikit import Experiment, UserError
from bibikit.spec.loader import inspect
from bibikit.spec.brain_scripts import LIBRARY

pytestmark = pytest.mark.nest

REF = "brain_model/braitenberg_directnest.py"
BIBI = """\
<?xml version="1.0" encoding="UTF-8"?>
<bibi xmlns="http://schemas.humanbrainproject.eu/SP10/2014/BIBI"
      xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <brainModel>
    <file>{ref}</file>
    <populations from="0" population="sensors" to="5" xsi:type="Range"/>
    <populations from="5" population="actors" to="8" xsi:type="Range"/>
  </brainModel>
  <mode>SynchronousDirectNestSimulation</mode>
</bibi>
"""
EXC = """\
<?xml version="1.0" encoding="UTF-8"?>
<ExD xmlns="http://schemas.humanbrainproject.eu/SP10/2014/ExDConfig">
  <name>library brain</name>
  <timeout>0.1</timeout>
  <bibiConf src="brain.bibi"/>
</ExD>
"""


def _experiment(tmp_path, script: bytes):
    (tmp_path / "brain_model").mkdir(parents=True)
    (tmp_path / REF).write_bytes(script)
    (tmp_path / "brain.bibi").write_text(BIBI.format(ref=REF))
    (tmp_path / "brain.exc").write_text(EXC)
    return tmp_path / "brain.exc"


def test_the_library_script_runs_trusted_and_a_changed_copy_is_refused(tmp_path):
    library = (LIBRARY / REF).read_bytes()
    same = _experiment(tmp_path / "same", library)
    with Experiment(same, out=tmp_path / "same.mcap", engine="nest") as run:
        assert run.run().status == "completed"
    assert [entry.source.kind for entry in inspect(same)[1]] == []  # not the spec's Python

    changed = _experiment(tmp_path / "changed", library + b"\n# changed\n")
    assert [entry.passes for entry in inspect(changed)[1]] == [False]
    with pytest.raises(UserError, match=r"braitenberg_directnest\.py:\d+: refused by the "
                                        r"restricted policy: import of 'nest'"):
        Experiment(changed, out=tmp_path / "changed.mcap", engine="nest")
