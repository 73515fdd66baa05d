"""NRP compatibility, measured: every .exc and .bibi of the NRP corpus validates (exit 0).

What bibikit cannot run (Gazebo worlds, PyNN brain scripts, SMACH, 2018 XML TFs) and the
models that lived in the NRP Models repository must be warnings, not errors.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from bibikit.spec import load, validate

from .conftest import CORPUS, corpus_specs

SPECS = corpus_specs()


def test_corpus_is_there() -> None:
    assert len(SPECS) >= 20, f"NRP corpus not found under {CORPUS}"


@pytest.mark.parametrize("path", SPECS, ids=lambda p: str(p.relative_to(CORPUS)))
def test_corpus_spec_has_no_errors(path) -> None:
    errors = [d.render() for d in validate(path) if d.severity == "error"]
    assert errors == []


def test_missing_nrp_models_are_named_in_warnings() -> None:
    spec = load(CORPUS / "braitenberg_husky" / "ExDXMLExample.exc")
    text = "\n".join(d.render() for d in spec.warnings)
    assert "brain script 'brain_model/braitenberg.py' (not present" in text
    assert "Gazebo robot model 'husky_model/model.sdf' (not present" in text
    assert "Gazebo world 'virtual_room_lausanne/virtual_room.sdf' (not present" in text


def test_unsupported_features_are_warned() -> None:
    smach = load(CORPUS / "demo_husky_sbc" / "ExDDemoHuskySBC.exc")
    assert any("does not run state machines" in d.message for d in smach.warnings)
    xml_tfs = load(CORPUS / "demo_husky_sbc" / "v2018-06_xml_tfs" / "milestone2.bibi")
    assert sum("XML transfer functions" in d.message for d in xml_tfs.warnings) == 4
    unseeded = load(CORPUS / "manipulation_RL" / "ExDManipulationRL.exc")
    assert [d.line for d in unseeded.warnings if "unseeded random" in d.message] == [16]


def test_corpus_model_content() -> None:
    spec = load(CORPUS / "manipulation_RL" / "ExDManipulationRL.exc")
    bibi = spec.model.bibi
    assert [(s.population, s.from_, s.to) for s in bibi.brain_model.populations] == [
        ("sensors", 0, 90),
        ("dopamine", 90, 92),
        ("actors", 92, 94),
        ("plot", 0, 94),
    ]
    assert [tf.src for tf in bibi.transfer_functions][:2] == [
        "update_target_angle.py",
        "trigger_dopamine.py",
    ]
    relpaths = [f.relpath for f in spec.files]
    assert "propagate_motor_commands.py" in relpaths
    assert "manipulation_reinforcement_learning.bibi" in relpaths


def test_cli_exit_0_on_a_corpus_experiment() -> None:
    code = "import sys; from bibikit.cli import main; sys.argv = ['bibikit', *sys.argv[1:]]; main()"
    path = (
        CORPUS / "braitenberg_husky_holodeck_all_devices" / "ExDXMLExample_holodeck_all_devices.exc"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, "validate", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert ": warning: " in done.stdout
