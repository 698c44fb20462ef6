"""Tables computed from a dataset's frames (the same numbers the commands print, from the logs alone)."""

from __future__ import annotations

import polars as pl

CROSS_SCHEMA = pl.Schema(
    {
        "team": pl.String,
        "opponent": pl.String,
        "games": pl.Int64,
        "goal_diff": pl.Int64,
        "goal_diff_mean": pl.Float64,
        "wins": pl.Int64,
        "draws": pl.Int64,
        "losses": pl.Int64,
        "points": pl.Int64,
    }
)


def cross_table(games: pl.DataFrame) -> pl.DataFrame:
    """The tournament cross table of a ``games`` frame: one row per (team, opponent) over both side
    assignments and all seeds: games, total and mean goal difference (team minus opponent), wins, draws,
    losses and points (3 a win, 1 a draw), sorted by team and opponent. Games that did not end are left out.

    >>> g = pl.DataFrame({"west": ["a", "b"], "east": ["b", "a"], "score_west": [2, 1], "score_east": [0, 1],
    ...                   "ended": [True, True]})
    >>> cross_table(g).select("team", "opponent", "games", "goal_diff", "wins", "draws").rows()
    [('a', 'b', 2, 2, 1, 1), ('b', 'a', 2, -2, 0, 1)]
    """
    done = games.filter(pl.col("ended").fill_null(False))
    sides = [
        done.select(team=pl.col("west"), opponent=pl.col("east"), own=pl.col("score_west"), other=pl.col("score_east")),
        done.select(team=pl.col("east"), opponent=pl.col("west"), own=pl.col("score_east"), other=pl.col("score_west")),
    ]
    both = pl.concat(sides)
    out = (
        both.group_by("team", "opponent")
        .agg(
            games=pl.len().cast(pl.Int64),
            goal_diff=(pl.col("own") - pl.col("other")).sum().cast(pl.Int64),
            wins=(pl.col("own") > pl.col("other")).sum().cast(pl.Int64),
            draws=(pl.col("own") == pl.col("other")).sum().cast(pl.Int64),
            losses=(pl.col("own") < pl.col("other")).sum().cast(pl.Int64),
        )
        .with_columns(goal_diff_mean=pl.col("goal_diff") / pl.col("games"), points=3 * pl.col("wins") + pl.col("draws"))
        .select(list(CROSS_SCHEMA))
        .sort("team", "opponent")
    )
    return out.cast(CROSS_SCHEMA)
