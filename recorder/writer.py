"""LogWriter: batches of ticks -> a chunked, compressed, indexed soccerlog MCAP file.

Layout of a file, in order: magic, Header, Metadata ``soccerlog.format`` and ``soccerlog.config``, then
for every flush: the Schema and Channel records of channels seen for the first time, and per channel one
Chunk (only that channel's messages, so a reader that wants one channel decompresses nothing else)
followed by its MessageIndex; Attachments wherever ``attach`` was called; on close DataEnd (with the
data-section CRC), the summary (schemas, channels, statistics, chunk/attachment/metadata indexes,
summary offsets), the Footer (with the summary CRC) and the closing magic.

Flushing: messages are buffered in memory and written as chunks when a batch that starts a new tick
range would make the buffer span more than ``flush_interval_ns`` of simulated time (the recorder sink
writes all channels of a tick range, then the next range), or on ``flush()``/``close()``. So an abrupt end
(killed process) loses at most ``flush_interval_ns`` of ticks, plus the batch being handed over, and the
rest of the file is readable by ``recorder.open`` (which recovers files without a summary). Each flush is
one ``write`` of complete records, flushed to the OS (``fsync=True`` also forces it to disk).

Nothing in the file depends on the wall clock or the machine: the same calls give the same bytes.
"""

from __future__ import annotations

import atexit
import contextlib
import json
import os
import struct
import weakref
import zlib
from collections.abc import Mapping
from pathlib import Path
from types import TracebackType
from typing import Any

import mcap
import numpy as np
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)

from recorder import _mcap, schema
from recorder._codec import ChannelCodec, encode_event
from recorder.arrays import (
    ActionArrays,
    DecisionArrays,
    Event,
    GenerationArrays,
    IndividualArrays,
    MetricArrays,
    RewardArrays,
    StateArrays,
    _Batch,
)

__all__ = ["LogWriter", "LIBRARY"]


# mcap's own __version__, not importlib.metadata's (which costs every command that only reads a log ~30 ms)
LIBRARY = f"soccerlog-recorder/{schema.FORMAT_VERSION} (mcap-python {mcap.__version__})"
MAX_CHUNK_BYTES = 4 * 1024 * 1024  # uncompressed; larger buffers are split

# Writers not closed yet: finished at interpreter exit (normal exit, sys.exit, an uncaught exception or
# KeyboardInterrupt), so even a writer that was never closed leaves a complete file. A killed process
# (SIGKILL, default SIGTERM) cannot run this; its file is recovered by the reader up to the last flush.
_OPEN_WRITERS: weakref.WeakSet[LogWriter] = weakref.WeakSet()


@atexit.register
def _close_open_writers() -> None:
    for writer in list(_OPEN_WRITERS):
        with contextlib.suppress(Exception):  # best effort at exit; the reader recovers the file
            writer.close()


def _encode_config(config: Mapping[str, Any]) -> dict[str, str]:
    out: dict[str, str] = {}
    for key, value in config.items():
        if not isinstance(key, str):
            raise TypeError(f"config keys must be strings, not {key!r}")
        try:
            out[key] = json.dumps(value, sort_keys=True, separators=(",", ":"))
        except (TypeError, ValueError) as exc:
            raise TypeError(f"config[{key!r}] is not JSON-serialisable: {exc}") from exc
    return out


class _Pending:
    """Encoded messages of one channel not yet in the file."""

    __slots__ = ("blobs", "times", "count")

    def __init__(self) -> None:
        self.blobs: list[bytes] = []
        self.times: list[np.ndarray] = []
        self.count = 0


class LogWriter:
    """Write one game as a soccerlog MCAP log. Use as a context manager (or call ``close()``)::

        with LogWriter("game.mcap", config={"seed": 0, ...}) as log:
            log.write_states(states)          # StateArrays, ticks in order, any batch size
            log.write_actions(actions)
            log.write_metrics("west", m_west)
            log.write_rewards("west", r_west)
            log.write_event(Event(tick, "goal", {"side": "west"}))
            log.attach("qtable.npy", data, "application/x-npy")

    The file is finished (summary, footer) on normal exit, on exceptions and on KeyboardInterrupt.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        config: Mapping[str, Any],
        start_time_ns: int = 0,
        tick_ns: int = schema.DEFAULT_TICK_NS,
        compression: str = "zstd",
        flush_interval_ns: int = 10_000_000_000,
        compression_level: int | None = None,
        fsync: bool = False,
        metric_set: str = schema.DEFAULT_METRIC_SET,
    ) -> None:
        """``metric_set``: the metrics of the metric channels and the GA's weights ("paper12", the twelve,
        a format-1 log; "extended", fourteen, a format-2 log: ``schema.FORMAT_VERSIONS``)."""
        if int(tick_ns) <= 0:
            raise ValueError(f"tick_ns must be positive, not {tick_ns}")
        if int(start_time_ns) < 0:
            raise ValueError(f"start_time_ns must be >= 0, not {start_time_ns}")
        if int(flush_interval_ns) <= 0:
            raise ValueError(f"flush_interval_ns must be positive, not {flush_interval_ns}")
        self.path = Path(path)
        self.start_time_ns = int(start_time_ns)
        self.tick_ns = int(tick_ns)
        self.flush_interval_ns = int(flush_interval_ns)
        self._compress = _mcap.Compressor(compression, compression_level)
        self._fsync = fsync
        config_meta = _encode_config(config)
        self.metric_set = schema.check_metric_set(metric_set)
        self._specs = schema.channels_of(metric_set)
        self._spec_of = {spec.topic: spec for spec in self._specs}

        self._codecs = {spec.topic: ChannelCodec(spec) for spec in self._specs if spec.kind != "events"}
        self._pending = {spec.topic: _Pending() for spec in self._specs}
        self._last_tick = {spec.topic: -1 for spec in self._specs if spec.kind != "events"}
        self._sequence = {spec.topic: 0 for spec in self._specs}
        self._counts: dict[int, int] = {}
        self._schemas_written: dict[int, Schema] = {}
        self._channels_written: dict[int, Channel] = {}
        self._chunk_indexes: list[ChunkIndex] = []
        self._attachment_indexes: list[AttachmentIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._time_min: int | None = None
        self._time_max: int | None = None
        self._pending_max = -1  # latest log time buffered
        self._flushed_until = self.start_time_ns  # latest log time of flushed tick data (or the start)
        self._chunk_count = 0
        self._closed = False

        self._file = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        self._pos = 0  # bytes written (all complete records)
        self._crc = 0  # CRC-32 of the data section so far
        try:
            self._emit(_mcap.MAGIC + _mcap.record_bytes(Header(profile="", library=LIBRARY)))
            fmt = {
                "format": schema.FORMAT_NAME,
                "format_version": str(schema.FORMAT_VERSIONS[metric_set]),
                "start_time_ns": str(self.start_time_ns),
                "tick_ns": str(self.tick_ns),
                "robot_order": schema.ROBOT_ORDER,
                "metric_names": json.dumps(list(schema.METRIC_SETS[metric_set])),
                "possession_states": json.dumps(list(schema.POSSESSION_STATES)),
            }
            if metric_set != schema.DEFAULT_METRIC_SET:  # a paper12 log's metadata is what it always was
                fmt["metric_set"] = metric_set
            self._write_metadata(schema.METADATA_FORMAT, fmt)
            self._write_metadata(schema.METADATA_CONFIG, config_meta)
            self._file.flush()
        except BaseException:
            self._file.close()
            raise
        _OPEN_WRITERS.add(self)

    # -- public API -------------------------------------------------------------------------------

    @property
    def closed(self) -> bool:
        return self._closed

    def write_states(self, states: StateArrays) -> None:
        self._write_ticks(schema.TOPIC_STATE, states, StateArrays)

    def write_actions(self, actions: ActionArrays) -> None:
        self._write_ticks(schema.TOPIC_ACTIONS, actions, ActionArrays)

    def write_metrics(self, side: str, metrics: MetricArrays) -> None:
        self._write_ticks(schema.metrics_topic(side), metrics, MetricArrays)

    def write_rewards(self, side: str, rewards: RewardArrays) -> None:
        self._write_ticks(schema.reward_topic(side), rewards, RewardArrays)

    def write_decisions(self, decisions: DecisionArrays) -> None:
        """A learner's decisions, in (tick, robot) order; ticks never decrease (several share a tick)."""
        self._write_ticks(schema.TOPIC_DECISIONS, decisions, DecisionArrays)

    def write_individuals(self, individuals: IndividualArrays) -> None:
        """A GA run's individuals (run logs), in (generation, index) order."""
        self._write_ticks(schema.TOPIC_INDIVIDUALS, individuals, IndividualArrays)

    def write_generations(self, generations: GenerationArrays) -> None:
        """A GA run's generation summaries (run logs), one per generation, in order."""
        self._write_ticks(schema.TOPIC_GENERATIONS, generations, GenerationArrays)

    def write_event(self, event: Event) -> None:
        self._check_open()
        if not isinstance(event, Event):
            raise TypeError(f"write_event takes an Event, not {type(event).__name__}")
        if event.tick < 0:
            raise ValueError(f"event tick must be >= 0, not {event.tick}")
        payload = encode_event(event, self.tick_ns)
        t = schema.log_time_ns(event.tick, self.start_time_ns, self.tick_ns)
        topic = schema.TOPIC_EVENTS
        spec = self._spec_of[topic]
        header = np.zeros(
            1, dtype=[("op", "u1"), ("len", "<u8"), ("ch", "<u2"), ("seq", "<u4"), ("lt", "<u8"), ("pt", "<u8")]
        )
        header[0] = (_mcap.OP_MESSAGE, 22 + len(payload), spec.channel_id, self._sequence[topic] & 0xFFFFFFFF, t, t)
        p = self._pending[topic]
        p.blobs.append(header.tobytes() + payload)
        p.times.append(np.array([t], dtype=np.int64))
        p.count += 1
        self._sequence[topic] += 1

    def attach(self, name: str, data: bytes, media_type: str) -> None:
        """Store an artefact (Q-table, config file, ...) as an MCAP attachment, written immediately."""
        self._check_open()
        log_time = max(self._pending_max, self._flushed_until)
        record = _mcap.record_bytes(
            Attachment(create_time=0, log_time=log_time, name=name, media_type=media_type, data=bytes(data))
        )
        offset = self._pos
        self._emit(record)
        self._attachment_indexes.append(
            AttachmentIndex(
                offset=offset,
                length=len(record),
                log_time=log_time,
                create_time=0,
                data_size=len(data),
                name=name,
                media_type=media_type,
            )
        )

    def flush(self) -> None:
        """Write everything buffered as chunks and hand it to the OS."""
        self._check_open()
        self._flush()

    def close(self) -> None:
        """Finish the file: remaining chunks, DataEnd, summary, footer. Safe to call more than once."""
        if self._closed:
            return
        self._closed = True
        _OPEN_WRITERS.discard(self)
        try:
            if self._file.tell() != self._pos:
                # an interrupted write left a partial record: drop it, keep the file well-formed
                self._file.seek(self._pos)
                self._file.truncate()
            self._flush()
            self._finish()
        finally:
            self._file.close()

    def __enter__(self) -> LogWriter:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()

    # -- internals --------------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self._closed:
            raise ValueError(f"LogWriter for {self.path} is closed")

    def _emit(self, data: bytes) -> None:
        self._file.write(data)
        self._pos += len(data)
        self._crc = zlib.crc32(data, self._crc)

    def _write_metadata(self, name: str, data: dict[str, str]) -> None:
        record = _mcap.record_bytes(Metadata(name=name, metadata=data))
        self._metadata_indexes.append(MetadataIndex(offset=self._pos, length=len(record), name=name))
        self._emit(record)

    def _write_ticks(self, topic: str, batch: Any, batch_type: type[_Batch]) -> None:
        self._check_open()
        if not isinstance(batch, batch_type):
            raise TypeError(f"{topic}: expected {batch_type.__name__}, got {type(batch).__name__}")
        n = len(batch)
        if n == 0:
            return
        tick = batch.tick
        if self._spec_of[topic].one_per_tick:
            if tick[0] <= self._last_tick[topic] or (n > 1 and (np.diff(tick) <= 0).any()):
                raise ValueError(
                    f"{topic}: ticks must increase across and within batches "
                    f"(last written {self._last_tick[topic]}, batch {tick[0]}..{tick[-1]})"
                )
        elif tick[0] < self._last_tick[topic] or (n > 1 and (np.diff(tick) < 0).any()):
            raise ValueError(
                f"{topic}: ticks must not decrease across and within batches "
                f"(last written {self._last_tick[topic]}, batch {tick[0]}..{tick[-1]})"
            )
        if tick[0] < 0:
            raise ValueError(f"{topic}: ticks must be >= 0, got {tick[0]}")
        t0 = schema.log_time_ns(int(tick[0]), self.start_time_ns, self.tick_ns)
        t1 = schema.log_time_ns(int(tick[-1]), self.start_time_ns, self.tick_ns)
        if self._pending_max >= 0 and t0 > self._pending_max and t1 - self._flushed_until > self.flush_interval_ns:
            # a new tick range begins and keeping it would leave more than the interval unwritten
            self._flush()
        data, times = self._codecs[topic].encode(
            batch, sequence0=self._sequence[topic], start_time_ns=self.start_time_ns, tick_ns=self.tick_ns
        )
        p = self._pending[topic]
        p.blobs.append(data)
        p.times.append(times)
        p.count += n
        self._sequence[topic] += n
        self._last_tick[topic] = int(tick[-1])
        self._pending_max = max(self._pending_max, t1)

    def _channel_preamble(
        self, spec: schema.ChannelSpec, schemas: dict[int, Schema], channels: dict[int, Channel]
    ) -> bytes:
        """Schema and Channel records of a channel the first time it gets a chunk (staged in the dicts)."""
        if spec.channel_id in self._channels_written or spec.channel_id in channels:
            return b""
        records: list[Schema | Channel] = []
        if spec.schema_id not in self._schemas_written and spec.schema_id not in schemas:
            sch = Schema(
                id=spec.schema_id,
                name=spec.full_type,
                encoding=schema.SCHEMA_ENCODING,
                data=schema.file_descriptor_set(spec.proto_file),
            )
            schemas[spec.schema_id] = sch
            records.append(sch)
        ch = Channel(
            id=spec.channel_id,
            topic=spec.topic,
            message_encoding=schema.MESSAGE_ENCODING,
            metadata=spec.metadata,
            schema_id=spec.schema_id,
        )
        channels[spec.channel_id] = ch
        records.append(ch)
        return _mcap.record_bytes(*records)

    def _flush(self) -> None:
        """Write the buffered messages: per channel, its chunks and their message indexes, all in one
        write. The bookkeeping (summary indexes, counts) is committed only once the write returned, so
        an interrupted flush loses its own data but never leaves the summary pointing at missing bytes."""
        pending = self._pending
        if not any(p.count for p in pending.values()):
            self._file.flush()
            return
        self._pending = {spec.topic: _Pending() for spec in self._specs}
        flushed_until = max(self._flushed_until, self._pending_max)
        self._pending_max = -1
        self._flushed_until = flushed_until
        out: list[bytes] = []
        pos = self._pos
        new_indexes: list[ChunkIndex] = []
        new_schemas: dict[int, Schema] = {}
        new_channels: dict[int, Channel] = {}
        counts: dict[int, int] = {}
        for spec in self._specs:
            p = pending[spec.topic]
            if not p.count:
                continue
            pre = self._channel_preamble(spec, new_schemas, new_channels)
            out.append(pre)
            pos += len(pre)
            data = b"".join(p.blobs)
            times = np.concatenate(p.times)
            if spec.kind == "events":
                sizes = np.array([len(b) for b in p.blobs], dtype=np.int64)
                pieces = [(data, times, np.concatenate([[0], np.cumsum(sizes)[:-1]]))]
            else:
                size = self._codecs[spec.topic].record_size
                per_chunk = max(1, MAX_CHUNK_BYTES // size)
                pieces = []
                for i in range(0, p.count, per_chunk):
                    k = min(per_chunk, p.count - i)
                    pieces.append(
                        (data[i * size : (i + k) * size], times[i : i + k], np.arange(k, dtype=np.int64) * size)
                    )
            for piece, ptimes, offsets in pieces:
                t_start, t_end = int(ptimes.min()), int(ptimes.max())
                compressed = self._compress(piece)
                chunk = _mcap.chunk_record(
                    piece, compressed, compression=self._compress.name, start_ns=t_start, end_ns=t_end
                )
                index = _mcap.message_index_record(spec.channel_id, ptimes, offsets)
                new_indexes.append(
                    ChunkIndex(
                        message_start_time=t_start,
                        message_end_time=t_end,
                        chunk_start_offset=pos,
                        chunk_length=len(chunk),
                        message_index_offsets={spec.channel_id: pos + len(chunk)},
                        message_index_length=len(index),
                        compression=self._compress.name,
                        compressed_size=len(compressed),
                        uncompressed_size=len(piece),
                    )
                )
                out += (chunk, index)
                pos += len(chunk) + len(index)
            counts[spec.channel_id] = p.count
        self._emit(b"".join(out))
        # committed: the bytes are written (an exception above drops this flush's data, nothing else)
        self._schemas_written.update(new_schemas)
        self._channels_written.update(new_channels)
        self._chunk_indexes += new_indexes
        self._chunk_count += len(new_indexes)
        for cid, n in counts.items():
            self._counts[cid] = self._counts.get(cid, 0) + n
        for ci in new_indexes:
            t0, t1 = ci.message_start_time, ci.message_end_time
            self._time_min = t0 if self._time_min is None else min(self._time_min, t0)
            self._time_max = t1 if self._time_max is None else max(self._time_max, t1)
        self._file.flush()
        if self._fsync:
            os.fsync(self._file.fileno())

    def _finish(self) -> None:
        self._emit(_mcap.record_bytes(DataEnd(data_section_crc=self._crc)))
        summary_start = self._pos
        groups: list[tuple[int, list[Any]]] = [
            (_mcap.OP_SCHEMA, list(self._schemas_written.values())),
            (_mcap.OP_CHANNEL, list(self._channels_written.values())),
            (
                _mcap.OP_STATISTICS,
                [
                    Statistics(
                        message_count=sum(self._counts.values()),
                        schema_count=len(self._schemas_written),
                        channel_count=len(self._channels_written),
                        attachment_count=len(self._attachment_indexes),
                        metadata_count=len(self._metadata_indexes),
                        chunk_count=self._chunk_count,
                        message_start_time=self._time_min or 0,
                        message_end_time=self._time_max or 0,
                        channel_message_counts=dict(sorted(self._counts.items())),
                    )
                ],
            ),
            (_mcap.OP_CHUNK_INDEX, self._chunk_indexes),
            (_mcap.OP_ATTACHMENT_INDEX, self._attachment_indexes),
            (_mcap.OP_METADATA_INDEX, self._metadata_indexes),
        ]
        summary = b""
        offsets = []
        for opcode, records in groups:
            if not records:
                continue
            data = _mcap.record_bytes(*records)
            offsets.append(
                SummaryOffset(group_opcode=opcode, group_start=summary_start + len(summary), group_length=len(data))
            )
            summary += data
        summary_offset_start = summary_start + len(summary)
        summary += _mcap.record_bytes(*offsets)
        footer_fields = struct.pack("<BQQQ", _mcap.OP_FOOTER, 8 + 8 + 4, summary_start, summary_offset_start)
        summary_crc = zlib.crc32(footer_fields, zlib.crc32(summary))
        footer = _mcap.record_bytes(
            Footer(summary_start=summary_start, summary_offset_start=summary_offset_start, summary_crc=summary_crc)
        )
        self._file.write(summary + footer + _mcap.MAGIC)
        self._pos += len(summary) + len(footer) + len(_mcap.MAGIC)
        self._file.flush()
        if self._fsync:
            os.fsync(self._file.fileno())
