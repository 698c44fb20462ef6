"""The layout of the folders that commands write, and a tournament's games read back from its logs.

The one place that names their files: the writers (``soccerlog.evolve``, ``soccerlog.play.tournament``) and
the readers (``analysis``: ``soccerlog report``, ``soccerlog view``) import these names and never spell them.

A GA run folder (``soccerlog evolve``, ``soccerlog.evolve.run``)::

    settings.json           SETTINGS_JSON: what defines the run (it marks the folder as a run's own)
    g00/, g01/, ...         generation_dir(g): every individual's logs (``soccerlog.evolve.fitness``)
    run.mcap                RUN_LOG: each generation's individuals and fitness, the best weights so far
    best.json               BEST_JSON: the best weights so far, a weights file

A reproduction folder (``soccerlog reproduce``, ``soccerlog.evolve.reproduce``)::

    settings.json           SETTINGS_JSON, as a run folder's
    ga-0/, ga-1/, ...       ga_run_dir(r): one GA run folder per GA run
    policies/               POLICIES_DIR: the Table 1 policies' logs
    results.parquet         RESULTS_PARQUET: one row per evaluation game
    table1.md, table2.md    TABLE1_MD, TABLE2_MD

A tournament folder (``soccerlog tournament``, ``soccerlog.play.tournament``)::

    logs/W__E__SEED.mcap    LOGS_DIR, log_path(): every game's log, the tournament's record (the folder of
                            logs marks the folder as a tournament's own: TOURNAMENT_MARKER)
    games.parquet           GAMES_PARQUET: one row per finished game (``games_frame``), rebuilt from the logs
    table.md                TABLE_MD: the cross table, rebuilt from the logs

A tournament game is finished when its log is: named ``.mcap`` (not the ``.partial`` of a game under way or
killed) and ended by a ``game_end`` event of a complete game (a game cut short by Ctrl-C ends ``interrupted``).
``record_from_log`` reads one such log back as a ``GameRecord``; ``records_from_logs`` every one of a folder.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import recorder
from soccerlog.infra.errors import UserError

if TYPE_CHECKING:
    import polars as pl

# ------------------------------------------------------------------------------------- a GA run folder
SETTINGS_JSON = "settings.json"
RUN_LOG = "run.mcap"
BEST_JSON = "best.json"


def read_settings(folder: Path) -> dict[str, Any]:
    """The ``settings.json`` of a run or reproduction folder; unreadable or not a JSON object is a UserError."""
    path = Path(folder) / SETTINGS_JSON
    try:
        settings = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise UserError(f"{path} cannot be read ({exc.strerror or exc})") from None
    except ValueError:
        settings = None
    if not isinstance(settings, dict):
        raise UserError(f"{path} is damaged; it cannot say which run this is")
    return settings


def generation_dir(generation: int) -> str:
    """The name of a generation's folder in a run folder.

    >>> generation_dir(3)
    'g03'
    """
    return f"g{generation:02d}"


# -------------------------------------------------------------------------------- a reproduction folder
GA_RUN_PREFIX = "ga-"
POLICIES_DIR = "policies"
RESULTS_PARQUET = "results.parquet"
TABLE1_MD = "table1.md"
TABLE2_MD = "table2.md"


def ga_run_dir(run: int) -> str:
    """The name of GA run `run`'s folder in a reproduction folder (also the name of its weight set).

    >>> ga_run_dir(1)
    'ga-1'
    """
    return f"{GA_RUN_PREFIX}{run}"


# --------------------------------------------------------------------------------- a tournament folder
LOGS_DIR = "logs"
GAMES_PARQUET = "games.parquet"
TABLE_MD = "table.md"
#: What marks a folder as a tournament's own (``outputs.check_output_dir(marker=...)``, ``soccerlog report``).
TOURNAMENT_MARKER = LOGS_DIR


@dataclass(frozen=True)
class Fixture:
    """One game of a tournament's schedule; `key` names its log."""

    west: str
    east: str
    seed: int

    @property
    def key(self) -> str:
        return f"{self.west}__{self.east}__{self.seed}"


def log_path(out_dir: Path, fixture: Fixture) -> Path:
    """Where the log of a game of the schedule goes: DIR/logs/<west>__<east>__<seed>.mcap."""
    return out_dir / LOGS_DIR / f"{fixture.key}.mcap"


@dataclass(frozen=True)
class GameRecord:
    """The result of one finished tournament game, as read from its log and as a row of games.parquet."""

    west: str
    east: str
    seed: int
    seconds: float
    goals_west: int
    goals_east: int
    ticks: int

    @property
    def fixture(self) -> Fixture:
        return Fixture(self.west, self.east, self.seed)


def games_schema() -> dict[str, type[pl.DataType]]:
    """The columns of games.parquet (a function: the folder names above are read without loading polars)."""
    import polars as pl

    return {
        "west": pl.Utf8,
        "east": pl.Utf8,
        "seed": pl.Int64,
        "seconds": pl.Float64,
        "goals_west": pl.Int64,
        "goals_east": pl.Int64,
        "ticks": pl.Int64,
    }


def games_frame(records: Iterable[GameRecord]) -> pl.DataFrame:
    """The games table (games.parquet): one row per record, ``games_schema()``."""
    import polars as pl

    return pl.DataFrame([asdict(r) for r in records], schema=games_schema())


def record_from_log(path: str | os.PathLike[str]) -> GameRecord | None:
    """The record of a finished tournament game log (teams, seed and length from its config, the score and
    ticks of its ``game_end`` event), or None for a log whose game did not finish (no ``game_end``, or one
    that says ``interrupted``). A file that is no log is a ``recorder.LogError``; a log without a game's
    config a KeyError."""
    log = recorder.open_quietly(path)
    game = log.config.get("game") or {}
    end = next((e for e in reversed(log.events) if e.kind == "game_end"), None)
    if end is None or end.detail.get("reason", "complete") != "complete":
        return None
    return GameRecord(
        str(game["west"]),
        str(game["east"]),
        int(game["seed"]),
        float(game["seconds"]),
        int(end.detail["west"]),
        int(end.detail["east"]),
        int(end.detail["ticks"]),
    )


def records_from_logs(out_dir: Path) -> list[GameRecord]:
    """The records of every finished game log in DIR/logs/, sorted by (seed, west, east): a tournament's
    games, from which its games.parquet and table.md are built. A file that is no log is a UserError."""
    records = []
    for path in sorted((out_dir / LOGS_DIR).glob("*.mcap")):
        try:
            record = record_from_log(path)
        except (recorder.LogError, KeyError, TypeError, ValueError) as exc:
            raise UserError(f"{path} is not a tournament game log ({exc}); delete it to replay that game") from None
        if record is not None:
            records.append(record)
    return sorted(records, key=lambda r: (r.seed, r.west, r.east))
