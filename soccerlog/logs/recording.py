"""Recording a game: a game sink that buffers ticks, scores each batch and writes it through the log layer.

Every batch of ticks (10 s of simulated time by default) is turned into arrays, scored with
`scoring.score_ticks` (the metric and reward functions `rescore` calls on logged states; rescore calls them
itself, once over the whole game and for many weight vectors at once), written and flushed to the
file as chunks, so a crash loses at most the batch being collected (10 s of game). Where processes can
fork, the scoring and writing run in a child process fed through a pipe (the game loop only collects
rows); the bytes of the log do not depend on where they were written.

The log follows the output rules of `soccerlog.infra.outputs`: it is written as ``OUT.partial`` (locked by the
game process, so a second recording to the same output fails at once) and renamed onto ``OUT`` when the
game ends and the log is finished, also after a clean interruption. A killed recording leaves
``OUT.partial``, readable up to its last batch (``soccerlog info``, ``soccerlog recover``).
"""

from __future__ import annotations

import atexit
import contextlib
import functools
import importlib.metadata
import multiprocessing
import os
import signal
from collections.abc import Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any
from weakref import WeakSet

import numpy as np

import recorder
from recorder.arrays import ActionArrays, DecisionArrays, Event, MetricArrays, RewardArrays, StateArrays
from soccerlog import __version__
from soccerlog.infra.outputs import OutputLock, check_output, commit, lock_partial, partial_path
from soccerlog.scoring.metrics import DEFAULT_PARAMS, MetricParams
from soccerlog.scoring.reward import SIDES, RewardVariant, Weights
from soccerlog.scoring.ticks import ScoredTicks, goal_codes, score_ticks
from soccerlog.sim.game import GameConfig, GameResult, TickRecord, TickRows
from soccerlog.sim.world import World

PACKAGES = ("soccerlog", "numpy", "pymunk", "mcap", "protobuf", "rerun-sdk", "polars")


def package_versions() -> dict[str, str]:
    """Versions of the packages that shape a log, for its metadata."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "unknown"
    return out


def game_log_config(
    config: GameConfig, weights: Weights, *, weights_source: str, params: MetricParams, extra: dict[str, Any]
) -> dict[str, Any]:
    """The config stored in a game log's metadata (JSON-ready)."""
    return {
        "soccerlog_version": __version__,
        "game": {
            "west": config.west,
            "east": config.east,
            "seed": config.seed,
            "seconds": config.seconds,
            "ticks": config.ticks,
            "tick_s": config.sim.tick_s,
        },
        "sim": config.sim.to_dict(),
        "metric_params": params.to_dict(),
        "weights": weights.to_dict(),
        "weights_source": weights_source,
        "packages": package_versions(),
        **extra,
    }


@dataclass(frozen=True, eq=False)
class _Batch:
    """One batch of ticks as arrays, with the events of its ticks: what the scorer and writer get."""

    ticks: np.ndarray  # (N,) int64
    state: np.ndarray  # (N, 54) float64: World.snapshot rows
    commands: np.ndarray  # (N, 10, 5) float64: heading, speed, kick, action, state
    scores: np.ndarray  # (N, 2) int64
    events: list[Event]  # the events of these ticks (goals included)
    decisions: DecisionArrays | None = None  # learners' decisions completed since the last batch
    attachments: tuple[tuple[str, bytes, str], ...] = ()  # (name, data, media type), e.g. policy snapshots


@dataclass(frozen=True, kw_only=True, eq=False)
class _WriterSetup:
    """What a `_BatchWriter` is made of; a `_BackgroundWriter` hands it to its process."""

    path: str | Path
    log_config: dict[str, Any]
    tick_ns: int
    weights: Weights
    params: MetricParams
    variant: RewardVariant | None = None


class _BatchWriter:
    """Scores each batch (`scoring.score_ticks`: the metric and reward functions `rescore` calls) and writes it."""

    def __init__(self, setup: _WriterSetup) -> None:
        self._writer = recorder.LogWriter(
            setup.path, config=setup.log_config, tick_ns=setup.tick_ns, metric_set=setup.weights.metric_set.name
        )
        self._weights, self._params = setup.weights, setup.params
        variant = setup.variant
        self._variant = variant if variant is not None and not variant.is_paper else None
        self._phi = dict.fromkeys(SIDES, 0.0)
        self._prev_has = (False, False)

    def write(self, b: _Batch) -> None:
        self.write_all([b])

    def write_all(self, batches: Sequence[_Batch]) -> None:
        """Write `batches` in order, each flushed as its own chunks, with their ticks scored in one call (a writer
        that has fallen behind catches up at numpy's pace, not at 200 ticks a call): the bytes of writing them
        one by one, since every metric and reward is a function of its tick (and possession of the one before)."""
        w = self._writer
        scored = self._score([b for b in batches if len(b.ticks)])
        start = 0
        for b in batches:
            if len(b.ticks):
                self._write_ticks(b, scored, start=start)
                start += len(b.ticks)
            if b.decisions is not None:
                w.write_decisions(b.decisions)
            for name, data, media_type in b.attachments:
                w.attach(name, data, media_type)
            w.flush()

    def _score(self, batches: Sequence[_Batch]) -> ScoredTicks | None:
        if not batches:
            return None
        ticks = np.concatenate([b.ticks for b in batches])
        state = np.concatenate([b.state for b in batches])
        goals = [(e.tick, str(e.detail["side"])) for b in batches for e in b.events if e.kind == "goal"]
        scored = score_ticks(
            state[:, 4:].reshape(len(ticks), 10, 5)[:, :, 0:2],
            state[:, 0:2],
            goal_codes(ticks, goals),
            weights=self._weights,
            params=self._params,
            prev_has=self._prev_has,
        )
        self._prev_has = scored.metrics.last_has
        return scored

    def _write_ticks(self, b: _Batch, scored: ScoredTicks | None, *, start: int) -> None:
        assert scored is not None
        w = self._writer
        ticks = slice(start, start + len(b.ticks))
        for e in b.events:
            w.write_event(e)
        robots = b.state[:, 4:].reshape(len(b.ticks), 10, 5)
        w.write_states(
            StateArrays(
                tick=b.ticks,
                ball_xy=b.state[:, 0:2],
                ball_vxy=b.state[:, 2:4],
                robot_xy=robots[:, :, 0:2],
                robot_heading_rad=robots[:, :, 2],
                robot_vxy=robots[:, :, 3:5],
                score=b.scores,
            )
        )
        c = b.commands
        w.write_actions(
            ActionArrays(
                tick=b.ticks,
                heading_rad=c[:, :, 0],
                speed=c[:, :, 1],
                kick=c[:, :, 2] != 0.0,
                action=c[:, :, 3].astype(np.int32),
                state=c[:, :, 4].astype(np.int64),
            )
        )
        for side in SIDES:
            # the weights' metric set: the twelve, or the extended set's fourteen
            values, possession = scored.values(side)[ticks], scored.metrics.possession(side)[ticks]
            w.write_metrics(side, MetricArrays(tick=b.ticks, values=values, possession=possession))
            immediate, delayed = scored.immediate[side][ticks], scored.delayed[side][ticks]
            total = immediate + delayed  # ScoredTicks.total of these ticks
            if self._variant is not None:  # the immediate channel holds the shaped part, delayed the goal part
                phi = immediate
                immediate, delayed = self._variant.apply(immediate, delayed, self._phi[side])
                self._phi[side] = float(phi[-1])
                total = immediate + delayed
            w.write_rewards(side, RewardArrays(tick=b.ticks, immediate=immediate, delayed=delayed, total=total))

    def close(self, end_event: Event | None) -> None:
        try:
            if end_event is not None:
                self._writer.write_event(end_event)
        finally:
            self._writer.close()


#: The most batches a writer process that has fallen behind takes in one `write_all` (30 batches: 5 minutes of game)
CATCH_UP_BATCHES = 30


def _writer_process(conn: Connection, parent_end: Connection, setup: _WriterSetup) -> None:
    """A forked writer: batches in, the log out. It answers "ready" (or an error) once the file is open,
    and "closed" (or an error) when told to close; after an error it finishes the file as far as it got.
    When the game process dies without closing, the pipe ends and the file is left as a crash leaves it:
    unfinished, readable up to the last batch. It leaves by `os._exit`: nothing inherited from the game
    process (atexit handlers, standard streams, other threads' locks) is run or touched."""
    parent_end.close()  # our copy of the game's end: the pipe must end when the game process does
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the whole process group: the game
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # process stops cooperatively and then closes us
    code = 1
    try:
        code = _serve(conn, setup)
    finally:
        os._exit(code)


def _serve(conn: Connection, setup: _WriterSetup) -> int:
    try:
        bw = _BatchWriter(setup)
    except Exception as exc:  # noqa: BLE001 - reported to the game process, which raises it
        conn.send(("error", exc))
        return 1
    conn.send(("ready", None))
    try:
        message: tuple[str, Any] | None = None
        while True:
            try:
                kind, payload = message if message is not None else conn.recv()
            except EOFError:
                return 1  # the game process is gone: leave the log unfinished, as after a crash
            message = None
            if kind == "batch":
                batches = [payload]  # and the batches waiting behind it, written at once (write_all)
                while len(batches) < CATCH_UP_BATCHES and conn.poll():
                    try:
                        message = conn.recv()
                    except EOFError:
                        break  # the batches in hand are written; the next recv says the game process is gone
                    if message[0] != "batch":
                        break
                    batches.append(message[1])
                    message = None
                bw.write_all(batches)
            else:
                bw.close(payload)
                conn.send(("closed", None))
                return 0
    except Exception as exc:  # noqa: BLE001
        with contextlib.suppress(Exception):
            bw.close(None)
        conn.send(("error", exc))
        return 1


class _BackgroundWriter:
    """A `_BatchWriter` in a forked process, so scoring, encoding and compressing run on another core.

    The first error the writer reports is raised in the game process (at the next batch or at close);
    after it, batches are dropped and closing only reaps the process, so the error is not masked.
    """

    def __init__(self, setup: _WriterSetup) -> None:
        """`setup` is `_BatchWriter`'s, which the writer process makes."""
        ctx = multiprocessing.get_context("fork")
        self._conn, child = ctx.Pipe()
        self._failed = False
        self._process = ctx.Process(target=_writer_process, args=(child, self._conn, setup), name="soccerlog-writer")
        self._process.start()
        child.close()
        try:
            self._reply("ready")
        except BaseException:
            self._end()
            raise

    def _reply(self, expected: str | None) -> None:
        """Take the writer's next message: `expected`, or an error, which is raised (None: only an error)."""
        try:
            kind, payload = self._conn.recv()
        except EOFError:
            kind, payload = "error", RecordingError("the log writer process ended unexpectedly")
        if kind == "error":
            self._failed = True
            raise payload
        assert expected is not None and kind == expected, kind

    @property
    def failed(self) -> bool:
        return self._failed

    def write(self, batch: _Batch) -> None:
        if self._failed:
            return
        if self._conn.poll():  # only an error (or the pipe's end) can be waiting
            self._reply(None)
        try:
            self._conn.send(("batch", batch))
        except OSError:  # a broken pipe: the writer is gone; say why if it did
            self._reply(None)

    def close(self, end_event: Event | None) -> None:
        try:
            if not self._failed:
                with contextlib.suppress(OSError):  # a broken pipe: the reply says what ended the writer
                    self._conn.send(("close", end_event))
                self._reply("closed")
        finally:
            self._end()

    def _end(self) -> None:
        self._conn.close()
        self._process.join()


class RecordingError(OSError):
    """The log could not be written: the writer process ended without saying why."""


def background_writing_available() -> bool:
    """Whether batches can be written in a forked process (POSIX); elsewhere they are written in-process."""
    return "fork" in multiprocessing.get_all_start_methods()


_OPEN_SINKS: WeakSet[RecordingSink] = WeakSet()


def _finish_open_sinks() -> None:
    """At interpreter exit: write and finish the logs of sinks whose game never ended (no game_end)."""
    for sink in list(_OPEN_SINKS):
        with contextlib.suppress(Exception):
            sink.abandon()


@functools.cache
def _register_exit_hook() -> None:
    atexit.register(_finish_open_sinks)


@dataclass(eq=False)
class RecordingSink:
    """A `game.Sink` that writes the game to an MCAP log at `path` (as `path`.partial until it is finished;
    an existing `path` is refused unless `force`, see `soccerlog.infra.outputs`).

    Each batch of `batch_ticks` ticks (10 s of game) is scored, written and flushed; a crash loses at
    most the batch being collected. With `background` (the default where processes can fork) the scoring
    and writing run in a separate process, off the game loop; the log is byte for byte the same.

    >>> from soccerlog.play.game import play_game
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "g.mcap")
    >>> _ = play_game(GameConfig("brian", "null", seconds=2.0), sinks=[RecordingSink(path)])
    >>> recorder.open(path).n_ticks
    40
    """

    path: str | Path
    weights: Weights = field(default_factory=Weights.equal)
    weights_source: str = "equal"
    params: MetricParams = DEFAULT_PARAMS
    batch_ticks: int = 200
    extra_config: dict[str, Any] = field(default_factory=dict)
    background: bool = field(default_factory=background_writing_available)
    force: bool = False
    variant: RewardVariant | None = None  # the rewards written: the paper's unless given
    _lock: OutputLock | None = None
    _failed: bool = False
    _writer: _BatchWriter | _BackgroundWriter | None = None
    # The batch's ticks as flat lists of numbers, which the (compiled) game loop fills itself (`sim.game.TickRows`:
    # no TickRecord and no Python call a tick; numpy reads a flat list of numbers ten times faster than tuples).
    rows: TickRows = field(init=False)
    _decisions: list[DecisionArrays] = field(default_factory=list)
    _attachments: list[tuple[str, bytes, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.rows = TickRows(batch_ticks=self.batch_ticks)

    def write_decisions(self, decisions: DecisionArrays) -> None:
        """Queue a learner's completed decisions for the next batch (a learner team calls this)."""
        self._decisions.append(decisions)

    def attach(self, name: str, data: bytes, media_type: str) -> None:
        """Queue an attachment (a policy snapshot) for the next batch."""
        self._attachments.append((name, bytes(data), media_type))

    def start(self, config: GameConfig, world: World) -> None:
        self._config = config
        extra = dict(self.extra_config)
        if self.variant is not None and not self.variant.is_paper:
            extra["reward_variant"] = self.variant.to_dict()
        log_config = game_log_config(
            config, self.weights, weights_source=self.weights_source, params=self.params, extra=extra
        )
        check_output(self.path, force=self.force)
        partial = partial_path(self.path)
        self._lock = lock_partial(self.path, force=self.force)
        setup = _WriterSetup(
            path=partial,
            log_config=log_config,
            tick_ns=round(config.sim.tick_s * 1e9),
            weights=self.weights,
            params=self.params,
            variant=self.variant,
        )
        try:
            self._writer = _BackgroundWriter(setup) if self.background else _BatchWriter(setup)
        except BaseException:
            self._lock.release()
            with contextlib.suppress(OSError):
                partial.unlink()
            raise
        _register_exit_hook()  # after the writer process started, so it runs before multiprocessing's own
        _OPEN_SINKS.add(self)

    def tick(self, record: TickRecord) -> None:
        """Take a tick from its record (the game loop fills `rows` itself and calls `batch_full`)."""
        if self.rows.add_record(record):
            self.batch_full()

    def batch_full(self) -> None:
        """Score and write the batch in `rows`."""
        self._flush(self._writer)

    def end(self, result: GameResult) -> None:
        self._finish(result)

    def abandon(self) -> None:
        """Write what is buffered and finish the log without a game end (a game that was never ended)."""
        self._finish(None)

    def _finish(self, result: GameResult | None) -> None:
        writer, self._writer = self._writer, None
        if writer is None:
            return
        _OPEN_SINKS.discard(self)
        end_event = None
        flushed = False
        try:
            if self._failed:  # the error was raised already; close what the writer has
                return
            self._flush(writer)
            if result is not None:
                detail: dict[str, str | int | float] = {
                    "reason": "complete" if result.ticks == self._config.ticks else "interrupted",
                    "ticks": result.ticks,
                    "west": result.score_west,
                    "east": result.score_east,
                }
                end_event = Event(max(result.ticks - 1, 0), "game_end", detail)
            flushed = True
        finally:
            try:
                writer.close(end_event)
                if flushed and not self._failed:  # every tick written: the log takes its name (else .partial)
                    commit(partial_path(self.path), self.path)
            finally:
                if self._lock is not None:
                    self._lock.release()

    def _flush(self, writer: _BatchWriter | _BackgroundWriter | None) -> None:
        if writer is None or not (len(self.rows) or self._decisions or self._attachments):
            return
        # Take the buffers first: a flush cut short (an exception, Ctrl-C) loses its own batch only.
        rows = self.rows.take()
        decisions, self._decisions = self._decisions, []
        attachments, self._attachments = tuple(self._attachments), []
        merged = None
        if decisions:
            merged = DecisionArrays.concat(decisions)
            merged = merged.select(np.lexsort((merged.robot, merged.tick)))
        n = len(rows)
        if n:
            state = np.frombuffer(rows.state.getvalue(), dtype="<f8").reshape(n, -1)
            cmds = np.frombuffer(rows.commands.getvalue(), dtype="<f8").reshape(n, 10, 5)
        else:  # only decisions or attachments (a learner's last ones, at the end)
            state, cmds = np.zeros((0, 54)), np.zeros((0, 10, 5))
        try:
            self._write(
                writer,
                _Batch(
                    ticks=np.frombuffer(rows.ticks.getvalue(), dtype="<i8"),
                    state=state,
                    commands=cmds,
                    scores=np.frombuffer(rows.scores.getvalue(), dtype="<i8").reshape(n, 2),
                    events=[Event(e.tick, e.kind, dict(e.detail)) for e in rows.events],
                    decisions=merged,
                    attachments=attachments,
                ),
            )
        except BaseException:
            self._failed = True  # the log misses this batch: it is not finished cleanly, whatever comes next
            raise

    def _write(self, writer: _BatchWriter | _BackgroundWriter, batch: _Batch) -> None:
        writer.write(batch)
        if getattr(writer, "failed", False):  # a background writer that failed earlier drops batches
            raise RecordingError("the log writer failed earlier; this batch was not written")
