"""Array batches <-> MCAP Message records of each soccerlog channel.

The fast path (both directions) works on whole batches with numpy over the fixed layouts of
``recorder/_wire.py``. The generic path decodes any valid Protobuf message of the channel's type with the
schema embedded in the file; the reader uses it for messages that do not have the fixed layout (written
by another tool) and for events.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from google.protobuf.message import Message

from recorder import schema
from recorder._wire import RecordLayout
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

_REPEAT = {"robots": schema.N_ROBOTS, "commands": schema.N_ROBOTS}
TEAM_OF_ROBOT = np.repeat(np.arange(2, dtype=np.uint8), schema.N_PLAYERS)
PLAYER_OF_ROBOT = np.tile(np.arange(schema.N_PLAYERS, dtype=np.uint32), 2)

BatchT = StateArrays | ActionArrays | MetricArrays | RewardArrays | DecisionArrays | IndividualArrays | GenerationArrays
BATCH_TYPES: dict[str, type[_Batch]] = {
    "state": StateArrays,
    "actions": ActionArrays,
    "metrics": MetricArrays,
    "reward": RewardArrays,
    "decisions": DecisionArrays,
    "individuals": IndividualArrays,
    "generations": GenerationArrays,
}
_SCALARS_OF = {
    "decisions": ("robot", "state", "action", "reward", "epsilon", "x", "y"),
    "individuals": ("index", "fitness", "train_seed"),
    "generations": ("best", "mean", "std", "best_so_far", "best_generation", "best_index"),
}
_WEIGHTS_OF = {"individuals": "weights", "generations": "best_weights"}
_DECISION_FIELDS = _SCALARS_OF["decisions"]


class ChannelCodec:
    """Encoder/decoder of one tick channel (fixed channel id, team of metric/reward channels)."""

    def __init__(self, spec: schema.ChannelSpec) -> None:
        self.spec = spec
        self.layout = RecordLayout(schema.descriptor(spec.message_type), _REPEAT, channel_id=spec.channel_id)
        self.payload_layout = RecordLayout(schema.descriptor(spec.message_type), _REPEAT)
        self.batch_type = BATCH_TYPES[spec.kind]
        template = self.layout.template.copy()
        self._fill_constants(template)
        self.template = template

    @property
    def record_size(self) -> int:
        return self.layout.size

    def _fill_constants(self, template: np.ndarray) -> None:
        L = self.layout
        kind = self.spec.kind
        if kind in ("state", "actions"):
            prefix = "robots" if kind == "state" else "commands"
            L.view(template, 1, f"{prefix}.team")[0] = TEAM_OF_ROBOT
            L.view(template, 1, f"{prefix}.player")[0] = PLAYER_OF_ROBOT
        elif kind in ("metrics", "reward"):
            L.view(template, 1, "team")[0] = schema.TEAM_CODES[self.spec.side]  # type: ignore[index]  # metrics/reward channels have a side

    # -- encoding ------------------------------------------------------------------------------------

    def encode(self, batch: Any, *, sequence0: int, start_time_ns: int, tick_ns: int) -> tuple[bytes, np.ndarray]:
        """MCAP Message records of a batch, concatenated, and their log times."""
        n = len(batch)
        L = self.layout
        buf = np.tile(self.template, n)

        def v(path: str) -> np.ndarray:
            return L.view(buf, n, path)

        tick = batch.tick
        times = start_time_ns + (tick + 1) * tick_ns
        v("@sequence")[:] = (sequence0 + np.arange(n, dtype=np.int64)) & 0xFFFFFFFF
        v("@log_time")[:] = times
        v("@publish_time")[:] = times
        v("tick")[:] = tick
        v("t")[:] = (tick + 1) * tick_ns / 1e9
        kind = self.spec.kind
        if kind == "state":
            v("ball.x")[:] = batch.ball_xy[:, 0]
            v("ball.y")[:] = batch.ball_xy[:, 1]
            v("ball.vx")[:] = batch.ball_vxy[:, 0]
            v("ball.vy")[:] = batch.ball_vxy[:, 1]
            v("robots.x")[:] = batch.robot_xy[:, :, 0]
            v("robots.y")[:] = batch.robot_xy[:, :, 1]
            v("robots.heading_rad")[:] = batch.robot_heading_rad
            v("robots.vx")[:] = batch.robot_vxy[:, :, 0]
            v("robots.vy")[:] = batch.robot_vxy[:, :, 1]
            if (batch.score < 0).any() or (batch.score > 0xFFFFFFFF).any():
                raise ValueError("StateArrays.score: scores must be non-negative")
            v("score.west")[:] = batch.score[:, 0]
            v("score.east")[:] = batch.score[:, 1]
        elif kind == "actions":
            v("commands.heading_rad")[:] = batch.heading_rad
            v("commands.speed")[:] = batch.speed
            v("commands.kick")[:] = batch.kick
            v("commands.action")[:] = batch.action
            v("commands.state")[:] = batch.state
        elif kind == "metrics":
            self._check_width(batch)
            for i, name in enumerate(self.spec.metric_names):
                v(name)[:] = batch.values[:, i]
            v("possession_state")[:] = batch.possession
        elif kind in _SCALARS_OF:
            for name in _SCALARS_OF[kind]:
                v(name)[:] = getattr(batch, name)
            if kind in _WEIGHTS_OF:
                self._check_width(batch)
                field = _WEIGHTS_OF[kind]
                for i, name in enumerate(self.spec.metric_names):
                    v(f"{field}.{name}")[:] = getattr(batch, field)[:, i]
        else:
            v("immediate")[:] = batch.immediate
            v("delayed")[:] = batch.delayed
            v("total")[:] = batch.total
        return buf.tobytes(), times

    def _check_width(self, batch: Any) -> None:
        names = self.spec.metric_names
        if batch.metric_width != len(names):
            raise ValueError(
                f"{self.spec.topic}: a batch of {batch.metric_width} metrics on a channel of {len(names)} "
                f"({self.spec.full_type}): the log's metric set and the batch's differ"
            )

    def empty(self) -> _Batch:
        """An empty batch of this channel (its metric fields as wide as the channel's)."""
        if self.batch_type._metric_fields:
            return self.batch_type.empty_of(len(self.spec.metric_names))
        return self.batch_type.empty()

    # -- decoding ------------------------------------------------------------------------------------

    def decode_records(self, rows: np.ndarray, *, checked: bool = False) -> tuple[Any, np.ndarray] | None:
        """Decode an (n, record_size) uint8 matrix of whole Message records of this channel, or None
        if they do not have the fixed layout (``checked``: the caller has seen ``layout.matches``).
        Returns the batch and the log times."""
        if not checked and not self.layout.matches(rows):
            return None
        batch = self._decode(self.layout, rows)
        if batch is None:
            return None
        times = self.layout.view(rows.reshape(-1), rows.shape[0], "@log_time").astype(np.int64)
        return batch, times

    def decode_payloads(self, rows: np.ndarray) -> Any | None:
        """Decode an (n, payload_size) uint8 matrix of message payloads, or None if not fixed layout."""
        if not self.payload_layout.matches(rows):
            return None
        return self._decode(self.payload_layout, rows)

    def _decode(self, L: RecordLayout, rows: np.ndarray) -> Any | None:
        n = rows.shape[0]
        flat = rows.reshape(-1)

        def v(path: str, dtype: Any = np.float64) -> np.ndarray:
            return L.view(flat, n, path).astype(dtype)

        kind = self.spec.kind
        tick = v("tick", np.int64)
        if kind in ("state", "actions"):
            prefix = "robots" if kind == "state" else "commands"
            if not (
                (L.view(flat, n, f"{prefix}.team") == TEAM_OF_ROBOT).all()
                and (L.view(flat, n, f"{prefix}.player") == PLAYER_OF_ROBOT).all()
            ):
                return None  # robots not in canonical order: let the generic path place them
        if kind == "state":
            return StateArrays(
                tick=tick,
                ball_xy=np.stack([v("ball.x"), v("ball.y")], axis=-1),
                ball_vxy=np.stack([v("ball.vx"), v("ball.vy")], axis=-1),
                robot_xy=np.stack([v("robots.x"), v("robots.y")], axis=-1),
                robot_heading_rad=v("robots.heading_rad"),
                robot_vxy=np.stack([v("robots.vx"), v("robots.vy")], axis=-1),
                score=np.stack([v("score.west", np.int64), v("score.east", np.int64)], axis=-1),
            )
        if kind == "actions":
            return ActionArrays(
                tick=tick,
                heading_rad=v("commands.heading_rad"),
                speed=v("commands.speed"),
                kick=v("commands.kick", np.bool_),
                action=v("commands.action", np.int32),
                state=v("commands.state", np.int64),
            )
        if kind == "metrics":
            names = self.spec.metric_names
            values = np.empty((n, len(names)))
            for i, name in enumerate(names):
                values[:, i] = L.view(flat, n, name)
            possession = v("possession_state", np.int8)
            if (possession >= len(schema.POSSESSION_STATES)).any():
                return None
            return MetricArrays(tick=tick, values=values, possession=possession)
        if kind in _WEIGHTS_OF:
            field = _WEIGHTS_OF[kind]
            names = self.spec.metric_names
            weights = np.empty((n, len(names)))
            for i, name in enumerate(names):
                weights[:, i] = L.view(flat, n, f"{field}.{name}")
            cols = {name: v(name, self.batch_type._spec[name][0]) for name in _SCALARS_OF[kind]}
            return self.batch_type(tick=tick, **{field: weights}, **cols)
        if kind == "decisions":
            robot = v("robot", np.int64)
            if (robot >= schema.N_ROBOTS).any():
                return None
            return DecisionArrays(
                tick=tick,
                robot=robot,
                state=v("state", np.int64),
                action=v("action", np.int32),
                reward=v("reward"),
                epsilon=v("epsilon"),
                x=v("x"),
                y=v("y"),
            )
        return RewardArrays(tick=tick, immediate=v("immediate"), delayed=v("delayed"), total=v("total"))


# ---------------------------------------------------------------------------------------------------
# Generic path: any Protobuf encoding of the channel's message type
# ---------------------------------------------------------------------------------------------------


def _robot_index(team: int, player: int) -> int:
    if team not in (0, 1) or not 0 <= player < schema.N_PLAYERS:
        raise ValueError(f"robot team {team} player {player} outside the 10 robots")
    return team * schema.N_PLAYERS + player


def decode_generic(
    kind: str, cls: type[Message], payloads: list[bytes], *, metric_names: tuple[str, ...] = schema.METRIC_NAMES
) -> Any:
    """Decode payloads with a Protobuf message class (built from the file's schema) into a batch;
    ``metric_names``: the metric fields of a metrics or GA channel (its log's metric set)."""
    n = len(payloads)
    msgs: list[Any] = [cls.FromString(p) for p in payloads]  # classes built at run time: fields unknown here
    tick = np.array([m.tick for m in msgs], dtype=np.int64)
    if kind == "state":
        ball = np.array([[m.ball.x, m.ball.y, m.ball.vx, m.ball.vy] for m in msgs], dtype=np.float64).reshape(n, 4)
        robots = np.full((n, schema.N_ROBOTS, 5), np.nan)
        for k, m in enumerate(msgs):
            for r in m.robots:
                robots[k, _robot_index(r.team, r.player)] = (r.x, r.y, r.heading_rad, r.vx, r.vy)
        return StateArrays(
            tick=tick,
            ball_xy=ball[:, :2],
            ball_vxy=ball[:, 2:],
            robot_xy=robots[:, :, 0:2],
            robot_heading_rad=robots[:, :, 2],
            robot_vxy=robots[:, :, 3:5],
            score=np.array([[m.score.west, m.score.east] for m in msgs], dtype=np.int64).reshape(n, 2),
        )
    if kind == "actions":
        cols = {
            "heading_rad": np.full((n, schema.N_ROBOTS), np.nan),
            "speed": np.full((n, schema.N_ROBOTS), np.nan),
            "kick": np.zeros((n, schema.N_ROBOTS), dtype=bool),
            "action": np.full((n, schema.N_ROBOTS), -1, dtype=np.int32),
            "state": np.full((n, schema.N_ROBOTS), -1, dtype=np.int64),
        }
        for k, m in enumerate(msgs):
            for c in m.commands:
                i = _robot_index(c.team, c.player)
                for name, arr in cols.items():
                    arr[k, i] = getattr(c, name)
        return ActionArrays(tick=tick, **cols)
    if kind == "metrics":
        values = np.array([[getattr(m, name) for name in metric_names] for m in msgs], dtype=np.float64)
        return MetricArrays(
            tick=tick,
            values=values.reshape(n, len(metric_names)),
            possession=np.array([m.possession_state for m in msgs], dtype=np.int8),
        )
    if kind == "decisions":
        cols = {name: np.array([getattr(m, name) for m in msgs]) for name in _DECISION_FIELDS}
        return DecisionArrays(tick=tick, **cols)
    if kind in _WEIGHTS_OF:
        field = _WEIGHTS_OF[kind]
        cols = {name: np.array([getattr(m, name) for m in msgs]) for name in _SCALARS_OF[kind]}
        weights = np.array(
            [[getattr(getattr(m, field), name) for name in metric_names] for m in msgs], dtype=np.float64
        ).reshape(n, len(metric_names))
        return BATCH_TYPES[kind](tick=tick, **{field: weights}, **cols)
    if kind == "reward":
        return RewardArrays(
            tick=tick,
            immediate=np.array([m.immediate for m in msgs], dtype=np.float64),
            delayed=np.array([m.delayed for m in msgs], dtype=np.float64),
            total=np.array([m.total for m in msgs], dtype=np.float64),
        )
    raise ValueError(f"no array batch for channel kind {kind!r}")


# ---------------------------------------------------------------------------------------------------
# Events
# ---------------------------------------------------------------------------------------------------

_event_cls: Callable[[], type] = lambda: schema.message_class("GameEvent")  # noqa: E731


def encode_event(event: Event, tick_ns: int) -> bytes:
    msg = _event_cls()(tick=event.tick, t=(event.tick + 1) * tick_ns / 1e9, kind=event.kind)
    for key, value in event.detail.items():
        d = msg.detail.add()
        d.key = key
        if isinstance(value, str):
            d.text = value
        elif isinstance(value, int):
            d.integer = value
        else:
            d.number = float(value)
    out: bytes = msg.SerializeToString(deterministic=True)  # msg's class is made from the schema at run time
    return out


def decode_event(cls: type[Message], payload: bytes) -> Event:
    msg: Any = cls.FromString(payload)  # a class built at run time from the file's schema
    detail: dict[str, str | int | float] = {}
    for d in msg.detail:
        which = d.WhichOneof("value")
        detail[d.key] = getattr(d, which) if which else ""
    return Event(tick=int(msg.tick), kind=msg.kind, detail=detail)
