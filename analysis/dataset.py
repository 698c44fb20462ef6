"""A directory (or a list) of soccerlog logs as polars frames: games, ticks, events, decisions, individuals.

``open_dataset(DIR)`` finds every log under DIR (recursively: ``*.mcap``, and ``*.mcap.partial`` where the
finished log of that name is absent) and gives a :class:`Dataset`. Each frame is built on demand, by
opening only the logs asked for and reading only the channels the frame needs, in a thread pool (the
reader decodes whole chunks with numpy). ``games`` comes from ``DIR/catalog.parquet`` (``soccerlog index``)
for every log whose path, size and mtime still match it; only new or changed logs are opened.

Every row names its log by ``game``: the log's path relative to the dataset's root (POSIX), or the path
as given for a list of logs. A damaged log (unfinished, truncated, a corrupt chunk) is included with
what reads back and flagged (``damaged``, ``damage`` in ``games``), with one :class:`DatasetWarning` per log;
a ``.mcap`` that is no soccerlog log is left out with a warning; other files are ignored (``Dataset.ignored``).
The columns are listed in docs/datasets.md.
"""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import polars as pl

import recorder
from recorder import schema
from soccerlog.logs.damage import describe_damage
from soccerlog.logs.folders import CATALOG, RUN_LOG
from soccerlog.scoring.reward import score_rate

__all__ = [
    "CATALOG_NAME",
    "Dataset",
    "DatasetError",
    "DatasetWarning",
    "LogFile",
    "find_logs",
    "open_dataset",
]

CATALOG_NAME = CATALOG  # soccerlog/logs/folders.py names it (an evaluation folder may hold it)
LOG_SUFFIX = ".mcap"
PARTIAL_SUFFIX = ".mcap.partial"
WEIGHT_COLUMNS: tuple[str, ...] = tuple(f"weights.{m}" for m in schema.METRIC_NAMES)
MEAN_COLUMNS: tuple[str, ...] = tuple(f"mean.{side}.{m}" for side in schema.SIDES for m in schema.METRIC_NAMES)
#: The key that says whether a catalog row still describes its log.
KEY_COLUMNS: tuple[str, ...] = ("game", "size", "mtime_ns")

T = TypeVar("T")
R = TypeVar("R")


class DatasetError(ValueError):
    """Nothing to make a dataset of: no logs at the path, or none of them readable."""


class DatasetWarning(UserWarning):
    """A log is damaged (included, flagged) or is no soccerlog log (left out)."""


# ------------------------------------------------------------------------------------------ schemas
GAME_SCHEMA: dict[str, Any] = {
    "game": pl.String,
    "path": pl.String,
    "kind": pl.String,
    "west": pl.String,
    "east": pl.String,
    "seed": pl.Int64,
    "seconds": pl.Float64,
    "ticks_planned": pl.Int64,
    "ticks": pl.Int64,
    "sim_seconds": pl.Float64,
    "score_west": pl.Int64,
    "score_east": pl.Int64,
    "score_rate_west": pl.Float64,
    "score_rate_east": pl.Float64,
    "ended": pl.Boolean,
    "end_reason": pl.String,
    "weights_source": pl.String,
    **dict.fromkeys(WEIGHT_COLUMNS, pl.Float64),
    "learner_side": pl.String,
    "learner_mode": pl.String,
    "policy_source": pl.String,
    "credit": pl.String,
    "policy_trained_s": pl.Float64,
    "ga_run": pl.String,
    "ga_generation": pl.Int64,
    "ga_index": pl.Int64,
    "ga_role": pl.String,
    "damaged": pl.Boolean,
    "recovered": pl.Boolean,
    "ticks_lost": pl.Int64,
    "damage": pl.String,
    "size": pl.Int64,
    "mtime_ns": pl.Int64,
}
SUMMARY_SCHEMA: dict[str, Any] = {
    "goals_west": pl.Int64,
    "goals_east": pl.Int64,
    "return_west": pl.Float64,
    "return_east": pl.Float64,
    **dict.fromkeys(MEAN_COLUMNS, pl.Float64),
}
CATALOG_SCHEMA: dict[str, Any] = GAME_SCHEMA | SUMMARY_SCHEMA
EVENT_SCHEMA: dict[str, Any] = {
    "game": pl.String,
    "tick": pl.Int64,
    "t": pl.Float64,
    "kind": pl.String,
    "team": pl.String,
    "detail": pl.String,
}
DECISION_SCHEMA: dict[str, Any] = {
    "game": pl.String,
    "tick": pl.Int64,
    "t": pl.Float64,
    "robot": pl.Int64,
    "team": pl.String,
    "player": pl.Int64,
    "state": pl.Int64,
    "action": pl.Int32,
    "action_name": pl.String,
    "reward": pl.Float64,
    "epsilon": pl.Float64,
    "x": pl.Float64,
    "y": pl.Float64,
}
INDIVIDUAL_SCHEMA: dict[str, Any] = {
    "run": pl.String,
    "generation": pl.Int64,
    "index": pl.Int64,
    **dict.fromkeys(WEIGHT_COLUMNS, pl.Float64),
    "fitness": pl.Float64,
    "train_seed": pl.Int64,
    "train_log": pl.String,
    "eval_logs": pl.List(pl.String),
}


# ---------------------------------------------------------------------------------------- discovery
@dataclass(frozen=True)
class LogFile:
    """One log of a dataset: where it is, its id (``game``) and what says whether it changed."""

    path: Path
    game: str
    size: int
    mtime_ns: int

    @classmethod
    def of(cls, path: Path, game: str) -> LogFile:
        st = path.stat()
        return cls(path, game, st.st_size, st.st_mtime_ns)


def _is_log_name(name: str) -> bool:
    return name.endswith(LOG_SUFFIX) or name.endswith(PARTIAL_SUFFIX)


def find_logs(
    source: str | os.PathLike[str] | Sequence[str | os.PathLike[str]],
) -> tuple[Path | None, list[LogFile], list[Path]]:
    """(root, logs sorted by id, other files ignored) of a directory (searched recursively) or a list of log
    paths (root None). A ``.mcap.partial`` beside its finished ``.mcap`` is ignored. DatasetError if none."""
    if isinstance(source, str | os.PathLike):
        root = Path(source)
        if not root.exists():
            raise DatasetError(f"{root}: no such file or directory")
        if not root.is_dir():
            return None, [LogFile.of(root, str(root))], []
        logs, ignored = [], []
        for path in sorted(p for p in root.rglob("*") if p.is_file()):
            name = path.name
            if name.startswith(".") or not _is_log_name(name):
                if name not in (CATALOG_NAME, CATALOG_NAME + ".partial") and not name.startswith("."):  # ours
                    ignored.append(path)
                continue
            if name.endswith(PARTIAL_SUFFIX) and path.with_name(name[: -len(".partial")]).exists():
                continue
            logs.append(LogFile.of(path, path.relative_to(root).as_posix()))
        if not logs:
            others = f" ({len(ignored)} other files)" if ignored else ""
            raise DatasetError(f"{root}: no soccerlog logs (*.mcap) in this folder or below it{others}")
        return root, logs, ignored
    paths = [Path(p) for p in source]
    if not paths:
        raise DatasetError("no logs given")
    logs = []
    for p in paths:
        if not p.is_file():
            raise DatasetError(f"{p}: no such log file")
        logs.append(LogFile.of(p, str(p)))
    return None, logs, []


def pmap(fn: Callable[[T], R], items: Sequence[T], workers: int | None) -> list[R]:
    """``[fn(x) for x in items]`` on a thread pool of `workers` (default one per core), in order. The reader's
    own warnings are silenced here (each log keeps them in ``Log.warnings``); callers report them."""
    n = workers or os.cpu_count() or 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if n <= 1 or len(items) <= 1:
            return [fn(x) for x in items]
        with ThreadPoolExecutor(max_workers=min(n, len(items))) as pool:
            return list(pool.map(fn, items))


@dataclass
class _Read:
    """What one log gave a frame: its rows (or None: not a log), and why it is flagged."""

    file: LogFile
    value: Any = None
    error: str | None = None  # not a soccerlog log: left out
    damage: str | None = None  # damaged: included, flagged
    is_run: bool = False


def _open(file: LogFile) -> recorder.Log:
    return recorder.open(file.path)


def _damage_text(log: recorder.Log) -> str | None:
    return "; ".join(log.warnings) if (log.recovered or log.warnings) else None


def _guarded(fn: Callable[[LogFile, recorder.Log], Any]) -> Callable[[LogFile], _Read]:
    def run(file: LogFile) -> _Read:
        try:
            log = _open(file)
        except recorder.LogError as exc:
            return _Read(file, error=str(exc))
        value = fn(file, log)
        damage = _damage_text(log)
        if damage is not None and isinstance(value, dict) and value.get("damaged") is False:
            # damage met after the row's damage was described (a corrupt chunk of a channel read later, such
            # as the metrics a summary reads): the row says so too, as the warning does
            value["damaged"] = True
            value["damage"] = value.get("damage") or damage
        return _Read(file, value, damage=damage, is_run=log.config.get("kind") == "run")

    return run


# --------------------------------------------------------------------------------------- games rows
def _dict(value: Any) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _int(value: Any) -> int | None:
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _float(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    try:
        return float(value)
    except OverflowError:  # an int past the float range: an odd value in a log's config
        return None


def log_kind(config: dict[str, Any]) -> str:
    """What a log is, from its config: ``ga-run`` (a run log), ``ga-training``/``ga-evaluation`` (a GA
    individual's games), ``training``, ``evaluation``, ``env`` (an environment episode), ``tournament`` or
    ``game`` (a recorded scripted game).

    >>> log_kind({"learner": {"west": {"mode": "learn"}}})
    'training'
    """
    if config.get("kind") == "run":
        return "ga-run"
    role = _dict(config.get("evolve")).get("role")
    if role in ("train", "eval"):
        return "ga-training" if role == "train" else "ga-evaluation"
    learners = [e for e in _dict(config.get("learner")).values() if isinstance(e, dict)]
    if learners:
        mode = learners[0].get("mode")
        return {"learn": "training", "external": "env"}.get(str(mode), "evaluation")
    if "tournament" in config:
        return "tournament"
    return "game"


def _trained_s(entry: dict[str, Any], tick_s: float) -> float | None:
    """Simulated seconds the learner's policy had been trained for when the game began (null: no policy)."""
    ticks = _int(_dict(entry.get("policy")).get("trained_ticks"))
    return None if ticks is None else ticks * tick_s


def _game_row(file: LogFile, log: recorder.Log) -> dict[str, Any]:
    cfg = log.config
    game = _dict(cfg.get("game"))
    tick_s = _float(game.get("tick_s")) or log.tick_ns / 1e9
    states = log.states()
    damage = describe_damage(log, states.tick)
    end = next((e for e in reversed(log.events) if e.kind == "game_end"), None)
    if end is not None and _int(end.detail.get("west")) is not None and _int(end.detail.get("east")) is not None:
        sw, se = int(end.detail["west"]), int(end.detail["east"])
    elif len(states.tick):
        sw, se = (int(x) for x in states.score[-1])
    else:
        sw = se = 0
    weights = _dict(cfg.get("weights"))
    learners = {s: e for s, e in _dict(cfg.get("learner")).items() if isinstance(e, dict)}
    side, entry = next(iter(learners.items()), (None, {}))
    evolve = _dict(cfg.get("evolve"))
    row: dict[str, Any] = {
        "game": file.game,
        "path": str(file.path),
        "kind": log_kind(cfg),
        "west": game.get("west"),
        "east": game.get("east"),
        "seed": _int(game.get("seed")),
        "seconds": _float(game.get("seconds")),
        "ticks_planned": _int(game.get("ticks")),
        "ticks": len(states.tick),
        "sim_seconds": len(states.tick) * tick_s,
        "score_west": sw,
        "score_east": se,
        "score_rate_west": score_rate(sw, se),
        "score_rate_east": score_rate(se, sw),
        "ended": end is not None,
        "end_reason": None if end is None else str(end.detail.get("reason")),
        "weights_source": None if cfg.get("weights_source") is None else str(cfg.get("weights_source")),
        **{f"weights.{m}": _float(weights.get(m)) for m in schema.METRIC_NAMES},
        "learner_side": side,
        "learner_mode": entry.get("mode"),
        "policy_source": entry.get("policy_source"),
        "credit": entry.get("credit"),
        "policy_trained_s": _trained_s(entry, tick_s),
        "ga_run": evolve.get("run") if cfg.get("kind") != "run" else None,
        "ga_generation": _int(evolve.get("generation")),
        "ga_index": _int(evolve.get("index")),
        "ga_role": evolve.get("role"),
        "damaged": damage.damaged,
        "recovered": log.recovered,
        "ticks_lost": damage.ticks_lost,
        "damage": damage.note() or None,
        "size": file.size,
        "mtime_ns": file.mtime_ns,
    }
    if cfg.get("kind") == "run":
        row.update(ticks=None, sim_seconds=None, score_west=None, score_east=None, ended=None, damaged=log.recovered)
        row.update(score_rate_west=None, score_rate_east=None, ticks_lost=None, damage=_damage_text(log))
    return row


def _summary_row(log: recorder.Log) -> dict[str, Any]:
    """Per-game summaries: goals per team (goal events), returns under the recorded weights (the logged
    rewards' sum) and each metric's mean, per side (null where the log lacks the channel)."""
    row: dict[str, Any] = dict.fromkeys(SUMMARY_SCHEMA)
    if log.config.get("kind") == "run":
        return row
    for side in schema.SIDES:
        row[f"goals_{side}"] = sum(
            1
            for e in log.events
            if e.kind == "goal" and side in (e.detail.get(schema.GOAL_TEAM_KEY), e.detail.get("team"))
        )
        if log.has(schema.reward_topic(side)):
            row[f"return_{side}"] = float(np.sum(log.rewards(side).total))
        if log.has(schema.metrics_topic(side)):
            values = log.metrics(side).values
            if len(values):
                means = values.mean(axis=0)
                row |= {f"mean.{side}.{m}": float(means[i]) for i, m in enumerate(schema.METRIC_NAMES)}
    return row


def _catalog_row(file: LogFile, log: recorder.Log) -> dict[str, Any]:
    return _game_row(file, log) | _summary_row(log)


INT64_RANGE = (-(2**63), 2**63 - 1)


def _fits(value: Any, dtype: Any) -> bool:
    """Whether a value read from a log fits a column of `dtype` (null always does)."""
    if value is None:
        return True
    if dtype == pl.Int64:
        return isinstance(value, int) and not isinstance(value, bool) and INT64_RANGE[0] <= value <= INT64_RANGE[1]
    if dtype == pl.Float64:
        if isinstance(value, bool) or not isinstance(value, int | float):
            return False
        try:
            float(value)
        except OverflowError:  # an int past the float range
            return False
        return True
    if dtype == pl.String:
        return isinstance(value, str)
    if dtype == pl.Boolean:
        return isinstance(value, bool | np.bool_)
    return True


def rows_frame(rows: list[dict[str, Any]], frame_schema: dict[str, Any]) -> pl.DataFrame:
    """Rows as a frame of exactly `frame_schema`'s columns and types. A value that does not fit its column
    (a seed past int64, a team name that is a number: an odd value in one log's config) is left empty, with
    a warning naming the log, so that one log cannot make a whole folder unreadable."""
    if not rows:
        return pl.DataFrame(schema=frame_schema)
    fitted = []
    for row in rows:
        odd = [k for k, dtype in frame_schema.items() if not _fits(row.get(k), dtype)]
        if odd:
            row = dict(row) | dict.fromkeys(odd)
            what = ", ".join(f"{k}" for k in odd)
            warnings.warn(
                f"{row.get('path') or row.get('game')}: {what}: a value that does not fit the column's type; "
                "left empty",
                DatasetWarning,
                stacklevel=2,
            )
        fitted.append(row)
    return pl.DataFrame(fitted, schema=frame_schema, orient="row")


# ------------------------------------------------------------------------------------------- dataset
@dataclass
class Dataset:
    """The logs of a directory (or a list) and the frames over them; build it with :func:`open_dataset`."""

    root: Path | None
    files: list[LogFile]
    ignored: list[Path] = field(default_factory=list)
    workers: int | None = None
    use_catalog: bool = True
    skipped: dict[str, str] = field(default_factory=dict)  # game -> why it is no log (left out)
    _catalog: pl.DataFrame | None = None
    _games: pl.DataFrame | None = None
    _warned: set[str] = field(default_factory=set)
    _damage_seen: dict[str, str] = field(default_factory=dict)  # game -> the damage a read met

    # -- reading --------------------------------------------------------------------------------

    def _report(self, reads: Iterable[_Read]) -> list[_Read]:
        """Warn once per log about damage or a file that is no log; return the reads of real logs."""
        out = []
        for r in reads:
            if r.error is not None:
                self.skipped[r.file.game] = r.error
                if r.file.game not in self._warned:
                    self._warned.add(r.file.game)
                    warnings.warn(f"{r.error}; left out of the dataset", DatasetWarning, stacklevel=3)
                continue
            if r.damage is not None:
                self._flag_damaged(r.file.game, r.damage)
            if r.damage is not None and r.file.game not in self._warned:
                self._warned.add(r.file.game)
                warnings.warn(
                    f"{r.file.game}: damaged log, included with what reads back (flagged damaged): {r.damage}",
                    DatasetWarning,
                    stacklevel=3,
                )
            out.append(r)
        if not out and not any(f.game not in self.skipped for f in self.files):
            raise DatasetError(
                f"{self._where()}: none of the {len(self.files)} .mcap files is a readable soccerlog log"
            )
        return out

    def _flag_damaged(self, game: str, damage: str) -> None:
        """Remember that a read of ``game`` met damage and mark it in the frames already built (damage a later
        read met: the ticks of a corrupt metrics chunk), so that ``games["damaged"]`` agrees with the warning."""
        self._damage_seen.setdefault(game, damage)
        if self._games is not None:
            self._games = self._flagged(self._games)
        if self._catalog is not None:
            self._catalog = self._flagged(self._catalog)

    def _flagged(self, frame: pl.DataFrame) -> pl.DataFrame:
        """``frame`` with every game a read found damaged marked so (``damaged``; ``damage`` when it had none)."""
        if not self._damage_seen or "damaged" not in frame.columns:
            return frame
        for game, damage in self._damage_seen.items():
            hit = (pl.col("game") == game) & ~pl.col("damaged").fill_null(False)
            frame = frame.with_columns(
                pl.when(hit).then(True).otherwise(pl.col("damaged")).alias("damaged"),
                pl.when(hit & pl.col("damage").is_null())
                .then(pl.lit(damage))
                .otherwise(pl.col("damage"))
                .alias("damage"),
            )
        return frame

    def _where(self) -> str:
        return str(self.root) if self.root is not None else "the logs given"

    def _select(self, games: Iterable[str] | pl.DataFrame | None) -> list[LogFile]:
        """The files of `games` (ids, or a frame with a ``game`` column; default all), in dataset order."""
        files = [f for f in self.files if f.game not in self.skipped]
        if games is None:
            return files
        wanted = set(games["game"].to_list() if isinstance(games, pl.DataFrame) else games)
        unknown = wanted - {f.game for f in self.files}
        if unknown:
            raise KeyError(f"not in this dataset: {', '.join(sorted(unknown)[:3])}")
        return [f for f in files if f.game in wanted]

    def catalog(self) -> pl.DataFrame:
        """Every log (run logs included, ``kind`` ga-run) with the ``games`` columns and the per-game summaries
        (goals, returns under the recorded weights, metric means): from ``DIR/catalog.parquet`` where it is
        fresh, the other logs opened now (in parallel)."""
        if self._catalog is None:
            previous = load_catalog(self.root) if self.use_catalog and self.root is not None else None
            catalog, _ = update_catalog(self, previous)
            self._catalog = self._flagged(catalog)
        return self._catalog

    @property
    def games(self) -> pl.DataFrame:
        """One row per game log (run logs excluded): the columns of ``GAME_SCHEMA``. From the catalog when
        there is one (only the logs it does not describe are opened), else every log is opened."""
        if self._games is None:
            has_catalog = self._catalog is not None or (
                self.use_catalog and self.root is not None and load_catalog(self.root) is not None
            )
            cat = self.catalog() if has_catalog else self._read_games()
            self._games = self._flagged(cat.filter(pl.col("kind") != "ga-run").select(list(GAME_SCHEMA)))
        return self._games

    def _read_games(self) -> pl.DataFrame:
        reads = self._report(pmap(_guarded(_game_row), self._select(None), self.workers))
        return rows_frame([r.value for r in reads], GAME_SCHEMA)

    def ticks(
        self, columns: Sequence[str] | None = None, games: Iterable[str] | pl.DataFrame | None = None
    ) -> pl.DataFrame:
        """The per-tick table of each game (``Log.steps_frame``, the table ``soccerlog export`` writes), with a
        ``game`` column first; `columns` picks columns (``game`` and ``tick`` always come; only the channels of the
        columns are read), `games` picks logs.
        A log that lacks a channel has nulls in its columns."""
        if columns is not None:
            known = (*schema.STEP_COLUMNS, *schema.EXTRA_STEP_COLUMNS)
            unknown = [c for c in columns if c != "game" and c not in known]
            if unknown:
                raise KeyError(f"no such per-tick column: {', '.join(unknown)}")
        cols = None if columns is None else ["tick", *(c for c in columns if c not in ("game", "tick"))]

        def read(file: LogFile, log: recorder.Log) -> pl.DataFrame:
            frame = log.steps_frame(columns=cols)
            return frame.select(pl.lit(file.game, dtype=pl.String).alias("game"), pl.all())

        frames: list[pl.DataFrame] = [r.value for r in self._read(read, games)]  # what `read` returns
        if not frames:
            return pl.DataFrame(schema={"game": pl.String, "tick": pl.Int64})
        out = pl.concat(frames, how="diagonal_relaxed")
        if columns is not None:
            keep = list(dict.fromkeys(["game", "tick", *columns]))
            out = out.select([c for c in keep if c in out.columns])
        return out

    def _read(
        self, fn: Callable[[LogFile, recorder.Log], Any], games: Iterable[str] | pl.DataFrame | None
    ) -> list[_Read]:
        """``fn(file, log)`` over the game logs of `games` (run logs left out), in parallel, reported."""
        return [r for r in self._report(pmap(_guarded(fn), self._select(games), self.workers)) if not r.is_run]

    def events(self, games: Iterable[str] | pl.DataFrame | None = None) -> pl.DataFrame:
        """Every event of each game: game, tick, t (simulated s), kind, team (the scorer of a goal, the side of
        a kickoff; else null) and detail (its fields as JSON)."""

        def read(file: LogFile, log: recorder.Log) -> list[dict[str, Any]]:
            tick_s = log.tick_ns / 1e9
            return [
                {
                    "game": file.game,
                    "tick": e.tick,
                    "t": (e.tick + 1) * tick_s,
                    "kind": e.kind,
                    "team": next((str(e.detail[k]) for k in (schema.GOAL_TEAM_KEY, "team") if k in e.detail), None),
                    "detail": json.dumps(e.detail, sort_keys=True),
                }
                for e in log.events
            ]

        return rows_frame([row for r in self._read(read, games) for row in r.value], EVENT_SCHEMA)

    def decisions(self, games: Iterable[str] | pl.DataFrame | None = None) -> pl.DataFrame:
        """The learners' decisions (``Log.decisions_frame``: tick, t, robot, team, player, state, action,
        action_name, reward, epsilon, x, y) of every log that has them, with a ``game`` column first."""

        def read(file: LogFile, log: recorder.Log) -> pl.DataFrame | None:
            if not log.has(schema.TOPIC_DECISIONS):
                return None
            return log.decisions_frame().select(pl.lit(file.game, dtype=pl.String).alias("game"), pl.all())

        frames: list[pl.DataFrame] = [r.value for r in self._read(read, games) if r.value is not None]
        if not frames:
            return pl.DataFrame(schema=DECISION_SCHEMA)
        return pl.concat(frames, how="vertical_relaxed")

    @property
    def individuals(self) -> pl.DataFrame:
        """Every individual of every GA run log (``run.mcap``) in the dataset: run (the run folder), generation,
        index, its weights, fitness, train_seed, and its training and evaluation logs (game ids)."""
        # a run log is named RUN_LOG in its run folder; a single log (or a list) given by path may be any name
        runs = [f for f in self.files if (f.path.name == RUN_LOG or self.root is None) and f.game not in self.skipped]
        reads = self._report(
            pmap(
                _guarded(lambda f, log: log.individuals() if log.config.get("kind") == "run" else None),
                runs,
                self.workers,
            )
        )
        games = self.games
        rows = []
        for r in reads:
            if r.value is None:
                continue
            run_dir = r.file.path.parent
            run = run_dir.relative_to(self.root).as_posix() if self.root is not None else str(run_dir)
            prefix = "" if run == "." else run + "/"
            mine = games.filter(pl.col("game").str.starts_with(prefix) & (pl.col("ga_run") == run_dir.name))
            ind = r.value
            for k in range(len(ind.tick)):
                g, i = int(ind.tick[k]), int(ind.index[k])
                logs = mine.filter((pl.col("ga_generation") == g) & (pl.col("ga_index") == i)).sort("game")
                train = logs.filter(pl.col("ga_role") == "train")["game"].to_list()
                rows.append(
                    {
                        "run": run,
                        "generation": g,
                        "index": i,
                        **{f"weights.{m}": float(ind.weights[k, j]) for j, m in enumerate(schema.METRIC_NAMES)},
                        "fitness": float(ind.fitness[k]),
                        "train_seed": int(ind.train_seed[k]),
                        "train_log": train[0] if train else None,
                        "eval_logs": logs.filter(pl.col("ga_role") == "eval")["game"].to_list(),
                    }
                )
        return rows_frame(rows, INDIVIDUAL_SCHEMA)


# ------------------------------------------------------------------------------------------- catalog
def load_catalog(root: Path | None) -> pl.DataFrame | None:
    """``ROOT/catalog.parquet`` if it is there and has the catalog's columns, else None."""
    if root is None:
        return None
    path = root / CATALOG_NAME
    if not path.is_file():
        return None
    try:
        frame = pl.read_parquet(path)
    except Exception:  # noqa: BLE001 - a damaged catalog is rebuilt, not an error
        return None
    if frame.schema != pl.Schema(CATALOG_SCHEMA):
        return None
    # paths are stored relative to the catalog's folder (``game``), so a moved folder keeps its catalog
    return frame.with_columns(path=pl.lit(str(root) + "/") + pl.col("game"))


def stale_files(files: Sequence[LogFile], previous: pl.DataFrame) -> list[LogFile]:
    """The files whose (game, size, mtime_ns) is not in `previous` (new or changed logs)."""
    known = set(previous.select(KEY_COLUMNS).iter_rows())
    return [f for f in files if (f.game, f.size, f.mtime_ns) not in known]


@dataclass(frozen=True)
class CatalogUpdate:
    """What updating a catalog did."""

    logs: int  # rows now
    read: int  # logs read (new or changed; .mcap files that are no log are tried each time, not counted)
    reused: int  # rows kept from the previous catalog
    dropped: int  # rows of logs no longer there (or changed)
    damaged: int
    skipped: int  # .mcap files that are no soccerlog log


def update_catalog(ds: Dataset, previous: pl.DataFrame | None) -> tuple[pl.DataFrame, CatalogUpdate]:
    """The catalog of `ds`: the rows of `previous` whose log is unchanged, the other logs opened (in parallel)."""
    previous = previous if previous is not None else pl.DataFrame(schema=CATALOG_SCHEMA)
    files = [f for f in ds.files if f.game not in ds.skipped]
    todo = stale_files(files, previous)
    keys = pl.DataFrame(
        [(f.game, f.size, f.mtime_ns) for f in files],
        schema=dict(zip(KEY_COLUMNS, (pl.String, pl.Int64, pl.Int64), strict=True)),
        orient="row",
    )
    kept = previous.join(keys, on=list(KEY_COLUMNS), how="semi")
    reads = ds._report(pmap(_guarded(_catalog_row), todo, ds.workers))
    fresh = rows_frame([r.value for r in reads], CATALOG_SCHEMA)
    order = {f.game: i for i, f in enumerate(ds.files)}
    frame = pl.concat([kept, fresh]).sort(pl.col("game").replace_strict(order, return_dtype=pl.Int64))
    report = CatalogUpdate(
        logs=frame.height,
        read=len(reads),
        reused=kept.height,
        dropped=previous.height - kept.height,
        damaged=int(frame["damaged"].fill_null(False).sum()),
        skipped=len(ds.skipped),
    )
    return frame, report


def open_dataset(
    source: str | os.PathLike[str] | Sequence[str | os.PathLike[str]],
    *,
    workers: int | None = None,
    use_catalog: bool = True,
) -> Dataset:
    """The dataset of a directory of logs (searched recursively), one log, or a list of logs. Nothing is read
    until a frame is asked for. DatasetError when there is no log."""
    root, files, ignored = find_logs(source)
    return Dataset(root, files, ignored, workers=workers, use_catalog=use_catalog)
