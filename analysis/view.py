"""A soccerlog log as a Rerun recording laid out for soccer: the field, the players, the metrics, the rewards.

:func:`send_game` logs a whole game into a ``rerun.RecordingStream`` in bulk (``rr.send_columns``: one
call per entity for the whole game, never one call per tick); :func:`game_blueprint` is the layout (the
field large on the left, the plots on the right); :func:`save_rrd` writes both to an ``.rrd`` file.

Everything is on two timelines: ``tick`` (sequence, the tick record index k) and ``sim_time`` (duration,
``(k + 1) * tick_s``, the log's simulated time). Entities (positions in metres, field frame, +y up):

- ``field/walls``, ``field/lines`` (centre line and circle), ``field/defence_zones``, ``field/goals/{side}``,
  ``field/vicinity/{side}_goal``: static, drawn once.
- ``field/robots/{side}``: one row per tick of 5 discs (the robot radius) in team colour, labelled with the
  player number, and for a learner its current action by name (the names come from the log's config,
  ``a<n>`` without them) and its discrete state (``s<n>``), and ``kick`` when kicking;
  ``field/headings/{side}``: the robots' headings as short arrows.
- ``field/ball`` (one point per tick), ``field/vicinity/ball`` (the ball vicinity circle around it),
  ``field/hull/{side}`` (each team's convex hull as a closed line strip per tick), ``field/score``.
- ``events``: goals, kick-offs, resets, the game end (and the reader's warnings for a damaged log) as a
  text log.
- ``score/{side}``; ``rewards/{side}/{immediate,delayed,total}``; ``metrics/{group}/{metric}/{side}`` for
  the twelve metrics of both teams, in four groups (:data:`METRIC_GROUPS`).

Positions are stored as logged (Rerun keeps them as float32); Rerun's 2D views draw +y down and have no
y-up setting, so a static ``Transform3D`` on ``field`` mirrors y for display only.

This module reads logs through ``recorder`` and knows nothing of the simulator: the field geometry comes
from the log's config (``config["sim"]``), with the SoccerBots defaults for keys a log does not have.
"""

from __future__ import annotations

import math
import os
import sys
import uuid
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pyarrow as pa
import rerun as rr
import rerun.blueprint as rrb
import rerun.blueprint.encodings as rrbe

import recorder
from recorder.arrays import ActionArrays, Event, MetricArrays, RewardArrays, StateArrays
from soccerlog.infra.errors import UserError
from soccerlog.logs.kinds import require_game
from soccerlog.scoring.metrics import DEFAULT_PARAMS, EAST_GOAL_XY, METRIC_NAMES, WEST_GOAL_XY, MetricParams
from soccerlog.sim.config import SimConfig

__all__ = [
    "APPLICATION_ID",
    "METRIC_GROUPS",
    "REWARD_PARTS",
    "TIMELINE_TICK",
    "TIMELINE_TIME",
    "FieldGeometry",
    "GameData",
    "game_blueprint",
    "has_display",
    "hull_strips",
    "metric_path",
    "open_log",
    "save_rrd",
    "send_game",
    "serve_web",
    "spawn_viewer",
    "viewer_executable",
]

APPLICATION_ID = "soccerlog"
TIMELINE_TICK = "tick"
TIMELINE_TIME = "sim_time"
SIDES: tuple[str, str] = ("west", "east")
N_PLAYERS = 5

COLOURS: dict[str, tuple[int, int, int]] = {"west": (66, 133, 244), "east": (234, 67, 53)}
BALL_COLOUR = (255, 160, 0)
LINE_COLOUR = (235, 235, 235)
ZONE_COLOUR = (200, 200, 200)
VICINITY_COLOUR = (255, 220, 120)
FIELD_BACKGROUND = (34, 96, 52)

#: The twelve metrics in four groups: (group id, title, metric names). Entity ``metrics/<group>/<metric>/<side>``.
METRIC_GROUPS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("occupancy", "Vicinity occupancy", METRIC_NAMES[0:3]),
    ("separation", "Pairwise separation", METRIC_NAMES[3:9]),
    ("hull", "Convex hull area", METRIC_NAMES[9:11]),
    ("possession", "Ball possession", METRIC_NAMES[11:12]),
)
# Fixed y ranges of the groups' plots (the metrics' ranges, a little margin); None: fit the data.
_GROUP_RANGE: dict[str, tuple[float, float] | None] = {
    "occupancy": (-1.1, 1.1),
    "separation": (-0.05, 1.05),
    "hull": None,
    "possession": (-1.1, 1.1),
}
_GROUP_OF = {name: group for group, _, names in METRIC_GROUPS for name in names}
REWARD_PARTS: tuple[str, ...] = ("immediate", "delayed", "total")

# Draw order in the field view (higher on top).
_ORDER = {
    "zones": 1.0,
    "lines": 2.0,
    "vicinity": 3.0,
    "hull": 4.0,
    "goals": 5.0,
    "robots": 10.0,
    "headings": 11.0,
    "ball": 12.0,
    "score": 13.0,
}


def metric_path(name: str, side: str) -> str:
    """Entity path of one metric series: ``metrics/<group>/<name>/<side>``."""
    return f"metrics/{_GROUP_OF[name]}/{name}/{side}"


# ---------------------------------------------------------------------------------------------------
# Input: a log's arrays
# ---------------------------------------------------------------------------------------------------


_SIM = SimConfig()  # the simulator's defaults: the SoccerBots values


@dataclass(frozen=True)
class FieldGeometry:
    """What the field view draws, in metres. Defaults are the simulator's (``SimConfig``, the shared spec)."""

    half_length_m: float = _SIM.half_length_m
    half_width_m: float = _SIM.half_width_m
    goal_half_width_m: float = _SIM.goal_half_width_m
    goal_depth_m: float = 0.06  # drawn only: the goal box behind the goal line (not in the simulator)
    corner_disc_centre_m: tuple[float, float] = _SIM.corner_disc_centre_m
    corner_disc_radius_m: float = _SIM.corner_disc_radius_m
    defence_zone_depth_m: float = _SIM.defence_zone_depth_m
    defence_zone_width_m: float = _SIM.defence_zone_width_m
    centre_circle_radius_m: float = _SIM.centre_circle_radius_m
    robot_radius_m: float = _SIM.robot_radius_m
    ball_radius_m: float = _SIM.ball_radius_m

    @classmethod
    def from_config(cls, sim: Mapping[str, Any] | None) -> FieldGeometry:
        """The geometry of a log's ``config["sim"]``; keys it lacks keep their defaults."""
        sim = sim or {}
        kwargs: dict[str, Any] = {}
        for name in cls.__dataclass_fields__:
            if name in sim:
                value = sim[name]
                kwargs[name] = (float(value[0]), float(value[1])) if name == "corner_disc_centre_m" else float(value)
        return cls(**kwargs)


@dataclass(frozen=True)
class GameData:
    """Everything a view shows, as arrays: what :func:`GameData.from_log` reads from a log."""

    config: Mapping[str, Any]
    states: StateArrays
    actions: ActionArrays
    metrics: Mapping[str, MetricArrays]
    rewards: Mapping[str, RewardArrays]
    events: Sequence[Event]
    warnings: Sequence[str] = ()
    tick_ns: int = 0  # length of a tick in ns; 0: from config["game"]["tick_s"] (default 0.05 s)

    def __post_init__(self) -> None:
        if not self.tick_ns:
            object.__setattr__(self, "tick_ns", round(float(self.game.get("tick_s", _SIM.tick_s)) * 1e9))

    @classmethod
    def from_log(cls, log: Any) -> GameData:
        """Read every channel of a ``recorder.open`` log (its warnings, if any, are kept to be shown)."""
        return cls(
            config=dict(log.config),
            states=log.states(),
            actions=log.actions(),
            metrics={side: log.metrics(side) for side in SIDES},
            rewards={side: log.rewards(side) for side in SIDES},
            events=list(log.events),
            warnings=tuple(str(w) for w in getattr(log, "warnings", ()) or ()),
            tick_ns=int(getattr(log, "tick_ns", 0) or 0),
        )

    @property
    def game(self) -> Mapping[str, Any]:
        return self.config.get("game", {}) or {}

    @property
    def geometry(self) -> FieldGeometry:
        return FieldGeometry.from_config(self.config.get("sim"))

    @property
    def params(self) -> MetricParams:
        raw = self.config.get("metric_params")
        return MetricParams.from_dict(raw) if raw else DEFAULT_PARAMS

    def before(self, tick: int) -> GameData:
        """The game up to (not including) ``tick``: every channel and event cut there."""

        def cut(batch: Any) -> Any:
            return batch.select(batch.tick < tick)

        return GameData(
            config=self.config,
            states=cut(self.states),
            actions=cut(self.actions),
            metrics={s: cut(m) for s, m in self.metrics.items()},
            rewards={s: cut(r) for s, r in self.rewards.items()},
            events=[e for e in self.events if e.tick < tick],
            warnings=self.warnings,
            tick_ns=self.tick_ns,
        )

    @property
    def action_names(self) -> tuple[str, ...]:
        """The learners' action names, from the log's config (empty when it names none)."""
        learner = self.config.get("learner") or {}
        for entry in learner.values() if isinstance(learner, dict) else ():
            if isinstance(entry, dict) and isinstance(entry.get("action_names"), list):
                return tuple(str(n) for n in entry["action_names"])
        return ()

    def team(self, side: str) -> str:
        return str(self.game.get(side, side))

    @property
    def title(self) -> str:
        seed = self.game.get("seed")
        return f"{self.team('west')} v {self.team('east')}" + (f" (seed {seed})" if seed is not None else "")


def open_log(path: str | os.PathLike[str], *, verify: bool = False) -> GameData:
    """Read a soccerlog MCAP log for viewing. A log that cannot be read at all is a ``UserError``; a damaged
    one gives what the reader recovered, with the reader's own warning (it is not suppressed here). With
    ``verify`` every chunk is checked first (``Log.verify``)."""
    try:
        with recorder.open(path) as log:
            require_game(log, "show")  # a GA run's run.mcap or a policy log would show as an empty game
            if verify:
                log.verify()
            return GameData.from_log(log)
    except recorder.LogError as exc:
        raise UserError(str(exc)) from None


# ---------------------------------------------------------------------------------------------------
# Geometry helpers
# ---------------------------------------------------------------------------------------------------


def _arc(centre: tuple[float, float], radius: float, a0: float, a1: float, n: int) -> np.ndarray:
    a = np.linspace(a0, a1, n)
    return np.column_stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)])


def _corner(g: FieldGeometry, sx: float, sy: float, end_wall_first: bool) -> np.ndarray:
    """The corner (sx, sy) of the walls, cut by its corner disc where the disc reaches into the field."""
    hl, hw = g.half_length_m, g.half_width_m
    cx, cy = sx * g.corner_disc_centre_m[0], sy * g.corner_disc_centre_m[1]
    r = g.corner_disc_radius_m
    dx, dy = abs(cx) - hl, abs(cy) - hw  # disc centre beyond the walls
    if math.hypot(dx, dy) >= r or dx >= r or dy >= r:
        return np.array([[sx * hl, sy * hw]])
    on_side = (cx - sx * math.sqrt(r * r - dy * dy), sy * hw)  # where the disc meets the side wall
    on_end = (sx * hl, cy - sy * math.sqrt(r * r - dx * dx))  # ... and the end wall
    p0, p1 = (on_end, on_side) if end_wall_first else (on_side, on_end)
    a0 = math.atan2(p0[1] - cy, p0[0] - cx)
    a1 = math.atan2(p1[1] - cy, p1[0] - cx)
    a1 = a0 + (a1 - a0 + math.pi) % (2 * math.pi) - math.pi  # the short way round
    return _arc((cx, cy), r, a0, a1, 12)


def wall_strips(g: FieldGeometry) -> list[np.ndarray]:
    """The walls as two line strips (north and south of the goal mouths), corners cut by the discs."""
    hl, gw = g.half_length_m, g.goal_half_width_m
    north = np.vstack([[[hl, gw]], _corner(g, 1, 1, True), _corner(g, -1, 1, False), [[-hl, gw]]])
    south = np.vstack([[[-hl, -gw]], _corner(g, -1, -1, True), _corner(g, 1, -1, False), [[hl, -gw]]])
    return [north, south]


def line_strips(g: FieldGeometry) -> list[np.ndarray]:
    """Centre line and centre circle."""
    hw = g.half_width_m
    return [np.array([[0.0, -hw], [0.0, hw]]), _arc((0.0, 0.0), g.centre_circle_radius_m, 0.0, 2 * math.pi, 65)]


def defence_zone_strips(g: FieldGeometry) -> list[np.ndarray]:
    """The two defence zones in front of the goals (open rectangles on the end walls)."""
    hl, d, w = g.half_length_m, g.defence_zone_depth_m, g.defence_zone_width_m / 2
    return [np.array([[s * hl, w], [s * (hl - d), w], [s * (hl - d), -w], [s * hl, -w]]) for s in (-1.0, 1.0)]


def goal_strip(g: FieldGeometry, side: str) -> np.ndarray:
    """The goal of ``side`` (the one it defends: west at x < 0): a box behind the goal line."""
    s = -1.0 if side == "west" else 1.0
    hl, gw, d = g.half_length_m, g.goal_half_width_m, g.goal_depth_m
    return np.array([[s * hl, gw], [s * (hl + d), gw], [s * (hl + d), -gw], [s * hl, -gw], [s * hl, gw]])


def goal_vicinity_strip(g: FieldGeometry, centre: tuple[float, float], radius: float) -> np.ndarray:
    """The part of a goal's vicinity circle inside the field."""
    c = _arc(centre, radius, 0.0, 2 * math.pi, 129)
    inside = np.abs(c[:, 0]) <= g.half_length_m + 1e-9
    if inside.all():
        return c
    # The circle crosses an end wall: roll so that the inside arc is contiguous, then keep it.
    start = int(np.argmin(inside))  # first outside point
    c, inside = np.roll(c, -start, axis=0), np.roll(inside, -start)
    return c[inside]


def hull_strips(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Convex hulls of ``points (M, n, 2)`` as closed line strips, vectorised over M.

    Returns ``(vertices (V, 2), lengths (M,))``: strip m is ``vertices[offset_m : offset_m + lengths[m]]``,
    the hull's corners counter-clockwise with the first repeated at the end (so ``h + 1`` points for ``h``
    corners; a segment for collinear points, nothing where all points coincide). Collinear points on an
    edge and repeated points are not corners.

    Edge i -> j (distinct points) is a hull edge iff every point k lies strictly left of it or on the
    closed segment i-j; every corner has one such edge, and the hull is the walk along them.
    """
    p = np.asarray(points, dtype=np.float64)
    m, n = p.shape[0], p.shape[1]
    if m == 0:
        return np.zeros((0, 2)), np.zeros(0, dtype=np.int64)
    x, y = p[..., 0], p[..., 1]
    # A point equal to an earlier one is not a candidate corner.
    same = (x[:, :, None] == x[:, None, :]) & (y[:, :, None] == y[:, None, :])  # (M, i, k)
    dup = (np.tril(same.transpose(0, 2, 1).astype(np.int8), k=-1).sum(axis=2) > 0) if n > 1 else np.zeros((m, n), bool)
    ex = x[:, None, :] - x[:, :, None]  # (M, i, j): p_j - p_i
    ey = y[:, None, :] - y[:, :, None]
    kx = x[:, None, :] - x[:, :, None]  # (M, i, k): p_k - p_i (the same differences)
    ky = y[:, None, :] - y[:, :, None]
    cross = ex[:, :, :, None] * ky[:, :, None, :] - ey[:, :, :, None] * kx[:, :, None, :]  # (M, i, j, k)
    dot = ex[:, :, :, None] * kx[:, :, None, :] + ey[:, :, :, None] * ky[:, :, None, :]
    len2 = (ex * ex + ey * ey)[:, :, :, None]
    ok = (cross > 0) | ((cross == 0) & (dot >= 0) & (dot <= len2))
    edge = ok.all(axis=3) & (len2[..., 0] > 0) & ~dup[:, :, None] & ~dup[:, None, :]  # (M, i, j)
    has = edge.any(axis=2)
    nxt = np.where(has, np.argmax(edge, axis=2), -1)  # (M, i): the corner after i
    rows = np.arange(m)
    start = np.where(has.any(axis=1), np.argmax(has, axis=1), -1)
    walk = np.full((m, n + 1), -1, dtype=np.int64)
    walk[:, 0] = start
    length = np.where(start >= 0, 1, 0)
    done = start < 0
    cur = start.copy()
    for step in range(1, n + 1):
        cur = np.where(done, cur, nxt[rows, np.maximum(cur, 0)])
        bad = ~done & (cur < 0)  # no edge out of a corner (numerically degenerate): stop here
        done |= bad
        walk[:, step] = np.where(done, -1, cur)
        length += ~done
        done |= cur == start
    # Close strips that did not get back to their start (degenerate rows), keeping one point strips empty.
    closed = walk[rows, np.maximum(length - 1, 0)] == start
    fix = (length >= 2) & ~closed & (length <= n)
    walk[rows[fix], length[fix]] = start[fix]
    length = length + fix
    length = np.where(length >= 2, length, 0)
    keep = np.arange(n + 1)[None, :] < length[:, None]
    idx = walk[keep]
    owner = np.repeat(rows, length)
    return p[owner, idx], length.astype(np.int64)


# ---------------------------------------------------------------------------------------------------
# Logging
# ---------------------------------------------------------------------------------------------------


def _times(tick: np.ndarray, tick_ns: int) -> list[rr.TimeColumn]:
    tick = np.asarray(tick, dtype=np.int64)
    return [
        rr.TimeColumn(TIMELINE_TICK, sequence=tick),
        rr.TimeColumn(TIMELINE_TIME, duration=((tick + 1) * tick_ns).astype("timedelta64[ns]")),
    ]


def _utf8(strings: Sequence[str], index: np.ndarray) -> pa.Array:
    """``strings[index]`` as an Arrow utf8 array, without a Python loop over ``index``."""
    return pa.array(list(strings), type=pa.utf8()).take(pa.array(np.asarray(index, dtype=np.int64)))


def _strips_array(vertices: np.ndarray, lengths: np.ndarray) -> pa.Array:
    """One line strip per row, as the Arrow list array of ``rr.components.LineStrip2D``."""
    list_type = rr.components.LineStrip2DBatch._ARROW_DATATYPE
    values = pa.array(np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1))
    inner = pa.FixedSizeListArray.from_arrays(values, type=list_type.value_type)
    offsets = pa.array(np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32))
    return pa.ListArray.from_arrays(offsets, inner, type=list_type)


def _robot_labels(states: StateArrays, actions: ActionArrays, action_names: Sequence[str] = ()) -> pa.Array:
    """Per tick and robot (row-major (N, 10)): ``"<player>"``, plus a learner's action (its name, or
    ``a<action>``) and state (``s<state>``), and ``" kick"`` when kicking. Ticks without an actions record
    show the player number only."""
    n = len(states)
    action = np.full((n, 10), -1, dtype=np.int64)
    state = np.full((n, 10), -1, dtype=np.int64)
    kick = np.zeros((n, 10), dtype=bool)
    if len(actions):
        pos = np.searchsorted(actions.tick, states.tick)
        pos_c = np.minimum(pos, len(actions) - 1)
        found = (pos < len(actions)) & (actions.tick[pos_c] == states.tick)
        action[found] = actions.action[pos_c[found]]
        state[found] = actions.state[pos_c[found]]
        kick[found] = actions.kick[pos_c[found]]
    player = np.tile(np.arange(N_PLAYERS), 2)[None, :].repeat(n, axis=0)
    rows = np.stack([action, state, kick.astype(np.int64), player], axis=-1).reshape(-1, 4)
    uniq, inverse = np.unique(rows, axis=0, return_inverse=True)  # one text per (action, state, kick, player)
    texts = []
    for a, st, kk, pl in uniq.tolist():
        name = (action_names[a] if a < len(action_names) else f"a{a}") if a >= 0 else ""
        texts.append(" ".join(filter(None, (f"{pl}", name, f"s{st}" if st >= 0 else "", "kick" if kk else ""))))
    return _utf8(texts, inverse.reshape(-1))


def _event_text(event: Event, score: tuple[int, int] | None, data: GameData) -> tuple[str, str]:
    """Text and level of an event in the events view."""
    d = dict(event.detail)
    if event.kind == "goal":
        side = str(d.pop("team", None) or d.pop("side", "?"))
        d.pop("side", None)
        w, e = d.pop("west", None), d.pop("east", None)
        if score is None and w is not None and e is not None:
            score = (int(w), int(e))
        text = f"GOAL {data.team(side)} ({side})" if side in SIDES else f"GOAL {side}"
        if score is not None:
            text += f", {data.team('west')} {score[0]}-{score[1]} {data.team('east')}"
        level = "INFO"
    elif event.kind in ("shot_clock_reset", "stuck_reset"):
        text, level = event.kind.replace("_", " "), "WARN"
    elif event.kind == "game_end":
        text, level = "game end", "INFO"
    else:
        text, level = event.kind.replace("_", " "), "DEBUG"
    if d:
        text += ": " + ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in d.items())
    return text, level


def send_game(data: GameData, rec: rr.RecordingStream) -> None:
    """Log a whole game into ``rec``: static field, then one ``send_columns`` per entity for all ticks."""
    g = data.geometry
    params = data.params
    tick_ns = data.tick_ns

    def static(path: str, archetype: Any) -> None:
        rec.log(path, archetype, static=True)

    def columns(path: str, tick: np.ndarray, cols: Iterable[Any]) -> None:
        rec.send_columns(path, indexes=_times(tick, tick_ns), columns=cols)

    # -- the field, once --------------------------------------------------------------------------------
    # Rerun's 2D views put +y down (image convention) and have no y-up option; the field frame is +y up,
    # so ``field`` mirrors its children on screen. Their data stay in field coordinates.
    static("field", rr.Transform3D(scale=[1.0, -1.0, 1.0]))
    thin = 0.006
    static("field/walls", rr.LineStrips2D(wall_strips(g), colors=LINE_COLOUR, radii=0.008, draw_order=_ORDER["lines"]))
    static("field/lines", rr.LineStrips2D(line_strips(g), colors=LINE_COLOUR, radii=thin, draw_order=_ORDER["lines"]))
    static(
        "field/defence_zones",
        rr.LineStrips2D(defence_zone_strips(g), colors=ZONE_COLOUR, radii=0.004, draw_order=_ORDER["zones"]),
    )
    for side in SIDES:
        static(
            f"field/goals/{side}",
            rr.LineStrips2D(
                [goal_strip(g, side)],
                colors=COLOURS[side],
                radii=0.01,
                draw_order=_ORDER["goals"],
                labels=f"{data.team(side)} goal",
                show_labels=False,
            ),
        )
    goal_centres = {"west": WEST_GOAL_XY, "east": EAST_GOAL_XY}
    for side in SIDES:
        static(
            f"field/vicinity/{side}_goal",
            rr.LineStrips2D(
                [goal_vicinity_strip(g, goal_centres[side], params.goal_vicinity_radius_m)],
                colors=VICINITY_COLOUR + (140,),
                radii=0.003,
                draw_order=_ORDER["vicinity"],
            ),
        )

    # -- states ----------------------------------------------------------------------------------------
    st = data.states
    n = len(st)
    if n:
        labels = _robot_labels(st, data.actions, data.action_names)
        heading = st.robot_heading_rad
        arrows = np.stack([np.cos(heading), np.sin(heading)], axis=-1) * g.robot_radius_m
        for s, side in enumerate(SIDES):
            sl = slice(s * N_PLAYERS, (s + 1) * N_PLAYERS)
            lengths = np.full(n, N_PLAYERS)
            static(
                f"field/robots/{side}",
                rr.Points2D.from_fields(
                    radii=g.robot_radius_m, colors=COLOURS[side], show_labels=True, draw_order=_ORDER["robots"]
                ),
            )
            pos = st.robot_xy[:, sl].reshape(-1, 2)
            lab = _take_rows(labels, n, 10, sl)
            columns(f"field/robots/{side}", st.tick, rr.Points2D.columns(positions=pos, labels=lab).partition(lengths))
            static(
                f"field/headings/{side}",
                rr.Arrows2D.from_fields(colors=(255, 255, 255), radii=0.006, draw_order=_ORDER["headings"]),
            )
            columns(
                f"field/headings/{side}",
                st.tick,
                rr.Arrows2D.columns(origins=pos, vectors=arrows[:, sl].reshape(-1, 2)).partition(lengths),
            )
            verts, hull_len = hull_strips(st.robot_xy[:, sl])
            static(
                f"field/hull/{side}",
                rr.LineStrips2D.from_fields(colors=COLOURS[side] + (200,), radii=0.005, draw_order=_ORDER["hull"]),
            )
            columns(
                f"field/hull/{side}",
                st.tick,
                [rr.ComponentColumn(rr.LineStrips2D.descriptor_strips(), _Arrow(_strips_array(verts, hull_len)))],
            )
        static(
            "field/ball", rr.Points2D.from_fields(radii=g.ball_radius_m, colors=BALL_COLOUR, draw_order=_ORDER["ball"])
        )
        columns("field/ball", st.tick, rr.Points2D.columns(positions=st.ball_xy))
        r = params.ball_vicinity_radius_m
        static(
            "field/vicinity/ball",
            rr.Ellipses2D.from_fields(
                half_sizes=[r, r], colors=VICINITY_COLOUR, line_radii=0.003, draw_order=_ORDER["vicinity"]
            ),
        )
        columns("field/vicinity/ball", st.tick, rr.Ellipses2D.columns(centers=st.ball_xy))
        for s, side in enumerate(SIDES):
            static(
                f"score/{side}",
                rr.SeriesLines(
                    colors=COLOURS[side], names=f"{data.team(side)} ({side})", interpolation_mode="StepAfter"
                ),
            )
            columns(f"score/{side}", st.tick, rr.Scalars.columns(scalars=st.score[:, s].astype(np.float64)))
        # The score on the field: one row where it changes.
        change = np.ones(n, dtype=bool)
        change[1:] = (st.score[1:] != st.score[:-1]).any(axis=1)
        ch = np.flatnonzero(change)
        texts = [f"{data.team('west')} {w} - {e} {data.team('east')}" for w, e in st.score[ch].tolist()]
        static(
            "field/score",
            rr.Points2D.from_fields(
                positions=[[0.0, g.half_width_m + 0.08]],
                radii=0.002,
                colors=(255, 255, 255),
                show_labels=True,
                draw_order=_ORDER["score"],
            ),
        )
        columns("field/score", st.tick[ch], rr.Points2D.columns(labels=texts))

    # -- metrics and rewards ---------------------------------------------------------------------------
    for side in SIDES:
        m = data.metrics.get(side)
        if m is not None and len(m):
            for i, name in enumerate(METRIC_NAMES):
                path = metric_path(name, side)
                static(path, rr.SeriesLines(colors=COLOURS[side], names=f"{data.team(side)} ({side})"))
                columns(path, m.tick, rr.Scalars.columns(scalars=m.values[:, i]))
        rw = data.rewards.get(side)
        if rw is not None and len(rw):
            for part in REWARD_PARTS:
                static(
                    f"rewards/{side}/{part}",
                    rr.SeriesLines(
                        colors=_reward_colour(side, part),
                        names=f"{side} {part}",
                        widths=2.0 if part == "total" else 1.0,
                    ),
                )
                columns(f"rewards/{side}/{part}", rw.tick, rr.Scalars.columns(scalars=getattr(rw, part)))

    # -- events ----------------------------------------------------------------------------------------
    ev_ticks: list[int] = []
    ev_text: list[str] = []
    ev_level: list[str] = []
    for event in sorted(data.events, key=lambda e: e.tick):
        score = None
        if n:
            k = int(np.searchsorted(st.tick, event.tick))
            if k < n and st.tick[k] == event.tick:
                score = (int(st.score[k, 0]), int(st.score[k, 1]))
        text, level = _event_text(event, score, data)
        ev_ticks.append(event.tick)
        ev_text.append(text)
        ev_level.append(level)
    last = int(st.tick[-1]) if n else 0
    for w in data.warnings:
        ev_ticks.append(last)
        ev_text.append(f"damaged log: {w}")
        ev_level.append("ERROR")
    if ev_ticks:
        columns("events", np.array(ev_ticks, dtype=np.int64), rr.TextLog.columns(text=ev_text, level=ev_level))


def _reward_colour(side: str, part: str) -> tuple[int, int, int]:
    """Total in the team colour; immediate lighter; delayed (the +-1 at goals) darker."""
    c = np.array(COLOURS[side], dtype=np.float64)
    if part == "immediate":
        c = c + (255 - c) * 0.5
    elif part == "delayed":
        c = c * 0.55
    return (int(c[0]), int(c[1]), int(c[2]))


class _Arrow:
    """A ready Arrow array as a component batch (``rr.ComponentColumn`` takes any ``as_arrow_array``)."""

    def __init__(self, array: pa.Array) -> None:
        self._array = array

    def as_arrow_array(self) -> pa.Array:
        return self._array


def _take_rows(labels: pa.Array, n: int, width: int, sl: slice) -> pa.Array:
    """Columns ``sl`` of a row-major (n, width) Arrow array, row-major."""
    idx = (np.arange(n)[:, None] * width + np.arange(width)[sl][None, :]).reshape(-1)
    return labels.take(pa.array(idx))


# ---------------------------------------------------------------------------------------------------
# Layout
# ---------------------------------------------------------------------------------------------------


def game_blueprint(
    data: GameData | None = None,
    *,
    window_s: float = 30.0,
    play_state: Literal["paused", "playing", "following"] | None = None,
    metrics_tab: int = 0,
) -> rrb.Blueprint:
    """The layout: the field view large on the left (events below it); on the right the rewards, the score
    and the twelve metrics, one plot per metric with both teams, in tabs by group (:data:`METRIC_GROUPS`).

    The plots show the last ``window_s`` seconds of simulated time before the time cursor (pan or zoom out
    for the rest of the game); ``play_state`` ("paused", "playing", "following") sets the time panel's
    initial state (default: the viewer's choice, which plays a file from the start); ``metrics_tab`` is the
    metric group shown first (an index into :data:`METRIC_GROUPS`)."""
    g = data.geometry if data is not None else FieldGeometry()
    title = data.title if data is not None else "soccerlog"
    margin = 0.1
    field = rrb.Spatial2DView(
        name=title,
        origin="/",  # not /field: the y-flip transform at /field must apply
        contents=["/field/**"],
        background=rrb.Background(color=FIELD_BACKGROUND),
        visual_bounds=rrb.VisualBounds2D(
            x_range=[-(g.half_length_m + margin), g.half_length_m + margin],
            y_range=[-(g.half_width_m + 2 * margin), g.half_width_m + margin],  # screen y: down
        ),
    )
    window = rrb.TimeAxis(
        view_range=rr.TimeRange(
            start=rr.TimeRangeBoundary.cursor_relative(seconds=-window_s),
            end=rr.TimeRangeBoundary.cursor_relative(seconds=window_s / 10),
        )
    )
    events = rrb.TextLogView(
        name="Events",
        origin="/events",
        columns=rrb.TextLogColumns(
            timeline_columns=[rrbe.TimelineColumn(TIMELINE_TIME)],
            text_log_columns=[
                rrbe.TextLogColumn("EntityPath", visible=False),
                rrbe.TextLogColumn("LogLevel"),
                rrbe.TextLogColumn("Body"),
            ],
        ),
    )
    rewards = rrb.TimeSeriesView(
        name="Rewards", origin="/rewards", axis_x=window, plot_legend=rrb.PlotLegend(corner="LeftTop", visible=True)
    )
    so_far = rrb.TimeAxis(  # the score plot: the whole game up to the cursor
        view_range=rr.TimeRange(start=rr.TimeRangeBoundary.infinite(), end=rr.TimeRangeBoundary.cursor_relative())
    )
    score = rrb.TimeSeriesView(
        name="Score", origin="/score", axis_x=so_far, plot_legend=rrb.PlotLegend(corner="LeftTop")
    )
    tabs = []
    for group, group_title, names in METRIC_GROUPS:
        y_range = _GROUP_RANGE[group]
        views = [
            rrb.TimeSeriesView(
                name=name,
                origin=f"/metrics/{group}/{name}",
                axis_x=window,
                axis_y=rrb.ScalarAxis(range=y_range) if y_range else None,
                plot_legend=rrb.PlotLegend(visible=False),
            )
            for name in names
        ]
        tabs.append(rrb.Grid(*views, grid_columns=2 if len(views) > 1 else 1, name=group_title))
    metrics = rrb.Tabs(*tabs, name="Metrics", active_tab=metrics_tab)
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(field, events, row_shares=[5, 1]),
            rrb.Vertical(rewards, score, metrics, row_shares=[2, 1, 4]),
            column_shares=[3, 2],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE_TIME, play_state=play_state),
    )


# ---------------------------------------------------------------------------------------------------
# Outputs
# ---------------------------------------------------------------------------------------------------


def new_recording(data: GameData) -> rr.RecordingStream:
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    rec.send_recording_name(data.title)
    return rec


def save_rrd(data: GameData, path: str | os.PathLike[str], *, blueprint: rrb.Blueprint | None = None) -> Path:
    """Write the game and its blueprint (embedded as the default; :func:`game_blueprint` unless given) to
    the ``.rrd`` file ``path``."""
    out = Path(path)
    rec = new_recording(data)
    stream = rec.binary_stream()  # type: ignore[misc]  # rerun-sdk's annotation of this method is wrong
    rec.send_blueprint(blueprint or game_blueprint(data), make_active=False, make_default=True)
    send_game(data, rec)
    write_stream(stream, out)
    rec.disconnect()
    return out


def write_stream(stream: rr.BinaryStream, path: Path) -> None:
    """The encoded recording of `stream`, written to `path` by Python's file I/O: a failed write (a full disk,
    a file size limit) is an ``OSError`` here, where Rerun's own file sink only logs it (or blocks)."""
    from soccerlog.infra.outputs import write_bytes

    write_bytes(path, stream.read() or b"")


def has_display() -> bool:
    """Whether a native viewer window can open here (on Linux: an X11 or Wayland display is set)."""
    if sys.platform.startswith("linux") or "bsd" in sys.platform:
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def viewer_executable() -> str | None:
    """The ``rerun`` viewer binary: the one on PATH, else the one shipped in the rerun-sdk wheel."""
    import shutil

    found = shutil.which("rerun")
    if found:
        return found
    try:
        import rerun_cli

        exe = Path(rerun_cli.__file__).with_name("rerun.exe" if sys.platform == "win32" else "rerun")
        return str(exe) if exe.is_file() else None
    except ImportError:  # pragma: no cover
        return None


def spawn_viewer(data: GameData) -> None:
    """Open a native Rerun viewer and stream the game to it."""
    rec = new_recording(data)
    rr.spawn(recording=rec, default_blueprint=game_blueprint(data), executable_path=viewer_executable())
    send_game(data, rec)
    rec.flush()


def port_in_use(host: str, port: int) -> bool:
    """Whether a TCP port cannot be listened on at ``host`` (another server holds it, or ``host`` is no
    address of this machine: :func:`bind_problem` says which)."""
    return bind_problem(host, port) is not None


def bind_problem(host: str, port: int) -> str | None:
    """Why a TCP server could not listen on ``host:port``, in words, or None if it can: the address is not an
    IP address or known host name, is not one of this machine's, the port is in use, or needs privileges."""
    import errno
    import socket

    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except (socket.gaierror, UnicodeError, ValueError):
        return f"{host} is not an IP address or a known host name"
    family, _, _, _, address = infos[0]
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(address)
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                return f"the port is in use on {host} (another server holds it); choose another"
            if exc.errno == errno.EADDRNOTAVAIL:
                return f"{host} is not an address of this machine; bind to one of its own (127.0.0.1, 0.0.0.0)"
            if exc.errno == errno.EACCES:
                return f"listening on it at {host} needs privileges (ports below 1024); choose another"
            return f"cannot listen on {host} ({exc.strerror or exc})"
    return None


def _url_host(bind: str) -> str:
    host = "localhost" if bind in ("0.0.0.0", "::", "") else bind
    return f"[{host}]" if ":" in host else host


@dataclass
class WebServer:
    """Rerun's web viewer and its data server, running as a ``rerun`` process until ``stop``."""

    url: str
    process: Any  # subprocess.Popen
    workdir: Any  # tempfile.TemporaryDirectory holding the .rrd served

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except Exception:  # noqa: BLE001 - a viewer that does not stop is killed
                self.process.kill()
                self.process.wait()
        self.workdir.cleanup()


def serve_web(
    data: GameData, *, web_port: int = 9090, grpc_port: int = 9876, bind: str = "127.0.0.1", timeout_s: float = 60.0
) -> WebServer:
    """Serve the game to Rerun's web viewer, listening on ``bind`` only (localhost by default).

    rerun-sdk 0.41's ``serve_grpc`` and ``serve_web_viewer`` take no bind address (they listen on every
    interface), so the game is saved as an .rrd in a temporary folder and served by the ``rerun`` binary of
    the wheel: ``rerun --serve-web --bind BIND --web-viewer-port W --port G game.rrd``. Returns once both
    ports accept connections; ``OSError`` if the server ends first (with its last message)."""
    import socket
    import subprocess
    import tempfile
    import time
    from urllib.parse import quote

    exe = viewer_executable()
    if exe is None:
        raise OSError("the rerun binary is not installed (rerun-sdk's rerun_cli)")
    workdir = tempfile.TemporaryDirectory(prefix="soccerlog-view-")
    rrd = save_rrd(data, Path(workdir.name) / "game.rrd")
    cmd = [exe, "--serve-web", "--bind", bind, "--web-viewer-port", str(web_port), "--port", str(grpc_port), str(rrd)]
    env = dict(os.environ, RUST_LOG="warn")
    log_path = Path(workdir.name) / "rerun.log"  # a file, not a pipe: a chatty server never blocks on it
    with open(log_path, "w") as log_file:
        proc = subprocess.Popen(
            cmd,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=log_file,
            env=env,
            preexec_fn=_die_with_parent,
        )
    host = _url_host(bind)
    server = WebServer(
        f"http://{host}:{web_port}/?url={quote(f'rerun+http://{host}:{grpc_port}/proxy', safe='')}", proc, workdir
    )
    probe = "::1" if ":" in bind else ("127.0.0.1" if bind in ("0.0.0.0", "") else bind)
    deadline = time.monotonic() + timeout_s
    pending = [web_port, grpc_port]
    while pending:
        if proc.poll() is not None:
            err = log_path.read_text(errors="replace")
            server.stop()
            lines = [line for line in _strip_ansi(err).splitlines() if line.strip()]
            raise OSError(f"the rerun web server ended: {lines[-1] if lines else f'exit code {proc.returncode}'}")
        if time.monotonic() > deadline:
            server.stop()
            raise OSError(f"the rerun web server did not listen on ports {pending} within {timeout_s:g} s")
        try:
            with socket.create_connection((probe, pending[0]), timeout=0.5):
                pending.pop(0)
        except OSError:
            time.sleep(0.1)
    return server


def _die_with_parent() -> None:
    """In the server's process before it starts (Linux): be sent SIGTERM when the process that started it
    ends, however it ends (killed included), so no server is left listening behind a dead command."""
    import signal

    from soccerlog.infra.signals import die_with_parent

    die_with_parent(signal.SIGTERM)


def _strip_ansi(text: str) -> str:
    import re

    return re.sub(r"\x1b\[[0-9;]*m", "", text)
