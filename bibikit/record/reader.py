"""Reading recordings back: messages, manifest, attachments, verification and salvage.

Every reader goes through the ``mcap`` library's own readers, so what bibikit reads is what
Foxglove or any other MCAP tool reads. Messages are returned in the order they were written
(non-decreasing simulated time), which is the order the digest is computed in, decoded by
their channel's encoding (JSON, or Foxglove's protobuf messages: :mod:`.decoding`).
"""

from __future__ import annotations

import json
import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Message, Metadata
from mcap.stream_reader import StreamReader

from bibikit.errors import UserError
from bibikit.record.digest import MessageDigest
from bibikit.record.decoding import Decoder, Decoders
from bibikit.record.writer import DIGEST_NAME, MANIFEST_NAME

Record = tuple[str, int, dict[str, Any]]


class RecordingError(UserError):
    """A recording that cannot be read (missing, not MCAP, truncated where a whole file is
    needed)."""


def _open(path: str | Path):
    try:
        return open(path, "rb")
    except OSError as error:
        raise RecordingError(f"{path}: cannot open recording: {error.strerror}") from None


def read_messages(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[Record]:
    """Yield (topic, log_time_ns, decoded payload) for every message, in recorded order.

    Args:
        path: a finished recording.
        topics: only these topics (all when None); the others are not decoded.
    """
    wanted = None if topics is None else set(topics)
    decoders = Decoders()
    with _open(path) as stream:
        try:
            reader = make_reader(stream)
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                if wanted is not None and channel.topic not in wanted:
                    continue
                decode = decoders.for_channel(channel.message_encoding, schema)
                yield channel.topic, message.log_time, decode(message.data)
        except (McapError, ValueError, EOFError) as error:
            raise RecordingError(
                f"{path}: not a complete MCAP recording ({error})",
                hint="a crash-truncated file can be read with bibikit.record.salvage()",
            ) from None


def read_schema_names(path: str | Path) -> dict[str, str]:
    """Topic → schema name of every channel of a finished recording (readers find a topic's
    kind by its schema, since topics carry the spec's own names)."""
    with _open(path) as stream:
        try:
            summary = make_reader(stream).get_summary()
        except (McapError, ValueError, EOFError) as error:
            raise RecordingError(f"{path}: not a complete MCAP recording ({error})") from None
    if summary is None:
        raise RecordingError(f"{path}: no summary section (file not finished)")
    schemas = {sid: schema.name for sid, schema in summary.schemas.items()}
    return {c.topic: schemas.get(c.schema_id, "") for c in summary.channels.values()}


def _metadata(path: str | Path) -> dict[str, dict[str, str]]:
    with _open(path) as stream:
        try:
            return {m.name: dict(m.metadata) for m in make_reader(stream).iter_metadata()}
        except (McapError, ValueError, EOFError) as error:
            raise RecordingError(f"{path}: not a complete MCAP recording ({error})") from None


def read_manifest(path: str | Path) -> dict[str, Any]:
    """The ``bibikit.manifest`` metadata of a recording."""
    records = _metadata(path)
    if MANIFEST_NAME not in records:
        raise RecordingError(f"{path}: no {MANIFEST_NAME} metadata; not a bibikit recording")
    return json.loads(records[MANIFEST_NAME]["json"])


def read_digest(path: str | Path) -> str | None:
    """The digest the writer stored when it finished the recording (None when it holds none);
    read from the metadata index, without reading the messages (see :func:`verify`)."""
    return _metadata(path).get(DIGEST_NAME, {}).get("digest")


def read_attachments(path: str | Path) -> dict[str, bytes]:
    """Name → content of every attached file (the spec files, transfer functions, models)."""
    with _open(path) as stream:
        try:
            return {a.name: a.data for a in make_reader(stream).iter_attachments()}
        except (McapError, ValueError, EOFError) as error:
            raise RecordingError(f"{path}: not a complete MCAP recording ({error})") from None


@dataclass(frozen=True)
class VerifyResult:
    """What :func:`verify` found.

    Args:
        ok: no problem found.
        digest: the digest recomputed from the messages.
        recorded_digest: the digest the writer stored at close (None if absent).
        message_count: messages read.
        problems: one sentence per problem.
        end_ns: log time of the last message (the simulated time the run ended at).
    """

    ok: bool
    digest: str | None
    recorded_digest: str | None
    message_count: int
    problems: tuple[str, ...] = ()
    end_ns: int = 0


def verify(path: str | Path) -> VerifyResult:
    """Check a finished recording: CRCs valid, summary present, message count as the summary
    says, log times non-decreasing, recomputed digest equal to the recorded one."""
    problems: list[str] = []
    digest = MessageDigest()
    with _open(path) as stream:
        try:
            reader = make_reader(stream, validate_crcs=True)
            summary = reader.get_summary()
            if summary is None:
                problems.append("no summary section (file not finished)")
            last = -1
            for _, channel, message in reader.iter_messages(log_time_order=False):
                if message.log_time < last:
                    problems.append(
                        f"{channel.topic} at {message.log_time} ns is before the previous message"
                    )
                last = message.log_time
                digest.update(channel.topic, message.log_time, message.data)
            recorded = {m.name: m.metadata for m in reader.iter_metadata()}
        except (McapError, ValueError, EOFError) as error:
            return VerifyResult(False, None, None, digest.count, (f"unreadable: {error}",))
    statistics = summary.statistics if summary is not None else None
    if statistics is not None and statistics.message_count != digest.count:
        problems.append(
            f"summary counts {statistics.message_count} messages, file holds {digest.count}"
        )
    recorded_digest = recorded.get(DIGEST_NAME, {}).get("digest")
    if recorded_digest is None:
        problems.append(f"no {DIGEST_NAME} metadata")
    elif recorded_digest != digest.hexdigest():
        problems.append(f"recorded digest {recorded_digest} != recomputed {digest.hexdigest()}")
    if MANIFEST_NAME not in recorded:
        problems.append(f"no {MANIFEST_NAME} metadata")
    return VerifyResult(not problems, digest.hexdigest(), recorded_digest, digest.count,
                        tuple(problems), max(last, 0))


@dataclass
class SalvageResult:
    """What could be read from a possibly truncated recording.

    Args:
        messages: (topic, log_time_ns, payload) of every message in whole chunks.
        manifest: the manifest, if its record survived.
        attachments: the attachments that survived.
        complete: the file ended with its footer (nothing was lost).
        digest: digest of the salvaged messages.
        error: why reading stopped early, if it did.
        schemas: topic → (schema name, message encoding, schema data) of every channel seen.
        payloads: the encoded bytes of each message of ``messages``.
    """

    messages: list[Record] = field(default_factory=list)
    manifest: dict[str, Any] | None = None
    attachments: dict[str, bytes] = field(default_factory=dict)
    complete: bool = False
    digest: str = ""
    error: str | None = None
    schemas: dict[str, tuple[str, str, bytes]] = field(default_factory=dict)
    payloads: list[bytes] = field(default_factory=list, repr=False)


def salvage(path: str | Path, out: str | Path | None = None) -> SalvageResult:
    """Read everything up to the last whole chunk of a crash-truncated recording.

    Args:
        path: the (possibly truncated) recording.
        out: if given, write the salvaged messages, manifest and attachments there as a
            finished recording whose final ``end`` event has status ``salvaged``.
    """
    from mcap.records import Footer, Schema

    result = SalvageResult()
    channels: dict[int, tuple[str, Decoder]] = {}
    schema_records: dict[int, Schema] = {}
    decoders = Decoders()
    digest = MessageDigest()
    with _open(path) as stream:
        try:
            for record in StreamReader(stream, validate_crcs=True).records:
                if isinstance(record, Schema):
                    schema_records[record.id] = record
                elif isinstance(record, Channel):
                    schema = schema_records.get(record.schema_id)
                    channels[record.id] = (record.topic, decoders.for_channel(
                        record.message_encoding, schema))
                    result.schemas[record.topic] = (
                        schema.name if schema else "", record.message_encoding,
                        schema.data if schema else b"{}")
                elif isinstance(record, Message):
                    topic, decode = channels[record.channel_id]
                    digest.update(topic, record.log_time, record.data)
                    result.messages.append((topic, record.log_time, decode(record.data)))
                    result.payloads.append(record.data)
                elif isinstance(record, Metadata) and record.name == MANIFEST_NAME:
                    result.manifest = json.loads(record.metadata["json"])
                elif isinstance(record, Attachment):
                    result.attachments[record.name] = record.data
                elif isinstance(record, Footer):
                    result.complete = True
        except (McapError, ValueError, EOFError, KeyError, OSError, struct.error) as error:
            result.error = f"{type(error).__name__}: {error}".rstrip(": ")
    result.digest = digest.hexdigest()
    if out is not None:
        _rewrite(result, out)
    return result


def _rewrite(result: SalvageResult, out: str | Path) -> None:
    from bibikit.record.writer import Recorder
    from bibikit.vocabulary import EVENTS_TOPIC

    recorder = Recorder(out, manifest=result.manifest or {},
                        attachments=list(result.attachments.items()))
    for topic, (name, encoding, schema) in result.schemas.items():
        recorder.register(topic, name, schema if encoding != "json" else json.loads(schema),
                          encoding)
    for (topic, log_time, message), payload in zip(result.messages, result.payloads,
                                                   strict=True):
        if topic == EVENTS_TOPIC and message.get("kind") == "end":
            continue
        recorder.write(topic, log_time, payload)
    recorder.close("salvaged")


def prefix_digest(path: str | Path, before_ns: int) -> tuple[str, int]:
    """The digest and count of the messages logged before ``before_ns`` (ns), read in
    recorded order from whole chunks (so a crash-truncated file can be compared with a
    replay of the part it holds)."""
    from mcap.records import Channel, Message

    digest = MessageDigest()
    topics: dict[int, str] = {}
    with _open(path) as stream:
        try:
            for record in StreamReader(stream, validate_crcs=True).records:
                if isinstance(record, Channel):
                    topics[record.id] = record.topic
                elif isinstance(record, Message) and record.log_time < before_ns:
                    digest.update(topics[record.channel_id], record.log_time, record.data)
        except (McapError, ValueError, EOFError, KeyError, OSError, struct.error):
            pass  # the truncated tail: what came before it is what was recorded
    return digest.hexdigest(), digest.count


@dataclass(frozen=True)
class Contents:
    """What a recording holds, finished or not.

    Args:
        manifest: the ``bibikit.manifest``.
        messages: (topic, log_time_ns, payload) in recorded order.
        schema_names: topic → schema name of every channel.
        complete: the file was finished; False: a crash-truncated file, of which
            ``messages`` are those of its whole chunks.
    """

    manifest: dict[str, Any]
    messages: Iterable[Record]
    schema_names: dict[str, str]
    complete: bool = True


def read_contents(path: str | Path) -> Contents:
    """A finished recording (messages read lazily), or what :func:`salvage` reads from a
    crash-truncated one.

    Raises:
        RecordingError: when not even the manifest can be read.
    """
    try:
        schema_names = read_schema_names(path)
    except RecordingError:
        rescued = salvage(path)
        if rescued.manifest is None:
            raise RecordingError(f"{path}: not a bibikit recording, or truncated before its "
                                 f"manifest ({rescued.error})") from None
        names = {topic: schema[0] for topic, schema in rescued.schemas.items()}
        return Contents(rescued.manifest, rescued.messages, names, complete=False)
    return Contents(read_manifest(path), read_messages(path), schema_names)
