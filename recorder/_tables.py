"""The per-tick table of a log (recorder/FORMAT.md, "The per-tick table") and its learners' decisions, as
polars frames: ``Log.steps_frame`` and ``Log.decisions_frame``. Imported by those two methods only, so that
opening a log and reading its arrays does not load polars."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import polars as pl

from recorder import schema
from recorder.arrays import StateArrays
from recorder.errors import MissingChannelWarning

if TYPE_CHECKING:
    from recorder.reader import Log

__all__ = ["decisions_frame", "steps_frame"]


def steps_frame(log: Log, t_range_ns: tuple[int, int] | None, columns: Sequence[str] | None) -> pl.DataFrame:
    """The per-tick table of recorder/FORMAT.md ("The per-tick table"), one row per state tick.

    Metric and reward columns of channels the log lacks are absent (a MissingChannelWarning says
    which); ticks a channel lacks (damage) are null. With ``columns``, only those columns are returned,
    in that order, and only the channels they come from are read (the state channel always: it gives the
    rows); a name that is no column of the table is a KeyError."""
    wanted = None if columns is None else list(columns)
    if wanted is not None:
        unknown = [c for c in wanted if c not in schema.STEP_COLUMNS and c not in schema.EXTRA_STEP_COLUMNS]
        if unknown:
            raise KeyError(f"no such per-tick column: {', '.join(unknown)}")
    s = log.states(t_range_ns)
    cols: dict[str, Any] = {
        "tick": s.tick,
        "t": schema.sim_time_s(s.tick, log.tick_ns),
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
    goals = _goal_ticks(log, s)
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
        elif log.has(topic):
            m = log.metrics(side, t_range_ns)
            names = schema.METRIC_SETS[log.metric_set]  # the twelve, or the extended set's fourteen
            mf = {"tick": m.tick} | {f"{side}.{n}": m.values[:, i] for i, n in enumerate(names)}
            metric_frames.append(pl.DataFrame(mf))
            states = np.array(schema.POSSESSION_STATES, dtype=object)[m.possession.astype(np.int64)]
            state_frames.append(
                pl.DataFrame(
                    {"tick": m.tick, f"{side}.ballPossessionState": pl.Series(states.tolist(), dtype=pl.String)}
                )
            )
        else:
            warnings.warn(
                f"{log.path.name}: no {topic} channel; its columns are absent", MissingChannelWarning, stacklevel=3
            )
        topic = schema.reward_topic(side)
        if not need_reward:
            pass
        elif log.has(topic):
            rw = log.rewards(side, t_range_ns)
            reward_frames.append(pl.DataFrame({"tick": rw.tick, f"{side}.reward": rw.total}))
        else:
            warnings.warn(
                f"{log.path.name}: no {topic} channel; its column is absent", MissingChannelWarning, stacklevel=3
            )
    for extra in metric_frames + state_frames + reward_frames:
        extra = extra.unique(subset="tick", keep="first", maintain_order=True)
        frame = frame.join(extra, on="tick", how="left", maintain_order="left")
    if wanted is not None:
        frame = frame.select([c for c in wanted if c in frame.columns])
    return frame


def decisions_frame(log: Log, t_range_ns: tuple[int, int] | None) -> pl.DataFrame:
    """The learners' decisions as a table, one row each: tick, t, robot, team, player, state, action,
    action_name (from the config's ``learner.<side>.action_names``, null without), reward, epsilon, x, y."""
    d = log.decisions(t_range_ns)
    names: dict[str, list[str]] = {}
    for side, entry in (log.config.get("learner") or {}).items():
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
            "t": schema.sim_time_s(d.tick, log.tick_ns),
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


def _goal_ticks(log: Log, s: StateArrays) -> dict[int, str]:
    goals: dict[int, str] = {}
    for e in log.events:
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
            log._warn(f"{log.path.name}: goal event at tick {e.tick} does not say which team scored")
            continue
        goals[e.tick] = str(team)
    return goals
