"""What recording a control period costs, by way of encoding and writing it, measured on the
messages of a real run, each way in turn in the same process (the figures behind the choice
of encoding and writer, docs/recording.md).

    python benchmarks/recording.py [--duration 20] [--repeats 3] [--json]

A short self-balancing run is recorded; its messages (IMU, command, pose, link frames,
spikes, voltages, weights, events) are read back as bytes and written again by:

- ``mcap_python``: the pure-Python ``mcap`` writer (bibikit 0.1.0's);
- ``mcap_python_thread``: the same writer on a second thread, the loop queueing each period's
  bytes between ``--work-us`` of its own Python work: what it adds to the loop's wall time
  (the writer's Python competes for the interpreter lock with the loop's);
- ``foxglove_sdk``: :class:`bibikit.record.Recorder` (foxglove-sdk's Rust MCAP writer and
  the digest), as the loop writes.

Encoding is measured on the run's own values: the base pose and the link frames as JSON
(Foxglove's JSON schemas, through bibikit's canonical encoder) and as protobuf
(foxglove-sdk). Each figure is the best of ``--repeats`` in µs per control period. Last line
with ``--json``: ``{"writing_us": {...}, "encoding_us": {...}, "periods": n}``.
"""

from __future__ import annotations

import argparse
import json
import queue
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from bibikit.record import Recorder, encode
from bibikit.record.foxglove_msgs import encode_frame_transforms, encode_pose_in_frame
from bibikit.runtime import Experiment
from bibikit.simtime import NS_PER_S

SPEC = (Path(__file__).resolve().parents[1] / "specs" / "self_balancing_gain"
        / "self_balancing_gain.exc")
Message = tuple[str, int, bytes]


def recorded(duration_s: float, out: Path) -> tuple[list[Message], dict, list, int]:
    """The messages of a run (topic, log time, bytes), each channel's (schema name, message
    encoding, schema data), the link poses of every period and the number of periods."""
    poses = []
    with Experiment(SPEC, out=out, duration=duration_s) as experiment:
        world = experiment.loop._world
        while not experiment.loop.done:
            experiment.step()
            poses.append((experiment.loop.now_ns, world.base_pose(), world.link_poses()))
    messages, channels = [], {}
    with open(out, "rb") as stream:
        for schema, channel, message in make_reader(stream).iter_messages(log_time_order=False):
            channels[channel.topic] = (schema.name, channel.message_encoding, schema.data)
            messages.append((channel.topic, message.log_time, message.data))
    return messages, channels, poses, len(poses)


def mcap_python(messages: list[Message], channels: dict, out: Path) -> float:
    """Seconds to write ``messages`` with the pure-Python writer (64 KiB zstd chunks)."""
    started = time.perf_counter()
    _write_python(messages, channels, out, lambda write: [write(m) for m in messages])
    return time.perf_counter() - started


def _write_python(messages: list[Message], channels: dict, out: Path,
                  feed: Callable[[Callable[[Message], None]], object]) -> None:
    with open(out, "wb") as stream:
        writer = Writer(stream, chunk_size=64 * 1024, compression=CompressionType.ZSTD)
        writer.start(profile="bibikit", library="benchmark")
        ids = {}
        for topic, (name, encoding, data) in channels.items():
            schema = writer.register_schema(name, "jsonschema" if encoding == "json"
                                            else encoding, data)
            ids[topic] = writer.register_channel(topic, encoding, schema)

        def write(message: Message) -> None:
            topic, log_time, data = message
            writer.add_message(ids[topic], log_time=log_time, data=data, publish_time=log_time)

        feed(write)
        writer.finish()


def busy(seconds: float) -> None:
    """Python work standing in for the rest of a period (it holds the GIL, as the loop's
    transfer functions and glue do)."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


def mcap_python_thread(messages: list[Message], channels: dict, out: Path, periods: int,
                       work_s: float) -> float:
    """Seconds the loop's thread takes for ``periods`` periods of ``work_s`` of its own work
    each, handing each period's messages to the pure-Python writer on a second thread,
    until the file is finished (the work alone subtracted)."""
    pending: queue.SimpleQueue = queue.SimpleQueue()

    def consume(write: Callable[[Message], None]) -> None:
        while (message := pending.get()) is not None:
            write(message)

    worker = threading.Thread(target=_write_python, args=(messages, channels, out, consume))
    per_period = -(-len(messages) // periods)
    started = time.perf_counter()
    worker.start()
    for start in range(0, len(messages), per_period):
        busy(work_s)
        for message in messages[start:start + per_period]:
            pending.put(message)
    pending.put(None)
    worker.join()
    return time.perf_counter() - started - work_s * -(-len(messages) // per_period)


def foxglove_sdk(messages: list[Message], channels: dict, out: Path) -> float:
    """Seconds to write ``messages`` through bibikit's Recorder."""
    started = time.perf_counter()
    recorder = Recorder(out, manifest={})
    for topic, (name, encoding, data) in channels.items():
        recorder.register(topic, name, data if encoding != "json" else json.loads(data),
                          encoding)
    for topic, log_time, data in messages:
        recorder.write(topic, log_time, data)
    recorder.close()
    return time.perf_counter() - started


def encode_json(poses: list) -> float:
    """Seconds to encode the pose and the link frames of every period as Foxglove JSON."""
    started = time.perf_counter()
    for now, (position, orientation), links in poses:
        sec, nsec = divmod(now, NS_PER_S)
        stamp = {"sec": sec, "nsec": nsec}
        encode({"timestamp": stamp, "frame_id": "world",
                "pose": {"position": dict(zip("xyz", position.tolist(), strict=True)),
                         "orientation": dict(zip("xyzw", orientation, strict=True))}})
        encode({"transforms": [
            {"timestamp": stamp, "parent_frame_id": "world", "child_frame_id": name,
             "translation": dict(zip("xyz", p, strict=True)),
             "rotation": dict(zip("xyzw", q, strict=True))} for name, p, q in links]})
    return time.perf_counter() - started


def encode_protobuf(poses: list) -> float:
    """Seconds to encode the same as protobuf with foxglove-sdk (what the loop records)."""
    started = time.perf_counter()
    for now, (position, orientation), links in poses:
        encode_pose_in_frame(now, position, orientation)
        encode_frame_transforms(now, links)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="simulated seconds")
    parser.add_argument("--repeats", type=int, default=3, help="best of this many")
    parser.add_argument("--work-us", type=float, default=300.0,
                        help="the loop's own work a period, for the threaded writer (µs)")
    parser.add_argument("--json", action="store_true", help="print the JSON summary last")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        messages, channels, poses, periods = recorded(args.duration, folder / "run.mcap")
        best: dict[str, float] = {}

        def keep(name: str, seconds: float) -> None:
            best[name] = min(best.get(name, float("inf")), seconds / periods * 1e6)

        for _ in range(args.repeats):
            keep("mcap_python", mcap_python(messages, channels, folder / "a.mcap"))
            keep("mcap_python_thread", mcap_python_thread(
                messages, channels, folder / "b.mcap", periods, args.work_us * 1e-6))
            keep("foxglove_sdk", foxglove_sdk(messages, channels, folder / "c.mcap"))
            keep("pose_and_links_json", encode_json(poses))
            keep("pose_and_links_protobuf", encode_protobuf(poses))
    per_message = len(messages) / periods
    print(f"{periods} periods, {per_message:.1f} messages a period; µs per period, best of "
          f"{args.repeats}:")
    for name, us in best.items():
        print(f"  {name:<28} {us:8.1f}")
    if args.json:
        writing = {k: v for k, v in best.items() if not k.startswith("pose")}
        encoding = {k: v for k, v in best.items() if k.startswith("pose")}
        print(json.dumps({"writing_us": writing, "encoding_us": encoding, "periods": periods,
                          "messages_per_period": per_message}, sort_keys=True))


if __name__ == "__main__":
    main()
