"""Recordings written by Recorder and read back with the mcap library's readers."""

from __future__ import annotations

import json

import numpy as np
import pytest
from mcap.reader import make_reader

from bibikit.record import (
    MessageDigest,
    Recorder,
    RecordingError,
    base_manifest,
    encode,
    read_attachments,
    read_manifest,
    read_messages,
    salvage,
    verify,
)
from bibikit.record.foxglove_msgs import encode_pose_in_frame
from bibikit.record.schemas import IMU, POSE_IN_FRAME, SPIKES, spikes_payload
from bibikit.vocabulary import EVENTS_TOPIC

PERIOD_NS = 20_000_000


def _imu(rng: np.random.Generator) -> dict:
    return {"orientation": {"x": 0.0, "y": float(rng.normal()), "z": 0.0, "w": 1.0},
            "pitch": float(rng.normal()), "angular_velocity": rng.normal(size=3)}


def _record(path, seed: int, periods: int, *, attachments=(("spec.yaml", b"seed: 1\n"),)) -> str:
    rng = np.random.default_rng(seed)
    manifest = base_manifest(seed=seed, engine={"name": "numpy", "threads": np.int64(1)})
    with Recorder(path, manifest=manifest, attachments=attachments) as recorder:
        recorder.register("/robot/imu", *IMU)
        recorder.register("/robot/pose", *POSE_IN_FRAME)
        recorder.register("/brain/motor/spikes", *SPIKES)
        for k in range(periods):
            t = k * PERIOD_NS
            recorder.write("/robot/imu", t, _imu(rng))
            recorder.write("/robot/pose", t,
                           encode_pose_in_frame(t, rng.normal(size=3), (0, 0, 0, 1)))
            steps = np.sort(rng.integers(k * 200, (k + 1) * 200, size=3))
            recorder.write("/brain/motor/spikes", t, spikes_payload(np.arange(3), steps, 0.1))
    return recorder.close()


def test_round_trip_with_crc_validation(tmp_path):
    path = tmp_path / "run.mcap"
    digest = _record(path, seed=3, periods=50)
    with open(path, "rb") as stream:
        reader = make_reader(stream, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None
        assert summary.statistics.message_count == 3 * 50 + 1
        schemas = {s.name for s in summary.schemas.values()}
        assert {"foxglove.PoseInFrame", "bibikit.Imu", "bibikit.Spikes"} <= schemas
        for _, channel, message in reader.iter_messages():
            assert message.publish_time == message.log_time
            if channel.topic == "/robot/pose":
                assert channel.message_encoding == "protobuf"
            else:
                assert channel.message_encoding == "json"
                json.loads(message.data)
    result = verify(path)
    assert result.ok, result.problems
    assert result.digest == digest == result.recorded_digest
    messages = list(read_messages(path))
    assert messages[-1] == (EVENTS_TOPIC, 49 * PERIOD_NS, {"kind": "end",
                                                            "data": {"status": "completed"}})
    pose = next(m for m in messages if m[0] == "/robot/pose" and m[1] == 2 * PERIOD_NS)[2]
    assert pose["timestamp"] == {"sec": 0, "nsec": 40_000_000}
    spikes = next(m for m in messages if m[0] == "/brain/motor/spikes")[2]
    assert all(round(t * 10) / 10 == t for t in spikes["times_ms"])


def test_digest_is_the_hash_of_the_messages_in_order(tmp_path):
    path = tmp_path / "run.mcap"
    digest = _record(path, seed=1, periods=10)
    recomputed = MessageDigest()
    with open(path, "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages(log_time_order=False):
            recomputed.update(channel.topic, message.log_time, message.data)
            if channel.message_encoding == "json":  # canonical: decoding re-encodes the bytes
                assert encode(json.loads(message.data)) == message.data
    assert recomputed.hexdigest() == digest
    assert digest.startswith("sha256:") and len(digest) == 7 + 64


def test_same_inputs_same_file_different_inputs_different_digest(tmp_path):
    first, second, other = tmp_path / "a.mcap", tmp_path / "b.mcap", tmp_path / "c.mcap"
    assert _record(first, 5, 30) == _record(second, 5, 30)
    assert first.read_bytes() == second.read_bytes()
    assert _record(other, 6, 30) != _record(first, 5, 30)


def test_manifest_and_attachments(tmp_path):
    path = tmp_path / "run.mcap"
    files = (("spec.yaml", b"a: 1\n"), ("tf/encoder.py", b"def f(t):\n    pass\n"))
    _record(path, seed=2, periods=2, attachments=files)
    manifest = read_manifest(path)
    assert manifest["seed"] == 2 and manifest["engine"] == {"name": "numpy", "threads": 1}
    assert manifest["dependencies"]["mcap"]
    assert read_attachments(path) == dict(files)
    with open(path, "rb") as stream:
        for attachment in make_reader(stream).iter_attachments():
            assert attachment.log_time == 0 and attachment.create_time == 0


def test_exception_finishes_the_file_with_the_status(tmp_path):
    path = tmp_path / "run.mcap"
    with pytest.raises(KeyboardInterrupt), Recorder(path, manifest={}) as recorder:
        recorder.register("/robot/imu", *IMU)
        recorder.write("/robot/imu", 0, {"pitch": 0.1})
        raise KeyboardInterrupt
    assert verify(path).ok
    assert list(read_messages(path))[-1][2] == {"kind": "end", "data": {"status": "interrupted"}}
    with pytest.raises(RuntimeError), Recorder(path, manifest={}) as recorder:
        raise RuntimeError("physics exploded")
    end = list(read_messages(path))[-1][2]
    assert end["data"]["status"] == "failed: RuntimeError: physics exploded"


def test_close_twice_returns_the_same_digest(tmp_path):
    recorder = Recorder(tmp_path / "run.mcap", manifest={})
    recorder.event(0, "reset", {"tilt": 0.01})
    before = recorder.digest
    digest = recorder.close()
    assert digest == recorder.close() == recorder.digest != before
    with pytest.raises(RuntimeError):
        recorder.event(1, "late")


def test_time_must_not_go_backwards(tmp_path):
    with Recorder(tmp_path / "run.mcap", manifest={}) as recorder:
        recorder.event(100, "fall")
        with pytest.raises(ValueError, match="before the previous"):
            recorder.event(99, "reset")
        with pytest.raises(KeyError):
            recorder.write("/unregistered", 200, {})


def test_salvage_of_a_truncated_file(tmp_path):
    path = tmp_path / "run.mcap"
    _record(path, seed=4, periods=4000)
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])
    with pytest.raises(RecordingError, match="salvage"):
        list(read_messages(cut))
    assert not verify(cut).ok
    whole = list(read_messages(path))
    rescued = salvage(cut)
    assert not rescued.complete and rescued.error
    assert rescued.manifest == read_manifest(path)
    assert rescued.attachments == read_attachments(path)
    assert 0 < len(rescued.messages) < len(whole)
    assert rescued.messages == whole[: len(rescued.messages)]
    # at most one 64 KiB chunk (several hundred small messages) is lost beyond the cut
    assert len(rescued.messages) > len(whole) * 2 // 3 - 2000
    complete = salvage(path)
    assert complete.complete and complete.error is None and complete.messages == whole
    repaired = tmp_path / "repaired.mcap"
    salvage(cut, out=repaired)
    assert verify(repaired).ok
    assert read_manifest(repaired) == read_manifest(path)
    assert read_attachments(repaired) == read_attachments(path)
    messages = list(read_messages(repaired))
    assert messages[:-1] == rescued.messages
    assert messages[-1][2] == {"kind": "end", "data": {"status": "salvaged"}}


def test_unreadable_files_give_user_errors(tmp_path):
    with pytest.raises(RecordingError, match="cannot open"):
        read_manifest(tmp_path / "missing.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(RecordingError):
        read_manifest(junk)
    assert not verify(junk).ok


def test_encoding_is_canonical():
    payload = {"b": np.float64(0.1), "a": np.arange(3), "c": [np.int64(2), 1e-5]}
    assert encode(payload) == b'{"b":0.1,"a":[0,1,2],"c":[2,1e-05]}'
    with pytest.raises(ValueError):
        encode({"x": float("nan")})
    with pytest.raises(TypeError):
        encode({"x": object()})


def test_message_dicts_match_dataclasses_asdict():
    from dataclasses import asdict

    from bibikit.msgs import to_dict
    from bibikit.msgs.cle import SpikeData, SpikeEvent
    from bibikit.msgs.geometry import Twist, Vector3
    from bibikit.msgs.sensor import Imu, JointState

    messages = (Imu(pitch=0.3, angular_velocity=Vector3(y=-1.0)), Twist(linear=Vector3(x=2.0)),
                JointState(name=["left", "right"], position=[0.1, 0.2]),
                SpikeEvent(neuronCount=2, spikes=[SpikeData(1, 0.2), SpikeData(0, 0.3)]))
    for message in messages:
        assert to_dict(message) == asdict(message)
        assert list(to_dict(message)) == list(asdict(message))
    with pytest.raises(TypeError):
        to_dict({"not": "a message"})
