"""Reading soccerlog logs: ``recorder.open(path) -> Log``, lazily, by topic and time, recovering damage.

Opening reads only the file's index: the footer and summary (schemas, channels, statistics, chunk and
attachment indexes; the summary CRC is checked) plus the metadata records. Each ``states()``,
``actions()``, ``metrics()``, ``rewards()`` call then reads and decompresses only the chunks of that
channel (the writer puts each channel in its own chunks) that overlap the requested time range, checks
each chunk's CRC, and decodes whole chunks at once with numpy (see ``recorder/_wire.py``).

Damage:

- A file without a valid summary (an unfinished recording, a truncated file, a damaged summary) is
  indexed by scanning its records front to back; the scan stops at the first record that is cut off
  or unreadable. The log is then ``recovered`` and a :class:`RecoveryWarning` says how many ticks were
  recovered.
- A chunk whose CRC (or decompression, or framing) fails is skipped with a :class:`RecoveryWarning`
  naming its channel and ticks; its messages are never returned. Damage is found when a chunk is read;
  :meth:`Log.verify` reads all of them.
- A path that is missing, not an MCAP file, or an MCAP file that is not a soccerlog log raises
  :class:`LogError` with a one-line message.

Every warning is also kept, in order and without repeats, in ``Log.warnings``.
"""

from __future__ import annotations

import builtins
import io
import json
import mmap
import os
import struct
import warnings
import zlib
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from mcap.data_stream import ReadDataStream
from mcap.records import (
    AttachmentIndex,
    Channel,
    ChunkIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
)

from recorder import _mcap, schema
from recorder._codec import ChannelCodec, decode_event, decode_generic
from recorder.arrays import (
    ActionArrays,
    DecisionArrays,
    Event,
    GenerationArrays,
    IndividualArrays,
    MetricArrays,
    RewardArrays,
    StateArrays,
)

if TYPE_CHECKING:
    import polars as pl  # imported by the two table methods: opening and reading arrays does not load polars

__all__ = [
    "ChannelHealth",
    "ChannelInfo",
    "Log",
    "LogError",
    "MissingChannelWarning",
    "RecoveryWarning",
    "open",
    "open_quietly",
]


class LogError(Exception):
    """The path is not a readable soccerlog log (missing, not MCAP, not soccerlog, too new)."""


class RecoveryWarning(UserWarning):
    """The log is damaged or unfinished; what could be read is returned, the rest is described."""


class MissingChannelWarning(UserWarning):
    """A channel asked for (e.g. metrics or rewards for the per-tick table) is not in the log."""


@dataclass(frozen=True)
class ChannelInfo:
    id: int
    topic: str
    message_type: str  # the schema name, e.g. "soccerlog.v1.GameState"
    schema_version: int | None
    message_count: int | None  # None: unknown (no statistics)


@dataclass(frozen=True)
class ChannelHealth:
    """What of one channel reads back (every chunk CRC-checked) against what the file says was written.

    ``readable + lost == recorded`` when the file's summary gives the counts (``recorded`` is None without
    one: an unfinished or truncated file, whose lost tail nobody can count). ``missing_ticks`` are the
    (first, last) tick ranges absent between tick 0 and the channel's last readable tick (tick channels)."""

    topic: str
    readable: int
    recorded: int | None
    missing_ticks: tuple[tuple[int, int], ...] = ()

    @property
    def lost(self) -> int:
        """Messages known to be lost: recorded - readable, else the ticks missing before the last one read."""
        if self.recorded is not None:
            return max(self.recorded - self.readable, 0)
        return sum(b - a + 1 for a, b in self.missing_ticks)


def tick_gaps(tick: np.ndarray) -> tuple[tuple[int, int], ...]:
    """The (first, last) ranges missing from ``tick`` (sorted, from 0) up to its last value.

    >>> tick_gaps(np.array([2, 3, 7]))
    ((0, 1), (4, 6))
    """
    if len(tick) == 0:
        return ()
    starts = np.concatenate([[-1], tick])
    out = [(int(a) + 1, int(b) - 1) for a, b in zip(starts[:-1], starts[1:], strict=True) if b - a > 1]
    return tuple(out)


@dataclass
class _ChunkRef:
    offset: int  # start of the Chunk record (or of a run of top-level Message records)
    length: int  # whole record(s), opcode and length prefix included
    start_ns: int
    end_ns: int
    channels: dict[int, int] | None = None  # channel id -> message count (-1 unknown); None: not known yet
    virtual: bool = False  # top-level (unchunked) Message records, stored as they are


@dataclass
class _AttachmentRef:
    offset: int
    length: int
    name: str
    media_type: str


class _Damage(Exception):
    pass


_KNOWN_OPCODES = set(range(0x01, 0x10))


def open(path: str | os.PathLike[str]) -> Log:  # noqa: A001 - the package's entry point, recorder.open
    """Open a soccerlog log for reading. Raises :class:`LogError` if it is not one."""
    return Log(path)


def open_quietly(path: str | os.PathLike[str]) -> Log:
    """``open`` without the damage warnings (kept in ``Log.warnings``): for callers that only ask whether a
    log is complete, such as a resuming run deciding what to play again."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RecoveryWarning)
        return Log(path)


def _parse(record_cls: Any, body: bytes) -> Any:
    """Parse one record body with the mcap package's record class; any failure is damage."""
    try:
        return record_cls.read(ReadDataStream(io.BytesIO(body)))
    except Exception as exc:
        raise _Damage(f"unreadable {record_cls.__name__} record ({type(exc).__name__})") from exc


def _iter_records(buf: bytes | mmap.mmap, start: int, end: int) -> Iterator[tuple[int, int, int]]:
    """(opcode, body start, body end) of the records in buf[start:end]; raises _Damage on a cut record."""
    pos = start
    while pos < end:
        if pos + 9 > end:
            raise _Damage(f"record header cut off at byte {pos}")
        op, length = struct.unpack_from("<BQ", buf, pos)
        body_end = pos + 9 + length
        if body_end > end:
            raise _Damage(f"record at byte {pos} (opcode 0x{op:02x}, {length} bytes) runs past the end")
        yield op, pos + 9, body_end
        pos = body_end


class Log:
    """A soccerlog log opened for reading. See the module docstring; build it with ``recorder.open``."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.warnings: list[str] = []
        self.recovered = False
        self.profile = ""
        self.library = ""
        self.format: dict[str, str] = {}
        self.config: dict[str, Any] = {}
        self.start_time_ns = 0
        self.tick_ns = schema.DEFAULT_TICK_NS
        self._schemas: dict[int, Schema] = {}
        self._channels: dict[int, Channel] = {}
        self._chunks: list[_ChunkRef] = []
        self._metadata: dict[str, dict[str, str]] = {}
        self._attachment_refs: list[_AttachmentRef] = []
        self._stats_counts: dict[int, int] | None = None
        self._chunk_status: dict[int, str | None] = {}  # chunk offset -> damage reason, None = good
        self._classes: dict[int, dict[str, type]] = {}
        self._codecs: dict[str, ChannelCodec] = {}
        self._n_ticks: int | None = None

        if not self.path.exists():
            raise LogError(f"{self.path}: no such file")
        if self.path.is_dir():
            raise LogError(f"{self.path}: is a directory, not a log file")
        if not self.path.is_file():  # a FIFO or a device: opening or reading it could block for ever
            raise LogError(f"{self.path}: is not a regular file (a pipe, a socket or a device), not a log file")
        try:
            size = self.path.stat().st_size
            with builtins.open(self.path, "rb") as f:
                if size < len(_mcap.MAGIC):
                    head = f.read()
                    if head and _mcap.MAGIC.startswith(head):
                        raise LogError(f"{self.path}: MCAP file cut off after {size} bytes; nothing to recover")
                    raise LogError(f"{self.path}: not an MCAP file ({size} bytes)")
                with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as mm:
                    self._size = size
                    self._open(mm)
        except OSError as exc:
            raise LogError(f"{self.path}: cannot read ({exc.strerror or exc})") from exc

    # -- indexing ---------------------------------------------------------------------------------

    def _open(self, mm: mmap.mmap) -> None:
        if mm[:8] != _mcap.MAGIC:
            raise LogError(f"{self.path}: not an MCAP file (no MCAP magic at the start)")
        self._read_header(mm)
        reason = self._read_summary(mm)
        if reason is not None:
            self.recovered = True
            scanned_to, stop = self._scan(mm)
            self._resolve_unknown_chunks()
        self._identify()
        self._load_events()
        if reason is not None:
            n = self.n_ticks
            where = (
                "all records are intact"
                if stop is None
                else f"{stop}; the {self._size - scanned_to} bytes after byte {scanned_to} are lost"
            )
            self._warn(
                f"{self.path.name}: {reason}; recovered {n} ticks ({n * self.tick_ns / 1e9:.2f} s of game) "
                f"by scanning the file ({where})"
            )

    def _read_header(self, mm: mmap.mmap) -> None:
        try:
            op, body, end = next(_iter_records(mm, 8, len(mm)))
        except (StopIteration, _Damage):
            op = None
        if op != _mcap.OP_HEADER:
            raise LogError(f"{self.path}: MCAP magic but no readable Header record; nothing to recover")
        s = ReadDataStream(io.BytesIO(mm[body:end]))
        try:
            self.profile = s.read_prefixed_string()
            self.library = s.read_prefixed_string()
        except Exception as exc:
            raise LogError(f"{self.path}: damaged MCAP Header record; nothing to recover") from exc
        self._after_header = end

    def _read_summary(self, mm: mmap.mmap) -> str | None:
        """Index the file from its summary; returns why that was impossible, or None."""
        size = len(mm)
        footer_pos = size - 8 - _mcap.FOOTER_RECORD_SIZE
        if footer_pos < self._after_header or mm[size - 8 :] != _mcap.MAGIC:
            return "log ends without a summary (unfinished or truncated recording)"
        op, length = struct.unpack_from("<BQ", mm, footer_pos)
        if op != _mcap.OP_FOOTER or length != 20:
            return "log has no valid footer (truncated or damaged)"
        summary_start, _summary_offset_start, summary_crc = struct.unpack_from("<QQI", mm, footer_pos + 9)
        if summary_start == 0:
            return "log has no summary section"
        if not self._after_header <= summary_start <= footer_pos:
            return "log footer points outside the file (damaged)"
        if summary_crc and zlib.crc32(mm[summary_start : footer_pos + 25]) != summary_crc:
            return "log summary fails its CRC check (damaged)"
        schemas: dict[int, Schema] = {}
        channels: dict[int, Channel] = {}
        chunks: list[_ChunkRef] = []
        meta_idx: list[MetadataIndex] = []
        att_idx: list[AttachmentIndex] = []
        stats = None
        try:
            for op, body, end in _iter_records(mm, summary_start, footer_pos):
                data = mm[body:end]
                if op == _mcap.OP_SCHEMA:
                    rec = _parse(Schema, data)
                    schemas[rec.id] = rec
                elif op == _mcap.OP_CHANNEL:
                    rec = _parse(Channel, data)
                    channels[rec.id] = rec
                elif op == _mcap.OP_STATISTICS:
                    stats = _parse(Statistics, data)
                elif op == _mcap.OP_CHUNK_INDEX:
                    ci = _parse(ChunkIndex, data)
                    chunks.append(
                        _ChunkRef(
                            ci.chunk_start_offset,
                            ci.chunk_length,
                            ci.message_start_time,
                            ci.message_end_time,
                            {cid: -1 for cid in ci.message_index_offsets} or None,
                        )
                    )
                elif op == _mcap.OP_METADATA_INDEX:
                    meta_idx.append(_parse(MetadataIndex, data))
                elif op == _mcap.OP_ATTACHMENT_INDEX:
                    att_idx.append(_parse(AttachmentIndex, data))
        except _Damage as exc:
            return f"log summary is unreadable ({exc})"
        if not chunks and stats is not None and stats.message_count > 0:
            return "log summary has no chunk index"
        if any(c.channels is None for c in chunks):
            return "log summary's chunk index lacks message indexes"
        self._schemas, self._channels, self._chunks = schemas, channels, sorted(chunks, key=lambda c: c.offset)
        self._stats_counts = dict(stats.channel_message_counts) if stats is not None else None
        for mi in meta_idx:
            try:
                rec = self._record_at(mm, mi.offset, _mcap.OP_METADATA, Metadata)
                self._metadata[rec.name] = rec.metadata
            except _Damage as exc:
                self._warn(f"{self.path.name}: metadata record {mi.name!r} is unreadable ({exc})")
        self._attachment_refs = [_AttachmentRef(a.offset, a.length, a.name, a.media_type) for a in att_idx]
        return None

    def _record_at(self, mm: mmap.mmap, offset: int, opcode: int, record_cls: Any) -> Any:
        if offset + 9 > len(mm):
            raise _Damage(f"offset {offset} is past the end")
        op, length = struct.unpack_from("<BQ", mm, offset)
        if op != opcode or offset + 9 + length > len(mm):
            raise _Damage(f"no {record_cls.__name__} record at byte {offset}")
        return _parse(record_cls, mm[offset + 9 : offset + 9 + length])

    def _scan(self, mm: mmap.mmap) -> tuple[int, str | None]:
        """Index the file by walking its records; returns (bytes indexed, why the walk stopped or None)."""
        pos = self._after_header
        size = len(mm)
        last_chunk: _ChunkRef | None = None
        loose: _ChunkRef | None = None
        while pos < size:
            if pos + 9 > size:
                return pos, f"the file is cut off inside a record header at byte {pos}"
            op, length = struct.unpack_from("<BQ", mm, pos)
            end = pos + 9 + length
            if op not in _KNOWN_OPCODES and op < 0x80:
                return pos, f"unreadable data at byte {pos}"
            if end > size:
                name = {_mcap.OP_CHUNK: "chunk"}.get(op, f"record (opcode 0x{op:02x})")
                return pos, f"the file is cut off inside a {name} at byte {pos}"
            body = mm[pos + 9 : end] if op != _mcap.OP_CHUNK else b""
            try:
                if op == _mcap.OP_MESSAGE:
                    cid, _seq, lt = struct.unpack_from("<HIQ", mm, pos + 9)
                    if loose is None:
                        loose = _ChunkRef(pos, 0, lt, lt, {}, virtual=True)
                        self._chunks.append(loose)
                    loose.length = end - loose.offset
                    loose.start_ns, loose.end_ns = min(loose.start_ns, lt), max(loose.end_ns, lt)
                    assert loose.channels is not None
                    loose.channels[cid] = loose.channels.get(cid, 0) + 1
                    pos = end
                    continue
                loose = None
                if op == _mcap.OP_SCHEMA:
                    rec = _parse(Schema, body)
                    self._schemas[rec.id] = rec
                elif op == _mcap.OP_CHANNEL:
                    rec = _parse(Channel, body)
                    self._channels[rec.id] = rec
                elif op == _mcap.OP_METADATA:
                    rec = _parse(Metadata, body)
                    self._metadata[rec.name] = rec.metadata
                elif op == _mcap.OP_ATTACHMENT:
                    s = ReadDataStream(io.BytesIO(mm[pos + 9 : min(end, pos + 9 + 16 + 8 + 1024)]))
                    s.read8(), s.read8()
                    name, media_type = s.read_prefixed_string(), s.read_prefixed_string()
                    self._attachment_refs.append(_AttachmentRef(pos, end - pos, name, media_type))
                elif op == _mcap.OP_CHUNK:
                    start_ns, end_ns = struct.unpack_from("<QQ", mm, pos + 9)
                    last_chunk = _ChunkRef(pos, end - pos, start_ns, end_ns, None)
                    self._chunks.append(last_chunk)
                elif op == _mcap.OP_MESSAGE_INDEX:
                    cid, rlen = struct.unpack_from("<HI", mm, pos + 9)
                    if last_chunk is not None and 6 + rlen == length and rlen % 16 == 0:
                        if last_chunk.channels is None:
                            last_chunk.channels = {}
                        last_chunk.channels[cid] = rlen // 16
                elif op in (_mcap.OP_DATA_END, _mcap.OP_FOOTER):
                    return end, None
            except Exception as exc:  # _Damage, struct.error, EndOfFile, UnicodeDecodeError, ...
                return pos, f"unreadable record at byte {pos} ({exc})"
            pos = end
        return pos, None

    def _resolve_unknown_chunks(self) -> None:
        """Chunks with no message index (the last one of an unfinished file, or chunks that declare
        channels inside): decompress them to learn their channels and message counts."""
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks:
                if chunk.channels is not None and all(cid in self._channels for cid in chunk.channels):
                    continue
                try:
                    data = self._chunk_data(chunk, f)
                    counts: dict[int, int] = {}
                    for op, body, end in _iter_records(data, 0, len(data)):
                        if op == _mcap.OP_MESSAGE:
                            (cid,) = struct.unpack_from("<H", data, body)
                            counts[cid] = counts.get(cid, 0) + 1
                        elif op == _mcap.OP_SCHEMA:
                            rec = _parse(Schema, data[body:end])
                            self._schemas.setdefault(rec.id, rec)
                        elif op == _mcap.OP_CHANNEL:
                            rec = _parse(Channel, data[body:end])
                            self._channels.setdefault(rec.id, rec)
                    chunk.channels = counts
                except _Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
                    chunk.channels = {}

    def _identify(self) -> None:
        fmt = self._metadata.get(schema.METADATA_FORMAT)
        ours = any(s.name.startswith(schema.PACKAGE + ".") for s in self._schemas.values())
        by_library = self.library.startswith("soccerlog-recorder/")
        if fmt is None:
            if not (ours or by_library):
                raise LogError(
                    f"{self.path}: an MCAP file, but not a soccerlog log "
                    f"(no {schema.METADATA_FORMAT!r} metadata and no soccerlog channels)"
                )
            self._warn(
                f"{self.path.name}: the {schema.METADATA_FORMAT!r} metadata record is missing; assuming start "
                f"time 0 and {schema.DEFAULT_TICK_NS} ns ticks"
            )
        else:
            if fmt.get("format") != schema.FORMAT_NAME:
                raise LogError(f"{self.path}: not a soccerlog log (format {fmt.get('format')!r})")
            try:
                version = int(fmt.get("format_version", "0"))
                self.start_time_ns = int(fmt.get("start_time_ns", "0"))
                self.tick_ns = int(fmt.get("tick_ns", str(schema.DEFAULT_TICK_NS)))
            except ValueError as exc:
                raise LogError(f"{self.path}: damaged {schema.METADATA_FORMAT!r} metadata ({exc})") from exc
            if version > schema.FORMAT_VERSION:
                raise LogError(
                    f"{self.path}: written in soccerlog log format {version}; this reader knows up to "
                    f"{schema.FORMAT_VERSION}"
                )
            self.format = dict(fmt)
        raw = self._metadata.get(schema.METADATA_CONFIG)
        if raw is None and fmt is not None:
            self._warn(f"{self.path.name}: the {schema.METADATA_CONFIG!r} metadata record is missing")
        for key, value in (raw or {}).items():
            try:
                parsed = json.loads(value)
            except ValueError:  # not JSON (or an integer past Python's conversion limit)
                self._warn(f"{self.path.name}: config entry {key!r} is not valid JSON; ignored")
                continue
            if key in schema.CONFIG_OBJECTS and not isinstance(parsed, dict):
                self._warn(f"{self.path.name}: config entry {key!r} is not a JSON object; ignored")
                continue
            self.config[key] = parsed
        self._topic_ids = {ch.topic: cid for cid, ch in sorted(self._channels.items())}

    # -- warnings ---------------------------------------------------------------------------------

    def _warn(self, message: str) -> None:
        if message in self.warnings:
            return
        self.warnings.append(message)
        warnings.warn(message, RecoveryWarning, stacklevel=3)

    def _chunk_damaged(self, chunk: _ChunkRef, reason: str) -> None:
        self.recovered = True
        if self._chunk_status.get(chunk.offset) is not None:
            return
        self._chunk_status[chunk.offset] = reason
        topics = sorted(
            self._channels[cid].topic if cid in self._channels else f"channel {cid}" for cid in (chunk.channels or {})
        )
        counts = [n for n in (chunk.channels or {}).values() if n >= 0]
        what = f"{', '.join(topics) or 'unknown channel'}"
        if chunk.start_ns >= self.start_time_ns + self.tick_ns:
            k0 = (chunk.start_ns - self.start_time_ns) // self.tick_ns - 1
            k1 = (chunk.end_ns - self.start_time_ns) // self.tick_ns - 1
            what += f", ticks {k0}..{k1}"
        n = f"its {sum(counts)} messages were" if counts else "its messages were"
        self._warn(f"{self.path.name}: corrupt chunk at byte {chunk.offset} ({what}): {reason}; {n} skipped")

    # -- chunk access -----------------------------------------------------------------------------

    def _chunk_data(self, chunk: _ChunkRef, f: Any) -> bytes:
        """The uncompressed, CRC-checked content of a chunk; raises _Damage."""
        f.seek(chunk.offset)
        raw = f.read(chunk.length)
        if len(raw) < chunk.length:
            raise _Damage("the chunk is cut off")
        if chunk.virtual:
            return raw
        try:
            op, length = struct.unpack_from("<BQ", raw, 0)
            if op != _mcap.OP_CHUNK or 9 + length != chunk.length:
                raise _Damage("chunk framing damaged")
            _start, _end, usize, crc, clen = struct.unpack_from("<QQQII", raw, 9)
            comp = raw[41 : 41 + clen].decode()
            (dlen,) = struct.unpack_from("<Q", raw, 41 + clen)
        except (struct.error, UnicodeDecodeError) as exc:
            raise _Damage("chunk header damaged") from exc
        start = 49 + clen
        if start + dlen != chunk.length:
            raise _Damage("chunk header damaged (inconsistent lengths)")
        try:
            data = _mcap.decompress(comp, raw[start:], usize)
        except ValueError as exc:
            raise _Damage(str(exc)) from exc
        if crc:
            actual = zlib.crc32(data)
            if actual != crc:
                raise _Damage(f"CRC mismatch (stored {crc:08x}, computed {actual:08x})")
        return data

    def _chunks_of(self, cid: int, t_range_ns: tuple[int, int] | None) -> list[_ChunkRef]:
        out = []
        for chunk in self._chunks:
            if chunk.channels is not None and cid not in chunk.channels:
                continue
            if t_range_ns is not None and (chunk.end_ns < t_range_ns[0] or chunk.start_ns >= t_range_ns[1]):
                continue
            out.append(chunk)
        return out

    def _messages(self, data: bytes, cid: int) -> tuple[list[int], list[bytes]]:
        times: list[int] = []
        payloads: list[bytes] = []
        for op, body, end in _iter_records(data, 0, len(data)):
            if op == _mcap.OP_MESSAGE:
                if end - body < 22:
                    raise _Damage("message record too short")
                mcid, _seq, lt = struct.unpack_from("<HIQ", data, body)
                if mcid == cid:
                    times.append(lt)
                    payloads.append(data[body + 22 : end])
        return times, payloads

    def _classes_for(self, cid: int) -> dict[str, type]:
        channel = self._channels[cid]
        if channel.schema_id not in self._classes:
            sch = self._schemas.get(channel.schema_id)
            if sch is None or sch.encoding != schema.SCHEMA_ENCODING:
                raise _Damage(f"no protobuf schema for {channel.topic}")
            try:
                self._classes[channel.schema_id] = schema.message_classes_from_schema(sch.data)
            except Exception as exc:
                raise _Damage(f"embedded schema of {channel.topic} is unreadable ({type(exc).__name__})") from exc
        return self._classes[channel.schema_id]

    def _message_class(self, cid: int) -> type:
        channel = self._channels[cid]
        sch = self._schemas.get(channel.schema_id)
        classes = self._classes_for(cid)
        if sch is None or sch.name not in classes:
            raise _Damage(f"schema {sch.name if sch else '?'} of {channel.topic} not in its descriptor set")
        return classes[sch.name]

    # -- reading tick channels --------------------------------------------------------------------

    def _read_ticks(self, topic: str, t_range_ns: tuple[int, int] | None) -> Any:
        spec = schema.CHANNELS_BY_TOPIC[topic]
        codec = self._codecs.get(topic) or self._codecs.setdefault(topic, ChannelCodec(spec))
        batch_type = codec.batch_type
        cid = self._topic_ids.get(topic)
        if cid is None:
            return batch_type.empty()
        if t_range_ns is not None:
            t_range_ns = (int(t_range_ns[0]), int(t_range_ns[1]))
        fast: list[np.ndarray] = []
        pieces: list[tuple[Any, np.ndarray]] = []
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks_of(cid, t_range_ns):
                try:
                    data = self._chunk_data(chunk, f)
                except _Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
                    continue
                if chunk.channels is not None and list(chunk.channels) == [cid] and len(data) % codec.record_size == 0:
                    rows = np.frombuffer(data, dtype=np.uint8).reshape(-1, codec.record_size)
                    if codec.layout.matches(rows):
                        fast.append(rows)
                        continue
                try:
                    chunk_times, payloads = self._messages(data, cid)
                    batch = self._decode_payloads(codec, cid, payloads)
                except _Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
                    continue
                pieces.append((batch, np.array(chunk_times, dtype=np.int64)))
        if fast:
            rows = fast[0] if len(fast) == 1 else np.concatenate(fast)
            decoded = codec.decode_records(rows, checked=True)
            if decoded is None:  # fixed layout, but robots out of order: generic path
                payloads = [bytes(r) for r in rows[:, codec.layout.payload_offset :]]
                times = codec.layout.view(rows.reshape(-1), rows.shape[0], "@log_time").astype(np.int64)
                decoded = (self._decode_payloads(codec, cid, payloads), times)
            pieces.insert(0, decoded)
        if not pieces:
            return batch_type.empty()
        batch = batch_type.concat([p[0] for p in pieces])
        times = np.concatenate([p[1] for p in pieces])
        if len(times) > 1 and (np.diff(times) < 0).any():
            order = np.argsort(times, kind="stable")
            batch, times = batch.select(order), times[order]
        if t_range_ns is not None:
            keep = (times >= t_range_ns[0]) & (times < t_range_ns[1])
            if not keep.all():
                batch = batch.select(keep)
        if spec.one_per_tick:
            self._check_gaps(topic, batch.tick, full=t_range_ns is None)
        return batch

    def _decode_payloads(self, codec: ChannelCodec, cid: int, payloads: list[bytes]) -> Any:
        if payloads and all(len(p) == codec.payload_layout.size for p in payloads):
            rows = np.frombuffer(b"".join(payloads), dtype=np.uint8).reshape(len(payloads), -1)
            batch = codec.decode_payloads(rows)
            if batch is not None:
                return batch
        try:
            return decode_generic(codec.spec.kind, self._message_class(cid), payloads)
        except _Damage:
            raise
        except Exception as exc:
            raise _Damage(f"messages do not decode as {codec.spec.full_type} ({type(exc).__name__}: {exc})") from exc

    def _check_gaps(self, topic: str, tick: np.ndarray, *, full: bool) -> None:
        if len(tick) == 0:
            return
        steps = np.diff(tick)
        for i in np.flatnonzero(steps > 1)[:10]:
            a, b = int(tick[i]) + 1, int(tick[i + 1]) - 1
            self._warn(f"{self.path.name}: {topic}: ticks {a}..{b} are missing ({b - a + 1} ticks)")
        if full and tick[0] > 0:
            self._warn(f"{self.path.name}: {topic}: ticks 0..{int(tick[0]) - 1} are missing")

    # -- public reading API -----------------------------------------------------------------------

    def states(self, t_range_ns: tuple[int, int] | None = None) -> StateArrays:
        """Ball, robots and score per tick; ``t_range_ns`` = [start, end) in log time (ns)."""
        return self._read_ticks(schema.TOPIC_STATE, t_range_ns)

    def actions(self, t_range_ns: tuple[int, int] | None = None) -> ActionArrays:
        return self._read_ticks(schema.TOPIC_ACTIONS, t_range_ns)

    def metrics(self, side: str, t_range_ns: tuple[int, int] | None = None) -> MetricArrays:
        return self._read_ticks(schema.metrics_topic(side), t_range_ns)

    def rewards(self, side: str, t_range_ns: tuple[int, int] | None = None) -> RewardArrays:
        return self._read_ticks(schema.reward_topic(side), t_range_ns)

    def decisions(self, t_range_ns: tuple[int, int] | None = None) -> DecisionArrays:
        """A learner's decisions (``/learner/decisions``), in (tick, robot) order; empty if the log has none."""
        return self._read_ticks(schema.TOPIC_DECISIONS, t_range_ns)

    def individuals(self) -> IndividualArrays:
        """A GA run log's individuals (``/evolve/individuals``), in (generation, index) order."""
        return self._read_ticks(schema.TOPIC_INDIVIDUALS, None)

    def generations(self) -> GenerationArrays:
        """A GA run log's generation summaries (``/evolve/generations``)."""
        return self._read_ticks(schema.TOPIC_GENERATIONS, None)

    def t_range_of_ticks(self, first: int, stop: int) -> tuple[int, int]:
        """The ``t_range_ns`` selecting ticks first..stop-1."""
        return (
            schema.log_time_ns(first, self.start_time_ns, self.tick_ns),
            schema.log_time_ns(stop, self.start_time_ns, self.tick_ns),
        )

    def has(self, topic: str) -> bool:
        """Whether the log has messages on ``topic``."""
        info = self.channels.get(topic)
        return info is not None and info.message_count != 0

    @property
    def channels(self) -> dict[str, ChannelInfo]:
        """Topic -> channel information, including message counts."""
        counts = self._counts()
        out = {}
        for cid, ch in sorted(self._channels.items()):
            sch = self._schemas.get(ch.schema_id)
            version = ch.metadata.get("soccerlog.schema_version")
            out[ch.topic] = ChannelInfo(
                id=cid,
                topic=ch.topic,
                message_type=sch.name if sch else "",
                schema_version=int(version) if version and version.isdigit() else None,
                message_count=counts.get(cid),
            )
        return out

    @property
    def message_counts(self) -> dict[str, int | None]:
        return {topic: info.message_count for topic, info in self.channels.items()}

    def _counts(self) -> dict[int, int | None]:
        """Messages per channel id as recorded (statistics), or as indexed when there are none."""
        if self._stats_counts is not None:
            return dict(self._stats_counts)
        counts: dict[int, int | None] = dict.fromkeys(self._channels, 0)
        for chunk in self._chunks:
            if self._chunk_status.get(chunk.offset):
                continue
            for cid, n in (chunk.channels or {}).items():
                prev = counts.get(cid, 0)
                counts[cid] = None if n < 0 or prev is None else prev + n
        return counts

    @property
    def n_ticks(self) -> int:
        """Number of readable tick records of /game/state (CRC-checked; damaged chunks excluded)."""
        if self._n_ticks is None:
            self._n_ticks = self._readable_count(schema.TOPIC_STATE)
        return self._n_ticks

    def _readable_count(self, topic: str) -> int:
        cid = self._topic_ids.get(topic)
        if cid is None:
            return 0
        size = ChannelCodec(schema.CHANNELS_BY_TOPIC[topic]).record_size
        total = 0
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks_of(cid, None):
                try:
                    data = self._chunk_data(chunk, f)
                    self._chunk_status.setdefault(chunk.offset, None)
                    if list(chunk.channels or ()) == [cid] and len(data) % size == 0 and data[:1] == b"\x05":
                        total += len(data) // size
                    else:
                        total += len(self._messages(data, cid)[0])
                except _Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
        return total

    def channel_health(self) -> dict[str, ChannelHealth]:
        """Topic -> what of that channel reads back and what is lost (reads and checks every chunk)."""
        recorded = self._stats_counts
        out = {}
        for cid, ch in sorted(self._channels.items()):
            spec = schema.CHANNELS_BY_TOPIC.get(ch.topic)
            gaps: tuple[tuple[int, int], ...] = ()
            if spec is None:
                readable = self._counts().get(cid) or 0
            elif spec.kind == "events":
                readable = len(self.events)
            else:
                with warnings.catch_warnings():  # the gaps are reported here, not warned again
                    warnings.simplefilter("ignore")
                    tick = self._read_ticks(ch.topic, None).tick
                readable, gaps = len(tick), tick_gaps(tick) if spec.one_per_tick else ()
            known = recorded.get(cid, 0) if recorded is not None else None
            out[ch.topic] = ChannelHealth(ch.topic, readable, known, gaps)
        return out

    def _verify_chunk(self, chunk: _ChunkRef, f: Any) -> None:
        if chunk.offset not in self._chunk_status:
            try:
                self._chunk_data(chunk, f)
                self._chunk_status[chunk.offset] = None
            except _Damage as exc:
                self._chunk_damaged(chunk, str(exc))

    def verify(self) -> list[str]:
        """Read every chunk and attachment and check its CRC; returns (and warns) what is damaged."""
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks:
                self._verify_chunk(chunk, f)
        self._n_ticks = None
        _ = self.attachments
        return list(self.warnings)

    @property
    def time_range_ns(self) -> tuple[int, int] | None:
        """(first, last) log time of any message, or None for an empty log."""
        if not self._chunks:
            return None
        return min(c.start_ns for c in self._chunks), max(c.end_ns for c in self._chunks)

    # -- events and attachments -------------------------------------------------------------------

    def _load_events(self) -> None:
        self.events: list[Event] = []
        cid = self._topic_ids.get(schema.TOPIC_EVENTS)
        if cid is None:
            return
        found: list[tuple[int, int, Event]] = []
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks_of(cid, None):
                try:
                    data = self._chunk_data(chunk, f)
                    times, payloads = self._messages(data, cid)
                    cls = self._message_class(cid)
                    try:
                        events = [decode_event(cls, p) for p in payloads]
                    except Exception as exc:
                        raise _Damage(f"event does not decode ({type(exc).__name__})") from exc
                except _Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
                    continue
                found += [(t, len(found) + i, e) for i, (t, e) in enumerate(zip(times, events, strict=True))]
        self.events = [e for _, _, e in sorted(found, key=lambda x: (x[0], x[1]))]

    @property
    def attachment_names(self) -> list[str]:
        return [a.name for a in self._attachment_refs]

    @property
    def attachments(self) -> dict[str, bytes]:
        """Name -> data of every attachment whose CRC checks out."""
        out: dict[str, bytes] = {}
        with builtins.open(self.path, "rb") as f:
            for ref in self._attachment_refs:
                data = self._attachment(ref, f)
                if data is not None:
                    out[ref.name] = data
        return out

    def attachment(self, name: str) -> bytes:
        """The data of one attachment; KeyError if there is none by that name (or it is damaged)."""
        with builtins.open(self.path, "rb") as f:
            for ref in self._attachment_refs:
                if ref.name == name:
                    data = self._attachment(ref, f)
                    if data is not None:
                        return data
        raise KeyError(name)

    def _attachment(self, ref: _AttachmentRef, f: Any) -> bytes | None:
        f.seek(ref.offset)
        raw = f.read(ref.length)
        try:
            if len(raw) < ref.length or raw[0] != _mcap.OP_ATTACHMENT:
                raise _Damage("cut off or misplaced")
            s = ReadDataStream(io.BytesIO(raw[9:]))
            s.read8(), s.read8()
            s.read_prefixed_string(), s.read_prefixed_string()
            n = s.read8()
            data = s.read(n)
            (crc,) = struct.unpack_from("<I", raw, len(raw) - 4)
            if crc and zlib.crc32(raw[9:-4]) != crc:
                raise _Damage("CRC mismatch")
            return data
        except Exception as exc:  # _Damage, struct.error, EndOfFile, ...
            self.recovered = True
            self._warn(f"{self.path.name}: attachment {ref.name!r} is damaged ({exc}); skipped")
            return None

    # -- the per-tick table -----------------------------------------------------------------------

    def steps_frame(
        self, t_range_ns: tuple[int, int] | None = None, columns: Sequence[str] | None = None
    ) -> pl.DataFrame:
        """The per-tick table of recorder/FORMAT.md ("The per-tick table"), one row per state tick.

        Metric and reward columns of channels the log lacks are absent (a MissingChannelWarning says
        which); ticks a channel lacks (damage) are null. With ``columns``, only those columns are returned,
        in that order, and only the channels they come from are read (the state channel always: it gives the
        rows); a name that is no column of the table is a KeyError."""
        import polars as pl

        wanted = None if columns is None else list(columns)
        if wanted is not None:
            unknown = [c for c in wanted if c not in schema.STEP_COLUMNS]
            if unknown:
                raise KeyError(f"no such per-tick column: {', '.join(unknown)}")
        s = self.states(t_range_ns)
        cols: dict[str, Any] = {
            "tick": s.tick,
            "t": schema.sim_time_s(s.tick, self.tick_ns),
            "ball_x": s.ball_xy[:, 0],
            "ball_y": s.ball_xy[:, 1],
            "ball_vx": s.ball_vxy[:, 0],
            "ball_vy": s.ball_vxy[:, 1],
        }
        for r in range(schema.N_ROBOTS):
            name = f"{schema.SIDES[r // schema.N_PLAYERS][0]}{r % schema.N_PLAYERS}"
            cols[f"{name}_x"] = s.robot_xy[:, r, 0]
            cols[f"{name}_y"] = s.robot_xy[:, r, 1]
            cols[f"{name}_heading"] = s.robot_heading_rad[:, r]
        cols["score_west"] = s.score[:, 0]
        cols["score_east"] = s.score[:, 1]
        goals = self._goal_ticks(s)
        cols["goal"] = pl.Series("goal", [goals.get(int(k)) for k in s.tick], dtype=pl.String)
        frame = pl.DataFrame(cols)

        metric_frames = []
        state_frames = []
        reward_frames = []
        for side in schema.SIDES:
            need_metrics = wanted is None or any(c.startswith(f"{side}.") and c != f"{side}.reward" for c in wanted)
            need_reward = wanted is None or f"{side}.reward" in wanted
            topic = schema.metrics_topic(side)
            if not need_metrics:
                pass
            elif self.has(topic):
                m = self.metrics(side, t_range_ns)
                mf = {"tick": m.tick} | {f"{side}.{n}": m.values[:, i] for i, n in enumerate(schema.METRIC_NAMES)}
                metric_frames.append(pl.DataFrame(mf))
                names = np.array(schema.POSSESSION_STATES, dtype=object)[m.possession.astype(np.int64)]
                state_frames.append(
                    pl.DataFrame(
                        {"tick": m.tick, f"{side}.ballPossessionState": pl.Series(names.tolist(), dtype=pl.String)}
                    )
                )
            else:
                warnings.warn(
                    f"{self.path.name}: no {topic} channel; its columns are absent", MissingChannelWarning, stacklevel=2
                )
            topic = schema.reward_topic(side)
            if not need_reward:
                pass
            elif self.has(topic):
                rw = self.rewards(side, t_range_ns)
                reward_frames.append(pl.DataFrame({"tick": rw.tick, f"{side}.reward": rw.total}))
            else:
                warnings.warn(
                    f"{self.path.name}: no {topic} channel; its column is absent", MissingChannelWarning, stacklevel=2
                )
        for extra in metric_frames + state_frames + reward_frames:
            extra = extra.unique(subset="tick", keep="first", maintain_order=True)
            frame = frame.join(extra, on="tick", how="left", maintain_order="left")
        if wanted is not None:
            frame = frame.select([c for c in wanted if c in frame.columns])
        return frame

    def decisions_frame(self, t_range_ns: tuple[int, int] | None = None) -> pl.DataFrame:
        """The learners' decisions as a table, one row each: tick, t, robot, team, player, state, action,
        action_name (from the config's ``learner.<side>.action_names``, null without), reward, epsilon, x, y."""
        import polars as pl

        d = self.decisions(t_range_ns)
        names: dict[str, list[str]] = {}
        for side, entry in (self.config.get("learner") or {}).items():
            if isinstance(entry, dict) and isinstance(entry.get("action_names"), list):
                names[side] = [str(n) for n in entry["action_names"]]
        team = np.where(d.robot < schema.N_PLAYERS, "west", "east")
        action_name = [
            names[t][a] if t in names and 0 <= a < len(names[t]) else None
            for t, a in zip(team.tolist(), d.action.tolist(), strict=True)
        ]
        return pl.DataFrame(
            {
                "tick": d.tick,
                "t": schema.sim_time_s(d.tick, self.tick_ns),
                "robot": d.robot,
                "team": pl.Series(team.tolist(), dtype=pl.String),
                "player": d.robot % schema.N_PLAYERS,
                "state": d.state,
                "action": d.action,
                "action_name": pl.Series(action_name, dtype=pl.String),
                "reward": d.reward,
                "epsilon": d.epsilon,
                "x": d.x,
                "y": d.y,
            }
        )

    def _goal_ticks(self, s: StateArrays) -> dict[int, str]:
        goals: dict[int, str] = {}
        for e in self.events:
            if e.kind != "goal":
                continue
            team = next(
                (e.detail[k] for k in (schema.GOAL_TEAM_KEY, "team", "scorer") if e.detail.get(k) in schema.SIDES),
                None,
            )
            if team is None:  # fall back to the score change at that tick
                i = np.searchsorted(s.tick, e.tick)
                if i < len(s.tick) and s.tick[i] == e.tick:
                    before = s.score[i - 1] if i > 0 else np.zeros(2, dtype=np.int64)
                    delta = s.score[i] - before
                    if delta[0] > 0 and delta[1] == 0:
                        team = "west"
                    elif delta[1] > 0 and delta[0] == 0:
                        team = "east"
            if team is None:
                self._warn(f"{self.path.name}: goal event at tick {e.tick} does not say which team scored")
                continue
            goals[e.tick] = str(team)
        return goals

    # -- misc -------------------------------------------------------------------------------------

    def close(self) -> None:
        """Nothing to release (files are opened per read); kept for symmetry with the writer."""

    def __enter__(self) -> Log:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = ", recovered" if self.recovered else ""
        return f"<recorder.Log {self.path.name}: {len(self._channels)} channels{state}>"
