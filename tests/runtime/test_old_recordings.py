"""Recordings of bibikit 0.1 (recording format 1: all JSON, an empty spike message every
period, no /tf): ``data/self_balancing_0.1.mcap`` was written by bibikit 0.1's
``bibikit run specs/self_balancing/self_balancing.exc --duration 1``. They still verify,
replay (compared by content: their digest is of the old encoding) and open for analysis."""

from __future__ import annotations

import json
import subprocess
import sys
from collections import Counter
from pathlib import Path

import bibikit
from bibikit.record import read_attachments, read_manifest, read_messages, verify
from tests.runtime.test_closed_loop import rewrite_with_attachment

OLD = Path(__file__).parent / "data" / "self_balancing_0.1.mcap"


def _replay(path: Path) -> tuple[int, dict]:
    done = subprocess.run([sys.executable, "-m", "bibikit", "replay", str(path), "--json"],
                          capture_output=True, text=True, check=False)
    return done.returncode, json.loads(done.stdout.strip().splitlines()[-1])


def test_an_old_recording_verifies_and_replays_by_content() -> None:
    assert verify(OLD).ok and "recording_format" not in read_manifest(OLD)
    code, result = _replay(OLD)
    assert code == 0, result
    assert result["match"] and result["compared"] == "content"
    assert result["recorded"] != result["replayed"]  # the new encoding's digest
    topics = Counter(topic for topic, _, m in read_messages(OLD)
                     if not (topic.endswith("/spikes") and not m["neurons"]))
    assert result["messages"] == sum(topics.values())
    assert topics["/robot/pose"] == topics["/robot/imu"] == 50  # compared as decoded values


def test_an_edited_old_recording_does_not_match(tmp_path) -> None:
    attachments = read_attachments(OLD)
    edited = tmp_path / "edited.mcap"
    drive = attachments["drive.py"].decode().replace("PERIOD = 0.02", "PERIOD = 0.04")
    rewrite_with_attachment(OLD, edited, "drive.py", drive.encode())
    code, result = _replay(edited)
    assert code == 1 and result["match"] is False


def test_an_old_recording_opens_as_a_neo_block() -> None:
    recording = bibikit.open_recording(OLD)
    assert recording.populations == {}  # 0.1 did not list them: the spiking ones are found
    counts = Counter()
    for topic, _, message in read_messages(OLD):
        if topic.endswith("/spikes"):
            counts.update((topic.split("/")[2], n) for n in message["neurons"])
    trains = recording.to_neo().segments[0].spiketrains
    assert sum(len(t) for t in trains) == sum(counts.values()) > 0
    for train in trains:
        assert len(train) == counts[(train.annotations["population"],
                                     train.annotations["neuron"])]
