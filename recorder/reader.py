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

This module is the :class:`Log` object: opening a file (is it a soccerlog log, its format and config), its
channels and their health, the damage report, and the reading API. What it builds on, one concept each:
``_records`` (a record, a chunk or an attachment read defensively), ``_index`` (where the records are: the
summary, or a scan), ``_decode`` (messages into arrays), ``_tables`` (the polars tables), ``errors``.
"""

from __future__ import annotations

import builtins
import io
import json
import mmap
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from mcap.data_stream import ReadDataStream

from recorder import _index, _mcap, schema
from recorder._codec import ChannelCodec, decode_event
from recorder._decode import ChannelDecoder, MessageClasses
from recorder._index import FileIndex
from recorder._records import AttachmentRef, ChunkRef, Damage, chunk_messages, iter_records, read_attachment, read_chunk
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
from recorder.errors import LogError, RecoveryWarning

if TYPE_CHECKING:
    import polars as pl  # imported by the two table methods: opening and reading arrays does not load polars

__all__ = [
    "ChannelHealth",
    "ChannelInfo",
    "Log",
    "open",
    "open_quietly",
    "tick_gaps",
]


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


def open(path: str | os.PathLike[str]) -> Log:  # noqa: A001 - the package's entry point, recorder.open
    """Open a soccerlog log for reading. Raises :class:`LogError` if it is not one."""
    return Log(path)


def open_quietly(path: str | os.PathLike[str]) -> Log:
    """``open`` without the damage warnings (kept in ``Log.warnings``): for callers that only ask whether a
    log is complete, such as a resuming run deciding what to play again."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RecoveryWarning)
        return Log(path)


class Log:
    """A soccerlog log opened for reading. See the module docstring; build it with ``recorder.open``."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.warnings: list[str] = []
        self.recovered = False
        self.profile = ""
        self.library = ""
        self.format: dict[str, str] = {}
        #: The log's metric set (``schema.METRIC_SETS``): what its format version says.
        self.metric_set = schema.DEFAULT_METRIC_SET
        self._specs = dict(schema.CHANNELS_BY_TOPIC)
        self.config: dict[str, Any] = {}
        self.start_time_ns = 0
        self.tick_ns = schema.DEFAULT_TICK_NS
        self._index = FileIndex()
        self._chunk_status: dict[int, str | None] = {}  # chunk offset -> damage reason, None = good
        self._classes = MessageClasses(self._index.schemas, self._index.channels)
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

    # -- opening --------------------------------------------------------------------------------------

    def _open(self, mm: mmap.mmap) -> None:
        if mm[:8] != _mcap.MAGIC:
            raise LogError(f"{self.path}: not an MCAP file (no MCAP magic at the start)")
        self._read_header(mm)
        found = _index.read_summary(mm, self._after_header)
        reason = found if isinstance(found, str) else None
        if isinstance(found, FileIndex):
            self._set_index(found)
            for name, why in found.unreadable_metadata.items():
                self._warn(f"{self.path.name}: metadata record {name!r} is unreadable ({why})")
        else:
            self.recovered = True
            index, scanned_to, stop = _index.scan(mm, self._after_header)
            self._set_index(index)
            _index.resolve_unknown_chunks(self.path, index, self._chunk_damaged)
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

    def _set_index(self, index: FileIndex) -> None:
        self._index = index
        self._classes = MessageClasses(index.schemas, index.channels)

    def _read_header(self, mm: mmap.mmap) -> None:
        try:
            op, body, end = next(iter_records(mm, 8, len(mm)))
        except (StopIteration, Damage):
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

    def _identify(self) -> None:
        fmt = self._index.metadata.get(schema.METADATA_FORMAT)
        ours = any(s.name.startswith(schema.PACKAGE + ".") for s in self._index.schemas.values())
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
            extended = {c.full_type for c in schema.EXTENDED_CHANNELS} - {c.full_type for c in schema.CHANNELS}
            if any(s.name in extended for s in self._index.schemas.values()):  # the channels say the set
                self.metric_set = "extended"
                self._specs = {c.topic: c for c in schema.EXTENDED_CHANNELS}
        else:
            if fmt.get("format") != schema.FORMAT_NAME:
                raise LogError(f"{self.path}: not a soccerlog log (format {fmt.get('format')!r})")
            try:
                version = int(fmt.get("format_version", "0"))
                self.start_time_ns = int(fmt.get("start_time_ns", "0"))
                self.tick_ns = int(fmt.get("tick_ns", str(schema.DEFAULT_TICK_NS)))
            except ValueError as exc:
                raise LogError(f"{self.path}: damaged {schema.METADATA_FORMAT!r} metadata ({exc})") from exc
            if version > schema.MAX_FORMAT_VERSION:
                raise LogError(
                    f"{self.path}: written in soccerlog log format {version}; this reader knows up to "
                    f"{schema.MAX_FORMAT_VERSION}"
                )
            self.metric_set = schema.metric_set_of_version(version)
            named = fmt.get("metric_set", schema.DEFAULT_METRIC_SET)
            if named != self.metric_set:
                raise LogError(
                    f"{self.path}: damaged {schema.METADATA_FORMAT!r} metadata (format {version} holds the "
                    f"{self.metric_set} metric set, the metadata names {named!r})"
                )
            self._specs = {c.topic: c for c in schema.channels_of(self.metric_set)}
            self.format = dict(fmt)
        raw = self._index.metadata.get(schema.METADATA_CONFIG)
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
        self._topic_ids = {ch.topic: cid for cid, ch in sorted(self._index.channels.items())}

    # -- warnings ---------------------------------------------------------------------------------

    def _warn(self, message: str) -> None:
        if message in self.warnings:
            return
        self.warnings.append(message)
        warnings.warn(message, RecoveryWarning, stacklevel=3)

    def _chunk_damaged(self, chunk: ChunkRef, reason: str) -> None:
        self.recovered = True
        if self._chunk_status.get(chunk.offset) is not None:
            return
        self._chunk_status[chunk.offset] = reason
        topics = sorted(
            self._index.channels[cid].topic if cid in self._index.channels else f"channel {cid}"
            for cid in (chunk.channels or {})
        )
        counts = [n for n in (chunk.channels or {}).values() if n >= 0]
        what = f"{', '.join(topics) or 'unknown channel'}"
        if chunk.start_ns >= self.start_time_ns + self.tick_ns:
            k0 = (chunk.start_ns - self.start_time_ns) // self.tick_ns - 1
            k1 = (chunk.end_ns - self.start_time_ns) // self.tick_ns - 1
            what += f", ticks {k0}..{k1}"
        n = f"its {sum(counts)} messages were" if counts else "its messages were"
        self._warn(f"{self.path.name}: corrupt chunk at byte {chunk.offset} ({what}): {reason}; {n} skipped")

    # -- chunks of a channel --------------------------------------------------------------------------

    def _chunks_of(self, cid: int, t_range_ns: tuple[int, int] | None) -> list[ChunkRef]:
        out = []
        for chunk in self._index.chunks:
            if chunk.channels is not None and cid not in chunk.channels:
                continue
            if t_range_ns is not None and (chunk.end_ns < t_range_ns[0] or chunk.start_ns >= t_range_ns[1]):
                continue
            out.append(chunk)
        return out

    # -- reading tick channels --------------------------------------------------------------------

    def _read_ticks(self, topic: str, t_range_ns: tuple[int, int] | None) -> _Batch:
        """The ticks of `topic`, as its batch type (``BATCH_TYPES[spec.kind]``: the public readers cast to it)."""
        spec = self._specs[topic]
        codec = self._codecs.get(topic) or self._codecs.setdefault(topic, ChannelCodec(spec))
        cid = self._topic_ids.get(topic)
        if cid is None:
            return codec.empty()
        if t_range_ns is not None:
            t_range_ns = (int(t_range_ns[0]), int(t_range_ns[1]))
        decoder = ChannelDecoder(codec, cid, lambda: self._classes.of(cid))
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks_of(cid, t_range_ns):
                try:
                    decoder.add(chunk, read_chunk(chunk, f))
                except Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
        batch: _Batch = decoder.batch(t_range_ns)  # the codec's batch type
        if spec.one_per_tick:
            self._check_gaps(topic, batch.tick, full=t_range_ns is None)
        return batch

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
        return cast(StateArrays, self._read_ticks(schema.TOPIC_STATE, t_range_ns))

    def actions(self, t_range_ns: tuple[int, int] | None = None) -> ActionArrays:
        return cast(ActionArrays, self._read_ticks(schema.TOPIC_ACTIONS, t_range_ns))

    def metrics(self, side: str, t_range_ns: tuple[int, int] | None = None) -> MetricArrays:
        return cast(MetricArrays, self._read_ticks(schema.metrics_topic(side), t_range_ns))

    def rewards(self, side: str, t_range_ns: tuple[int, int] | None = None) -> RewardArrays:
        return cast(RewardArrays, self._read_ticks(schema.reward_topic(side), t_range_ns))

    def decisions(self, t_range_ns: tuple[int, int] | None = None) -> DecisionArrays:
        """A learner's decisions (``/learner/decisions``), in (tick, robot) order; empty if the log has none."""
        return cast(DecisionArrays, self._read_ticks(schema.TOPIC_DECISIONS, t_range_ns))

    def individuals(self) -> IndividualArrays:
        """A GA run log's individuals (``/evolve/individuals``), in (generation, index) order."""
        return cast(IndividualArrays, self._read_ticks(schema.TOPIC_INDIVIDUALS, None))

    def generations(self) -> GenerationArrays:
        """A GA run log's generation summaries (``/evolve/generations``)."""
        return cast(GenerationArrays, self._read_ticks(schema.TOPIC_GENERATIONS, None))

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
        for cid, ch in sorted(self._index.channels.items()):
            sch = self._index.schemas.get(ch.schema_id)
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
        if self._index.stats_counts is not None:
            return dict(self._index.stats_counts)
        counts: dict[int, int | None] = dict.fromkeys(self._index.channels, 0)
        for chunk in self._index.chunks:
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
        size = ChannelCodec(self._specs[topic]).record_size
        total = 0
        with builtins.open(self.path, "rb") as f:
            for chunk in self._chunks_of(cid, None):
                try:
                    data = read_chunk(chunk, f)
                    self._chunk_status.setdefault(chunk.offset, None)
                    if list(chunk.channels or ()) == [cid] and len(data) % size == 0 and data[:1] == b"\x05":
                        total += len(data) // size
                    else:
                        total += len(chunk_messages(data, cid)[0])
                except Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
        return total

    def channel_health(self) -> dict[str, ChannelHealth]:
        """Topic -> what of that channel reads back and what is lost (reads and checks every chunk)."""
        recorded = self._index.stats_counts
        out = {}
        for cid, ch in sorted(self._index.channels.items()):
            spec = self._specs.get(ch.topic)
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

    def _verify_chunk(self, chunk: ChunkRef, f: Any) -> None:
        if chunk.offset not in self._chunk_status:
            try:
                read_chunk(chunk, f)
                self._chunk_status[chunk.offset] = None
            except Damage as exc:
                self._chunk_damaged(chunk, str(exc))

    def verify(self) -> list[str]:
        """Read every chunk and attachment and check its CRC; returns (and warns) what is damaged."""
        with builtins.open(self.path, "rb") as f:
            for chunk in self._index.chunks:
                self._verify_chunk(chunk, f)
        self._n_ticks = None
        _ = self.attachments
        return list(self.warnings)

    @property
    def time_range_ns(self) -> tuple[int, int] | None:
        """(first, last) log time of any message, or None for an empty log."""
        if not self._index.chunks:
            return None
        return min(c.start_ns for c in self._index.chunks), max(c.end_ns for c in self._index.chunks)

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
                    data = read_chunk(chunk, f)
                    times, payloads = chunk_messages(data, cid)
                    cls = self._classes.of(cid)
                    try:
                        events = [decode_event(cls, p) for p in payloads]
                    except Exception as exc:
                        raise Damage(f"event does not decode ({type(exc).__name__})") from exc
                except Damage as exc:
                    self._chunk_damaged(chunk, str(exc))
                    continue
                found += [(t, len(found) + i, e) for i, (t, e) in enumerate(zip(times, events, strict=True))]
        self.events = [e for _, _, e in sorted(found, key=lambda x: (x[0], x[1]))]

    @property
    def attachment_names(self) -> list[str]:
        return [a.name for a in self._index.attachments]

    @property
    def attachment_media_types(self) -> dict[str, str]:
        """Name -> media type of every attachment the log indexes (`attachments` has the data that reads back)."""
        return {a.name: a.media_type for a in self._index.attachments}

    @property
    def attachments(self) -> dict[str, bytes]:
        """Name -> data of every attachment whose CRC checks out."""
        out: dict[str, bytes] = {}
        with builtins.open(self.path, "rb") as f:
            for ref in self._index.attachments:
                data = self._attachment(ref, f)
                if data is not None:
                    out[ref.name] = data
        return out

    def attachment(self, name: str) -> bytes:
        """The data of one attachment; KeyError if there is none by that name (or it is damaged)."""
        with builtins.open(self.path, "rb") as f:
            for ref in self._index.attachments:
                if ref.name == name:
                    data = self._attachment(ref, f)
                    if data is not None:
                        return data
        raise KeyError(name)

    def _attachment(self, ref: AttachmentRef, f: Any) -> bytes | None:
        try:
            return read_attachment(ref, f)
        except Damage as exc:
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
        from recorder import _tables

        return _tables.steps_frame(self, t_range_ns, columns)

    def decisions_frame(self, t_range_ns: tuple[int, int] | None = None) -> pl.DataFrame:
        """The learners' decisions as a table, one row each: tick, t, robot, team, player, state, action,
        action_name (from the config's ``learner.<side>.action_names``, null without), reward, epsilon, x, y."""
        from recorder import _tables

        return _tables.decisions_frame(self, t_range_ns)

    # -- misc -------------------------------------------------------------------------------------

    def close(self) -> None:
        """Nothing to release (files are opened per read); kept for symmetry with the writer."""

    def __enter__(self) -> Log:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = ", recovered" if self.recovered else ""
        return f"<recorder.Log {self.path.name}: {len(self._index.channels)} channels{state}>"
