"""``bibikit run`` on NRP experiments whose brain is a PyNN script: a script of the experiment
on a bibikit robot (the same digest on both engines), the NRP's Braitenberg brain from
bibikit's library with no body (the same digest on both engines), and replay from the
recording alone."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from bibikit.errors import UserError
from bibikit.record import read_attachments, read_messages
from bibikit.runtime import replay as replay_module
from tests.runtime.helpers import run_spec


DATA = Path(__file__).parent / "data"
CURR = DATA / "curr_brain" / "curr_brain.exc"
BRAITENBERG = DATA / "braitenberg_brain_only" / "braitenberg.exc"


def _spikes(path: Path, topic: str) -> int:
    return sum(len(m["neurons"]) for t, _, m in read_messages(path) if t == topic)


@pytest.mark.nest
def test_a_brain_script_on_a_robot_records_the_same_digest_on_both_engines(tmp_path) -> None:
    runs = {engine: run_spec(CURR, tmp_path / f"{engine}.mcap", duration=2.0, engine=engine)
            for engine in ("numpy", "nest")}
    assert runs["numpy"].digest == runs["nest"].digest
    recording = tmp_path / "numpy.mcap"
    assert _spikes(recording, "/brain/cells/spikes") > 100  # sensors and actors
    assert _spikes(recording, "/brain/background/spikes") > 100  # the script's Poisson source
    assert _spikes(recording, "/brain/kick/spikes") == 4  # its SpikeSourceArray, 4 spikes
    weights = [m for t, _, m in read_messages(recording)
               if t == "/brain/sensors_to_actors/weights"]
    assert weights[0] != weights[-1]  # STDP learned
    twists = [m for t, _, m in read_messages(recording) if t == "/robot/cmd_vel"]
    assert any(m["linear"]["x"] != 0.0 for m in twists)


def test_the_cli_runs_a_brain_script_and_the_recording_replays(tmp_path) -> None:
    out = tmp_path / "run.mcap"
    done = subprocess.run([sys.executable, "-m", "bibikit", "run", str(CURR), "--out", str(out),
                           "--duration", "1", "--json"], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    assert summary["status"] == "completed" and summary["engine"] == "numpy"
    assert "brain_model/curr_brain.py" in read_attachments(out)
    assert replay_module.replay(out)["match"]


@pytest.mark.nest
def test_the_nrp_braitenberg_brain_runs_without_a_body_on_nest(tmp_path) -> None:
    out = tmp_path / "braitenberg.mcap"
    run_spec(BRAITENBERG, out, duration=2.0, engine="nest")
    assert "brain_model/braitenberg.py" in read_attachments(out)  # the library's copy
    early, late = {}, {}
    for topic, time, message in read_messages(out):
        if topic == "/brain/circuit/spikes":
            for neuron in message["neurons"]:
                counts = late if time > 1_100_000_000 else early
                counts[neuron] = counts.get(neuron, 0) + 1
    # no red: the go-on cell (5) drives the right wheel (7); red on the left: the red-left
    # sensors (0, 2) fire, inhibit the go-on cell, and the right wheel turns towards it
    assert early.get(5, 0) > 10 and late.get(5, 0) == 0
    assert late.get(0, 0) > 10 and late.get(2, 0) > 10 and late.get(7, 0) > early.get(7, 0)
    assert replay_module.replay(out)["match"]


@pytest.mark.nest
def test_the_braitenberg_brain_records_the_same_digest_on_both_engines(tmp_path) -> None:
    """Its 8 IF_cond_alpha cells and Tsodyks-Markram synapses: NEST's adaptive RKF45 and
    short-term plasticity, reproduced by the numpy engine to the last bit."""
    runs = {engine: run_spec(BRAITENBERG, tmp_path / f"{engine}.mcap", duration=2.0,
                             engine=engine) for engine in ("numpy", "nest")}
    assert runs["numpy"].digest == runs["nest"].digest
    assert _spikes(tmp_path / "numpy.mcap", "/brain/circuit/spikes") > 100


def test_recording_a_name_the_script_lacks_is_refused(tmp_path) -> None:
    with pytest.raises(UserError, match="the brain script has no population 'nope' to record"):
        run_spec(CURR, tmp_path / "x.mcap", duration=1.0,
                 overrides=("bibi.recording.voltages=[nope]",))


def test_a_period_that_is_no_whole_number_of_brain_steps_is_refused(tmp_path) -> None:
    folder = tmp_path / "curr_brain"
    shutil.copytree(CURR.parent, folder)
    brain = folder / "brain_model" / "curr_brain.py"
    brain.write_text(brain.read_text().replace("timestep=0.1, min_delay=0.1",
                                               "timestep=0.3, min_delay=0.3"))
    with pytest.raises(UserError, match="20 ms is not a whole number of the brain's 0.3 ms"):
        run_spec(folder / CURR.name, tmp_path / "x.mcap", duration=1.0)
