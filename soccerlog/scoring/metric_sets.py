"""Named metric sets: the paper's twelve (``paper12``, the default) and ``extended``, the twelve plus two
metrics of position only (the paper's future work: "form completely new metrics out of only the position
information"; docs/learning.md "Metrics past the twelve", docs/metrics.md).

A metric set names the columns of a values array and of a weight vector, in order; the extended set's
first twelve columns are the paper's twelve, so a twelve-column array is the extended array's left part.
A weight vector's length says its set (``Weights.metric_set``), and so does a log's format version
(``recorder.schema.FORMAT_VERSIONS``). The two extra metrics, per perspective T, from one tick's centres:

- ``ballProgress``: ``1 - |ball - T's opponent goal centre| / GOAL_TO_GOAL_M``, 1 with the ball at the
  opponent goal's centre, 0 at the distance of T's own goal centre (2.74 m); in [-0.038, 1] on the field.
  A potential: under ``shaping=potential`` its per-tick difference pays the ball's moves toward the
  opponent goal (a shot, a forward pass, a dribble) and charges its moves away.
- ``nearestOwnDistanceToBall``: metres from the ball's centre to the closest centre of T's five robots
  (the goalie included); in [0, 3.14] on the field.

Distances are ``sqrt(dx*dx + dy*dy)`` in IEEE double (a correctly rounded square root, the same bits on
every platform; no ``hypot``), the nearest as the square root of the smallest square.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from soccerlog.infra.errors import UserError, cut, did_you_mean
from soccerlog.scoring.metrics import EAST_GOAL_XY, METRIC_NAMES, WEST_GOAL_XY

#: The extended set's metrics past the twelve, in column order (columns 12 and 13).
EXTRA_METRIC_NAMES: tuple[str, ...] = ("ballProgress", "nearestOwnDistanceToBall")
N_EXTRA = len(EXTRA_METRIC_NAMES)
#: The distance between the goal centres, the normaliser of ballProgress.
GOAL_TO_GOAL_M: float = EAST_GOAL_XY[0] - WEST_GOAL_XY[0]


@dataclass(frozen=True)
class MetricSet:
    """A named, ordered set of metrics: the columns of its values arrays and weight vectors."""

    name: str
    names: tuple[str, ...]

    @property
    def n(self) -> int:
        return len(self.names)

    @property
    def is_paper(self) -> bool:
        return self.name == DEFAULT_METRIC_SET


DEFAULT_METRIC_SET = "paper12"
PAPER12 = MetricSet(DEFAULT_METRIC_SET, METRIC_NAMES)
EXTENDED = MetricSet("extended", METRIC_NAMES + EXTRA_METRIC_NAMES)
METRIC_SETS: dict[str, MetricSet] = {s.name: s for s in (PAPER12, EXTENDED)}
ALL_METRIC_NAMES: tuple[str, ...] = EXTENDED.names


def metric_set(name: str) -> MetricSet:
    """The metric set called ``name``; an unknown name is a one-line ``UserError`` listing the known ones."""
    found = METRIC_SETS.get(name)
    if found is None:
        known = ", ".join(METRIC_SETS)
        raise UserError(f"unknown metric set {cut(repr(name))}{did_you_mean(name, METRIC_SETS)} (known: {known})")
    return found


def metric_set_of_width(width: int) -> MetricSet:
    """The metric set of ``width`` columns (12: paper12, 14: extended); a ValueError for any other."""
    for s in METRIC_SETS.values():
        if s.n == width:
            return s
    widths = ", ".join(f"{s.n} ({s.name})" for s in METRIC_SETS.values())
    raise ValueError(f"no metric set has {width} metrics (known: {widths})")


def ball_progress(ball_xy: np.ndarray, goal_xy: tuple[float, float]) -> np.ndarray:
    """``(T,)`` ballProgress toward the goal centre ``goal_xy``: ``1 - sqrt(dx*dx + dy*dy) / GOAL_TO_GOAL_M``."""
    ball = np.asarray(ball_xy, dtype=np.float64)
    dx = ball[..., 0] - goal_xy[0]
    dy = ball[..., 1] - goal_xy[1]
    progress: np.ndarray[Any, np.dtype[np.float64]] = 1.0 - np.sqrt(dx * dx + dy * dy) / GOAL_TO_GOAL_M
    return progress


def nearest_distance_m(team_xy: np.ndarray, ball_xy: np.ndarray) -> np.ndarray:
    """``(T,)`` metres from the ball ``(T, 2)`` to the closest robot of ``team_xy (T, 5, 2)``."""
    team = np.asarray(team_xy, dtype=np.float64)
    ball = np.asarray(ball_xy, dtype=np.float64)
    dx = team[..., 0] - ball[..., None, 0]
    dy = team[..., 1] - ball[..., None, 1]
    nearest: np.ndarray[Any, np.dtype[np.float64]] = np.sqrt((dx * dx + dy * dy).min(axis=-1))
    return nearest


@dataclass(frozen=True, eq=False)
class ExtraMetrics:
    """The metrics past the twelve of T ticks, both perspectives: ``west``/``east`` float64 ``(T, 2)`` in
    ``EXTRA_METRIC_NAMES`` order."""

    west: np.ndarray
    east: np.ndarray

    def values(self, side: str) -> np.ndarray:
        """The ``(T, 2)`` values of ``side`` ("west" or "east")."""
        return {"west": self.west, "east": self.east}[side]


def compute_extra_metrics(west_xy: np.ndarray, east_xy: np.ndarray, ball_xy: np.ndarray) -> ExtraMetrics:
    """The metrics past the twelve of T ticks (any leading axes): teams ``(..., 5, 2)``, ball ``(..., 2)``.
    West attacks the east goal, east the west goal. A function of each tick alone (no history)."""
    w = np.asarray(west_xy, dtype=np.float64)
    e = np.asarray(east_xy, dtype=np.float64)
    ball = np.asarray(ball_xy, dtype=np.float64)
    if w.shape[-2:] != (5, 2) or e.shape != w.shape or ball.shape != w.shape[:-2] + (2,):
        raise ValueError(f"teams must be (T, 5, 2) and the ball (T, 2), got {w.shape}, {e.shape}, {ball.shape}")
    west = np.stack([ball_progress(ball, EAST_GOAL_XY), nearest_distance_m(w, ball)], axis=-1)
    east = np.stack([ball_progress(ball, WEST_GOAL_XY), nearest_distance_m(e, ball)], axis=-1)
    return ExtraMetrics(west=west, east=east)
