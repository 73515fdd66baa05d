"""Every message a run records is checked against its published schema: Foxglove's protobuf
messages against foxglove-schemas-protobuf (Foxglove's own generated classes, not the schema
the recording carries), the JSON ones against the JSON Schema their channel carries."""

from __future__ import annotations

import importlib
import json
from pathlib import Path

import jsonschema
import pytest
from google.protobuf import descriptor_pb2
from mcap.reader import make_reader

from bibikit.record.foxglove_msgs import encode_camera_calibration, encode_raw_image
from bibikit.record.schemas import CAMERA_CALIBRATION, RAW_IMAGE
from tests.runtime.helpers import SPECS, run_spec


def foxglove_class(schema_name: str):
    """Foxglove's published class of ``foxglove.<Name>``."""
    assert schema_name.startswith("foxglove."), schema_name
    name = schema_name.removeprefix("foxglove.")
    return getattr(importlib.import_module(f"foxglove_schemas_protobuf.{name}_pb2"), name)


def check_against_foxglove(schema_name: str, schema_data: bytes, data: bytes) -> None:
    """The message parses as Foxglove's class and re-serialises to the same bytes, and the
    schema the recording carries declares the same fields as Foxglove's."""
    cls = foxglove_class(schema_name)
    message = cls.FromString(data)
    assert message.SerializeToString(deterministic=True) == data, schema_name
    files = descriptor_pb2.FileDescriptorSet.FromString(schema_data)
    recorded = {
        f"{file.package}.{m.name}": {(f.name, f.number, f.type) for f in m.field}
        for file in files.file for m in file.message_type
    }
    published = {(f.name, f.number, f.type) for f in cls.DESCRIPTOR.fields}
    assert recorded[schema_name] == published, schema_name


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    out = tmp_path_factory.mktemp("fox") / "run.mcap"
    run_spec(SPECS / "self_balancing" / "self_balancing.exc", out, duration=1.0)
    return out


def check_every_message(recording) -> dict[str, int]:
    """Check each message of ``recording`` against its published schema; count by schema."""
    checked: dict[str, int] = {}
    with open(recording, "rb") as stream:
        for schema, channel, message in make_reader(stream).iter_messages():
            if channel.message_encoding == "protobuf":
                check_against_foxglove(schema.name, schema.data, message.data)
            else:
                assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
                jsonschema.validate(json.loads(message.data), json.loads(schema.data))
            checked[schema.name] = checked.get(schema.name, 0) + 1
    return checked


def test_every_recorded_message_matches_its_published_schema(recording) -> None:
    checked = check_every_message(recording)
    assert checked["foxglove.FrameTransforms"] == checked["foxglove.PoseInFrame"] == 50
    assert checked["foxglove.SceneUpdate"] == 1
    assert {"bibikit.Imu", "bibikit.Spikes", "geometry_msgs/msg/Twist"} <= set(checked)


def test_the_scene_draws_every_link_and_the_transforms_move_them(recording) -> None:
    from bibikit.record import read_messages

    scene = next(m for _, _, m in read_messages(recording, topics=["/scene"]))
    frames = {entity["frame_id"] for entity in scene["entities"]}
    assert frames == {"world", "chassis", "top_mass", "left_wheel", "right_wheel"}
    wheels = [e for e in scene["entities"] if e["frame_id"] == "left_wheel"][0]
    assert wheels["cylinders"][0]["size"] == {"x": 0.08, "y": 0.08, "z": 0.02}  # r 0.04, l 0.02
    first = next(m for _, _, m in read_messages(recording, topics=["/tf"]))
    children = {t["child_frame_id"] for t in first["transforms"]}
    assert children == frames - {"world"}
    assert {t["parent_frame_id"] for t in first["transforms"]} == {"world"}


def test_a_camera_runs_frames_match_foxglove(tmp_path) -> None:
    husky = Path(__file__).resolve().parents[1] / "spec" / "data" / "nrp_mini"
    out = tmp_path / "husky.mcap"
    run_spec(husky / "braitenberg_red.exc", out, duration=1.0, engine="nest")
    checked = check_every_message(out)
    assert checked["foxglove.RawImage"] == checked["foxglove.CameraCalibration"] == 2  # 0, 1 s
    assert checked["foxglove.SceneUpdate"] == 1 and checked["foxglove.FrameTransforms"] == 50


def test_camera_messages_match_foxglove() -> None:
    image = encode_raw_image(1_500_000_000, "camera", 4, 2, bytes(range(24)))
    check_against_foxglove(RAW_IMAGE[0], RAW_IMAGE[1], image)
    parsed = foxglove_class(RAW_IMAGE[0]).FromString(image)
    assert (parsed.width, parsed.height, parsed.step, parsed.encoding) == (4, 2, 12, "rgb8")
    assert (parsed.timestamp.seconds, parsed.timestamp.nanos) == (1, 500_000_000)
    calibration = encode_camera_calibration(0, "camera", 640, 480, 1.0)
    check_against_foxglove(CAMERA_CALIBRATION[0], CAMERA_CALIBRATION[1], calibration)
    k = foxglove_class(CAMERA_CALIBRATION[0]).FromString(calibration).K
    assert k[2] == 320 and k[5] == 240 and k[0] == k[4] > 0


def _layout_topics(node) -> set[str]:
    """Every topic a Foxglove layout reads: its plots' message paths and 3D topics."""
    found: set[str] = set()
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "value" and isinstance(value, str) and value.startswith("/"):
                found.add(value.split(".", 1)[0])
            elif key == "topics" and isinstance(value, dict):
                found.update(value)
            else:
                found |= _layout_topics(value)
    elif isinstance(node, list):
        for item in node:
            found |= _layout_topics(item)
    return found


def test_the_shipped_layout_is_current_and_reads_recorded_topics(recording) -> None:
    from bibikit.record import read_schema_names
    from bibikit.record.foxglove_layout import TOPICS, layout_json

    shipped = Path(__file__).resolve().parents[2] / "docs" / "foxglove_layout.json"
    assert shipped.read_text() == layout_json(), "python -m bibikit.record.foxglove_layout"
    from bibikit.record import read_manifest
    from bibikit.vocabulary import spikes_topic

    recorded = set(read_schema_names(recording))
    spiking = {spikes_topic(p["name"]) for p in read_manifest(recording)["populations"]}
    wanted = _layout_topics(json.loads(shipped.read_text())) | set(TOPICS)
    assert wanted <= recorded | spiking  # a population's spikes: in the periods it spiked
    assert {"/scene", "/robot/imu", "/brain/pitch/spikes"} <= wanted
