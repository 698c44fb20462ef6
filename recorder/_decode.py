"""A channel's messages decoded into arrays: whole chunks of fixed-layout records at once with numpy (see
``recorder/_wire.py``), other messages one by one through the protobuf classes of the log's embedded schemas
(:class:`MessageClasses`), the pieces put back in log-time order (:class:`ChannelDecoder`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from mcap.records import Channel, Schema

from recorder import schema
from recorder._codec import ChannelCodec, decode_generic
from recorder._records import ChunkRef, Damage, chunk_messages

__all__ = ["ChannelDecoder", "MessageClasses", "decode_payloads"]


class MessageClasses:
    """The protobuf message class of each channel, built from the schema the log embeds (once per schema)."""

    def __init__(self, schemas: dict[int, Schema], channels: dict[int, Channel]) -> None:
        self._schemas = schemas
        self._channels = channels
        self._classes: dict[int, dict[str, type]] = {}

    def _classes_for(self, cid: int) -> dict[str, type]:
        channel = self._channels[cid]
        if channel.schema_id not in self._classes:
            sch = self._schemas.get(channel.schema_id)
            if sch is None or sch.encoding != schema.SCHEMA_ENCODING:
                raise Damage(f"no protobuf schema for {channel.topic}")
            try:
                self._classes[channel.schema_id] = schema.message_classes_from_schema(sch.data)
            except Exception as exc:
                raise Damage(f"embedded schema of {channel.topic} is unreadable ({type(exc).__name__})") from exc
        return self._classes[channel.schema_id]

    def of(self, cid: int) -> type:
        """The message class of channel ``cid``; raises Damage if its schema is missing or unreadable."""
        channel = self._channels[cid]
        sch = self._schemas.get(channel.schema_id)
        classes = self._classes_for(cid)
        if sch is None or sch.name not in classes:
            raise Damage(f"schema {sch.name if sch else '?'} of {channel.topic} not in its descriptor set")
        return classes[sch.name]


def decode_payloads(codec: ChannelCodec, message_class: Callable[[], type], payloads: list[bytes]) -> Any:
    """Message payloads as one batch: at once if they have the fixed layout, else message by message with the
    class ``message_class()`` gives (asked for only then); raises Damage if they do not decode."""
    if payloads and all(len(p) == codec.payload_layout.size for p in payloads):
        rows = np.frombuffer(b"".join(payloads), dtype=np.uint8).reshape(len(payloads), -1)
        batch = codec.decode_payloads(rows)
        if batch is not None:
            return batch
    try:
        return decode_generic(codec.spec.kind, message_class(), payloads, metric_names=codec.spec.metric_names)
    except Damage:
        raise
    except Exception as exc:
        raise Damage(f"messages do not decode as {codec.spec.full_type} ({type(exc).__name__}: {exc})") from exc


class ChannelDecoder:
    """Collects the chunks of one channel (id ``cid``), decoded, and gives them back as one batch."""

    def __init__(self, codec: ChannelCodec, cid: int, message_class: Callable[[], type]) -> None:
        self.codec = codec
        self.cid = cid
        self._message_class = message_class
        self._fast: list[np.ndarray] = []  # whole chunks of fixed-layout records, decoded together at the end
        self._pieces: list[tuple[Any, np.ndarray]] = []  # (batch, log times) of the other chunks

    def add(self, chunk: ChunkRef, data: bytes) -> None:
        """Decode the content of one chunk; raises Damage (and keeps nothing of it) if it does not decode."""
        codec, cid = self.codec, self.cid
        if chunk.channels is not None and list(chunk.channels) == [cid] and len(data) % codec.record_size == 0:
            rows = np.frombuffer(data, dtype=np.uint8).reshape(-1, codec.record_size)
            if codec.layout.matches(rows):
                self._fast.append(rows)
                return
        chunk_times, payloads = chunk_messages(data, cid)
        batch = decode_payloads(codec, self._message_class, payloads)
        self._pieces.append((batch, np.array(chunk_times, dtype=np.int64)))

    def batch(self, t_range_ns: tuple[int, int] | None) -> Any:
        """Everything added, in log-time order, cut to ``t_range_ns`` ([start, end) in log time) if given."""
        codec = self.codec
        pieces = list(self._pieces)
        if self._fast:
            rows = self._fast[0] if len(self._fast) == 1 else np.concatenate(self._fast)
            decoded = codec.decode_records(rows, checked=True)
            if decoded is None:  # fixed layout, but robots out of order: generic path
                payloads = [bytes(r) for r in rows[:, codec.layout.payload_offset :]]
                times = codec.layout.view(rows.reshape(-1), rows.shape[0], "@log_time").astype(np.int64)
                decoded = (decode_payloads(codec, self._message_class, payloads), times)
            pieces.insert(0, decoded)
        if not pieces:
            return codec.empty()
        batch = codec.batch_type.concat([p[0] for p in pieces])
        times = np.concatenate([p[1] for p in pieces])
        if len(times) > 1 and (np.diff(times) < 0).any():
            order = np.argsort(times, kind="stable")
            batch, times = batch.select(order), times[order]
        if t_range_ns is not None:
            keep = (times >= t_range_ns[0]) & (times < t_range_ns[1])
            if not keep.all():
                batch = batch.select(keep)
        return batch
