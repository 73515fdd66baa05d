"""Decoding recorded messages by their channel's encoding: JSON, or protobuf (Foxglove's
schemas) built from the FileDescriptorSet the recording itself holds, so a reader needs no
generated code and reads any recording whatever bibikit version wrote it.

Every message decodes to plain Python values (dicts, lists, numbers, strings, bytes), with
protobuf's ``google.protobuf.Timestamp`` and ``Duration`` spelled ``{"sec", "nsec"}`` as in
Foxglove's JSON schemas.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from bibikit.record.encoding import decode as decode_json

Decoder = Callable[[bytes], Any]
_TIME_TYPES = ("google.protobuf.Timestamp", "google.protobuf.Duration")


class Decoders:
    """One decoder per schema of a recording, made on first use."""

    def __init__(self) -> None:
        self._protobuf: Any = None
        self._made: dict[tuple[str, int], Decoder] = {}

    def for_channel(self, message_encoding: str, schema: Any) -> Decoder:
        """The decoder of a channel with ``message_encoding`` and an ``mcap`` Schema record.

        Raises:
            ValueError: for an encoding bibikit does not write.
        """
        if message_encoding == "json":
            return decode_json
        key = (message_encoding, schema.id if schema is not None else -1)
        decoder = self._made.get(key)
        if decoder is None:
            decoder = self._made[key] = self._make(message_encoding, schema)
        return decoder

    def _make(self, message_encoding: str, schema: Any) -> Decoder:
        if message_encoding != "protobuf" or schema is None:
            raise ValueError(f"messages encoded as {message_encoding!r} cannot be read")
        if self._protobuf is None:
            from mcap_protobuf.decoder import DecoderFactory

            self._protobuf = DecoderFactory()
        parse = self._protobuf.decoder_for(message_encoding, schema)
        if parse is None:
            raise ValueError(f"schema {schema.name} is not a protobuf schema")
        return lambda data: message_dict(parse(data))


def message_dict(message: Any) -> dict[str, Any]:
    """A protobuf message as plain values, every field present (defaults included)."""
    out: dict[str, Any] = {}
    for field in message.DESCRIPTOR.fields:
        value = getattr(message, field.name)
        if field.message_type is None:
            out[field.name] = list(value) if _repeated(field) else value
        elif _repeated(field):
            out[field.name] = [_value(item) for item in value]
        else:
            out[field.name] = _value(value)
    return out


def _value(message: Any) -> Any:
    if message.DESCRIPTOR.full_name in _TIME_TYPES:
        return {"sec": message.seconds, "nsec": message.nanos}
    return message_dict(message)


def _repeated(field: Any) -> bool:
    repeated = getattr(field, "is_repeated", None)
    return bool(repeated) if repeated is not None else field.label == field.LABEL_REPEATED
