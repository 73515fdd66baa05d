"""The closed loop end to end: real pybullet, the real numpy engine, real MCAP files."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bibikit.record import read_attachments, read_manifest, read_messages, verify
from bibikit.runtime.replay import replay
from bibikit.spec.library import robot_folder
from tests.runtime.helpers import SPECS, run_spec

SELF_BALANCING = SPECS / "self_balancing_gain" / "self_balancing_gain.exc"
DECLARATIVE = SPECS / "self_balancing_gain" / "self_balancing_gain_declarative.yaml"
PID = SPECS / "pid_balancer" / "pid_balancer.yaml"


def topic_values(path: Path, topic: str) -> list[tuple[int, dict]]:
    return [(t, m) for name, t, m in read_messages(path) if name == topic]


def test_pid_baseline_stays_up_through_pushes(tmp_path):
    out = tmp_path / "pid.mcap"
    summary = run_spec(PID, out, duration=60.0)
    assert summary.events.get("fall", 0) == 0
    assert summary.events["push_start"] >= 5
    pitch = np.array([m["pitch"] for _, m in topic_values(out, "/robot/imu")])
    assert len(pitch) == 3000
    assert math.sqrt(np.mean(pitch**2)) < 0.05


def test_two_runs_same_digest_other_seed_other_digest(tmp_path):
    first = run_spec(SELF_BALANCING, tmp_path / "a.mcap", duration=2.0)
    second = run_spec(SELF_BALANCING, tmp_path / "b.mcap", duration=2.0)
    other = run_spec(SELF_BALANCING, tmp_path / "c.mcap", duration=2.0, seed=7)
    assert first.digest == second.digest
    assert other.digest != first.digest
    assert (tmp_path / "a.mcap").read_bytes() == (tmp_path / "b.mcap").read_bytes()


def test_recording_is_complete_and_valid(tmp_path):
    out = tmp_path / "run.mcap"
    summary = run_spec(SELF_BALANCING, out, duration=1.0)
    checked = verify(out)
    assert checked.ok, checked.problems
    assert checked.recorded_digest == summary.digest
    messages = list(read_messages(out))
    topics = {topic for topic, _, _ in messages}
    spiking = {topic.split("/")[2] for topic in topics if topic.endswith("/spikes")}
    populations = {"sensory_main", "motor_main", "dopamine_main", "sensory_mult",
                   "motor_mult", "dopamine_mult"}
    assert {"sensory_main", "dopamine_main"} <= spiking <= populations
    assert all(m["neurons"] for t, _, m in messages if t.endswith("/spikes"))  # none empty
    assert {"/robot/imu", "/robot/cmd_vel", "/robot/pose", "/experiment/events", "/tf",
            "/scene", "/brain/main_plastic/weights", "/brain/motor_main/voltage"} <= topics
    assert len(topic_values(out, "/robot/imu")) == 50
    manifest = read_manifest(out)
    assert manifest["seed"] == summary.seed
    assert manifest["engine"]["name"] == "numpy" and "engine" not in manifest["engine"]
    assert {tf["file"] for tf in manifest["transfer_functions"]} == {
        "encode_error.py", "dopamine.py", "drive.py"}
    attachments = read_attachments(out)
    assert {"self_balancing_gain.exc", "self_balancing_gain.bibi", "drive.py",
            "bibikit.robots/bibikit_balancer/balancer.urdf"} <= set(attachments)
    assert attachments["drive.py"] == (SELF_BALANCING.parent / "drive.py").read_bytes()
    assert attachments["bibikit.robots/bibikit_balancer/balancer.urdf"] == (
        robot_folder("bibikit_balancer") / "balancer.urdf").read_bytes()
    end = topic_values(out, "/experiment/events")[-1][1]
    assert end["kind"] == "end" and end["data"]["status"] == "completed"


def test_sensory_spikes_follow_the_gaussian_encoder(tmp_path):
    """Tilted forward, the main sensory neurons above the centre fire most."""
    out = tmp_path / "tilted.mcap"
    run_spec(DECLARATIVE, out, duration=0.2,
             overrides=("experiment.environment.robot_poses.0.pitch=0.3",))
    counts = np.zeros(18)
    for _, message in topic_values(out, "/brain/sensory_main/spikes"):
        np.add.at(counts, message["neurons"], 1)
    assert counts.sum() > 0
    assert counts[9:].sum() > 3 * counts[:9].sum()


def test_replay_matches(tmp_path):
    out = tmp_path / "run.mcap"
    run_spec(SELF_BALANCING, out, duration=1.0)
    result = replay(out)
    assert result["match"], result


def test_cli_run_prints_the_summary(tmp_path):
    out = tmp_path / "cli.mcap"
    done = subprocess.run(
        [sys.executable, "-m", "bibikit", "run", str(DECLARATIVE), "--duration", "0.5",
         "--out", str(out), "--json", "--set", "experiment.seed=3"],
        capture_output=True, text=True, check=False,
    )
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    assert summary["seed"] == 3
    assert summary["digest"].startswith("sha256:")
    assert summary["sim_time_s"] == pytest.approx(0.5)
    assert summary["recording"] == str(out)
    assert set(summary) >= {"engine", "status", "wall_s", "rtf", "events"}
    assert read_manifest(out)["overrides"] == ["experiment.seed=3"]


def rewrite_with_attachment(source: Path, target: Path, name: str, data: bytes) -> None:
    """Copy a recording, replacing one attachment (as if the spec had been edited)."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    with source.open("rb") as stream, target.open("wb") as sink:
        reader = make_reader(stream)
        writer = Writer(sink)
        writer.start()
        summary = reader.get_summary()
        schemas = {sid: writer.register_schema(s.name, s.encoding, s.data)
                   for sid, s in summary.schemas.items()}
        channels = {cid: writer.register_channel(c.topic, c.message_encoding, schemas[c.schema_id])
                    for cid, c in summary.channels.items()}
        for record in reader.iter_metadata():
            writer.add_metadata(record.name, record.metadata)
        for attachment in reader.iter_attachments():
            writer.add_attachment(0, 0, attachment.name, attachment.media_type,
                                  data if attachment.name == name else attachment.data)
        for _, channel, message in reader.iter_messages(log_time_order=False):
            writer.add_message(channels[channel.id], message.log_time, message.data,
                               message.publish_time)
        writer.finish()


def test_replay_of_an_edited_recording_reports_the_mismatch(tmp_path):
    out = tmp_path / "run.mcap"
    run_spec(SELF_BALANCING, out, duration=1.0)
    drive = (SELF_BALANCING.parent / "drive.py").read_text()
    edited = tmp_path / "edited.mcap"
    rewrite_with_attachment(out, edited, "drive.py",
                            drive.replace("PERIOD = 0.02", "PERIOD = 0.04").encode())
    done = subprocess.run([sys.executable, "-m", "bibikit", "replay", str(edited), "--json"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 1, done.stderr
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["match"] is False and result["recorded"] != result["replayed"]


BRAIN_ONLY = """\
experiment: {name: brain alone, timeout: 1.0, seed: 4}
bibi:
  brain:
    populations:
      - {name: driven, model: iaf_psc_alpha, size: 3, params: {I_e: 400.0}}
      - {name: silent, model: iaf_psc_alpha, size: 2}
    projections:
      - {name: drive, source: driven, target: silent, weight: 2000.0, delay: 2.0}
  recording: {voltages: [silent]}
"""


def test_a_spec_without_a_body_runs_the_brain_alone(tmp_path):
    spec = tmp_path / "brain.yaml"
    spec.write_text(BRAIN_ONLY)
    out = tmp_path / "brain.mcap"
    summary = run_spec(spec, out, duration=1.0)
    assert summary.sim_time_s == pytest.approx(1.0)
    topics = {topic for topic, _, _ in read_messages(out)}
    assert not any(topic.startswith("/robot/") for topic in topics)
    driven = sum(len(m["neurons"]) for _, m in topic_values(out, "/brain/driven/spikes"))
    silent = sum(len(m["neurons"]) for _, m in topic_values(out, "/brain/silent/spikes"))
    # 400 pA into the NEST-default iaf_psc_alpha fires regularly; 2 nA synapses relay it
    assert driven > 3 * 10 and silent > 0
    assert len(topic_values(out, "/brain/silent/voltage")) == 50


def test_replay_refuses_a_recording_made_with_another_library_robot(tmp_path):
    out = tmp_path / "run.mcap"
    run_spec(SPECS / "pid_balancer" / "pid_balancer.yaml", out, duration=0.2)
    edited = tmp_path / "other_robot.mcap"
    name = "bibikit.robots/bibikit_balancer/balancer.urdf"
    urdf = (robot_folder("bibikit_balancer") / "balancer.urdf").read_bytes()
    rewrite_with_attachment(out, edited, name, urdf.replace(b"<robot", b"<!-- v2 --><robot", 1))
    done = subprocess.run([sys.executable, "-m", "bibikit", "replay", str(edited)],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert "library file bibikit.robots/bibikit_balancer/balancer.urdf" in done.stderr
