"""Batches of ticks as numpy arrays: what the writer takes and the reader gives back.

Every batch is a frozen dataclass of numpy arrays whose first axis is the ticks of the batch. Robot axes
follow the format's order: index 0..4 = west players 0..4, 5..9 = east players 0..4. Construction
converts inputs to the canonical dtype (a copy only when needed) and checks shapes, so a wrong batch
fails here, with the field named, rather than as a corrupt log.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, ClassVar, Self

import numpy as np

from recorder.schema import METRIC_SETS, N_METRICS, N_ROBOTS, POSSESSION_STATES

#: The widths a metrics or weights field may have: one per metric set (12 the paper's, 14 extended).
_METRIC_WIDTHS = frozenset(len(names) for names in METRIC_SETS.values())

__all__ = [
    "ActionArrays",
    "DecisionArrays",
    "Event",
    "GenerationArrays",
    "IndividualArrays",
    "MetricArrays",
    "RewardArrays",
    "StateArrays",
]


def _coerce(obj: Any, name: str, *, dtype: Any, tail: tuple[int, ...], n: int | None) -> int:
    value = getattr(obj, name)
    arr = np.asarray(value)
    if arr.dtype != dtype:
        if dtype == np.bool_ and arr.dtype.kind not in "biu":
            raise TypeError(f"{type(obj).__name__}.{name}: expected booleans, got dtype {arr.dtype}")
        if np.dtype(dtype).kind in "iu" and arr.dtype.kind == "f":
            raise TypeError(f"{type(obj).__name__}.{name}: expected integers, got dtype {arr.dtype}")
        arr = arr.astype(dtype)
    if arr.ndim != 1 + len(tail) or arr.shape[1:] != tail:
        want = ("N",) + tail
        raise ValueError(f"{type(obj).__name__}.{name}: expected shape {want}, got {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"{type(obj).__name__}.{name}: {arr.shape[0]} ticks, but tick has {n}")
    object.__setattr__(obj, name, arr)
    return int(arr.shape[0])


class _Batch:
    """Shared behaviour: validation, length, slicing, concatenation."""

    _spec: dict[str, tuple[Any, tuple[int, ...]]] = {}
    #: Fields with one column per metric of a metric set: 12 (the spec's width) or another set's width.
    _metric_fields: ClassVar[tuple[str, ...]] = ()
    tick: np.ndarray

    if TYPE_CHECKING:  # what the dataclass decorator gives every subclass, declared for the type checker
        __dataclass_fields__: ClassVar[dict[str, Any]]

        def __init__(self, **arrays: Any) -> None: ...

    def __post_init__(self) -> None:
        n = None
        for name, (dtype, tail) in self._spec.items():
            if name in self._metric_fields:
                shape = np.shape(getattr(self, name))
                if len(shape) == 2 and shape[1] in _METRIC_WIDTHS:
                    tail = (shape[1],)
            n = _coerce(self, name, dtype=dtype, tail=tail, n=n)

    @property
    def metric_width(self) -> int:
        """The columns of the metric fields (12: the paper's twelve, 14: the extended set)."""
        return int(getattr(self, self._metric_fields[0]).shape[1]) if self._metric_fields else 0

    @classmethod
    def empty_of(cls, width: int) -> Self:
        """An empty batch whose metric fields have ``width`` columns."""
        spec = {k: (d, (width,) if k in cls._metric_fields else t) for k, (d, t) in cls._spec.items()}
        return cls(**{name: np.zeros((0,) + tail, dtype) for name, (dtype, tail) in spec.items()})

    def __len__(self) -> int:
        return int(self.tick.shape[0])

    def select(self, index: Any) -> Self:
        """The ticks at ``index`` (a slice, boolean mask or integer array) as a new batch."""
        return type(self)(**{f.name: getattr(self, f.name)[index] for f in fields(self)})

    @classmethod
    def concat(cls, batches: list[Self]) -> Self:
        if not batches:
            return cls.empty()
        return cls(**{f.name: np.concatenate([getattr(b, f.name) for b in batches]) for f in fields(cls)})

    @classmethod
    def empty(cls) -> Self:
        return cls(**{name: np.zeros((0,) + tail, dtype) for name, (dtype, tail) in cls._spec.items()})

    def equals(self, other: object) -> bool:
        """Exact equality of every array (NaNs equal)."""
        if type(other) is not type(self):
            return False
        return all(
            np.array_equal(
                getattr(self, f.name), getattr(other, f.name), equal_nan=getattr(self, f.name).dtype.kind == "f"
            )
            for f in fields(self)
        )


@dataclass(frozen=True, eq=False)
class StateArrays(_Batch):
    """World state after each tick: ball and robots (metres, m/s, radians), score [west, east]."""

    tick: np.ndarray  # (N,) int64
    ball_xy: np.ndarray  # (N, 2) float64
    ball_vxy: np.ndarray  # (N, 2) float64
    robot_xy: np.ndarray  # (N, 10, 2) float64
    robot_heading_rad: np.ndarray  # (N, 10) float64
    robot_vxy: np.ndarray  # (N, 10, 2) float64
    score: np.ndarray  # (N, 2) int64, [west, east] after the tick

    _spec = {
        "tick": (np.int64, ()),
        "ball_xy": (np.float64, (2,)),
        "ball_vxy": (np.float64, (2,)),
        "robot_xy": (np.float64, (N_ROBOTS, 2)),
        "robot_heading_rad": (np.float64, (N_ROBOTS,)),
        "robot_vxy": (np.float64, (N_ROBOTS, 2)),
        "score": (np.int64, (2,)),
    }


@dataclass(frozen=True, eq=False)
class ActionArrays(_Batch):
    """Commands decided in each tick, per robot; ``action``/``state`` are -1 for robots that are not learners."""

    tick: np.ndarray  # (N,) int64
    heading_rad: np.ndarray  # (N, 10) float64
    speed: np.ndarray  # (N, 10) float64, fraction 0..1
    kick: np.ndarray  # (N, 10) bool
    action: np.ndarray  # (N, 10) int32, -1 = none
    state: np.ndarray  # (N, 10) int64, -1 = none

    _spec = {
        "tick": (np.int64, ()),
        "heading_rad": (np.float64, (N_ROBOTS,)),
        "speed": (np.float64, (N_ROBOTS,)),
        "kick": (np.bool_, (N_ROBOTS,)),
        "action": (np.int32, (N_ROBOTS,)),
        "state": (np.int64, (N_ROBOTS,)),
    }


@dataclass(frozen=True, eq=False)
class MetricArrays(_Batch):
    """The metrics of one team's perspective (canonical order: the twelve, or the extended set's fourteen)
    and its possession state code."""

    tick: np.ndarray  # (N,) int64
    values: np.ndarray  # (N, 12) float64, schema.METRIC_NAMES order; (N, 14) of the extended set
    possession: np.ndarray  # (N,) int8, schema.POSSESSION_STATES code

    _metric_fields = ("values",)

    _spec = {
        "tick": (np.int64, ()),
        "values": (np.float64, (N_METRICS,)),
        "possession": (np.int8, ()),
    }

    def __post_init__(self) -> None:
        super().__post_init__()
        bad = (self.possession < 0) | (self.possession >= len(POSSESSION_STATES))
        if bad.any():
            raise ValueError(
                f"MetricArrays.possession: code {int(self.possession[bad][0])} is not one of "
                f"0..{len(POSSESSION_STATES) - 1} ({', '.join(POSSESSION_STATES)})"
            )


@dataclass(frozen=True, eq=False)
class RewardArrays(_Batch):
    """One team's reward per tick: immediate (weighted metrics), delayed (+1/-1 at goals), total."""

    tick: np.ndarray  # (N,) int64
    immediate: np.ndarray  # (N,) float64
    delayed: np.ndarray  # (N,) float64
    total: np.ndarray  # (N,) float64

    _spec = {
        "tick": (np.int64, ()),
        "immediate": (np.float64, ()),
        "delayed": (np.float64, ()),
        "total": (np.float64, ()),
    }


@dataclass(frozen=True, eq=False)
class DecisionArrays(_Batch):
    """A learner's decisions, one row each, in (tick, robot) order; several rows may share a tick.

    ``reward`` is the decision's discounted reward (under the log's weights and the learner's credit
    setting); ``x``, ``y`` the robot's position when it decided.
    """

    tick: np.ndarray  # (N,) int64, the tick the decision was taken in
    robot: np.ndarray  # (N,) int64, robot index 0..9
    state: np.ndarray  # (N,) int64
    action: np.ndarray  # (N,) int32
    reward: np.ndarray  # (N,) float64
    epsilon: np.ndarray  # (N,) float64
    x: np.ndarray  # (N,) float64, metres
    y: np.ndarray  # (N,) float64, metres

    _spec = {
        "tick": (np.int64, ()),
        "robot": (np.int64, ()),
        "state": (np.int64, ()),
        "action": (np.int32, ()),
        "reward": (np.float64, ()),
        "epsilon": (np.float64, ()),
        "x": (np.float64, ()),
        "y": (np.float64, ()),
    }

    def __post_init__(self) -> None:
        super().__post_init__()
        if ((self.robot < 0) | (self.robot >= N_ROBOTS)).any():
            raise ValueError(f"DecisionArrays.robot: robot indices must be 0..{N_ROBOTS - 1}")


@dataclass(frozen=True, eq=False)
class IndividualArrays(_Batch):
    """A GA run's individuals, one row each, in (generation, index) order. ``tick`` is the generation
    (a run log's time axis; also as ``generation``)."""

    tick: np.ndarray  # (N,) int64, the generation
    index: np.ndarray  # (N,) int64, the individual's place in its generation
    weights: np.ndarray  # (N, 12) float64, METRIC_NAMES order; (N, 14) over the extended set
    fitness: np.ndarray  # (N,) float64
    train_seed: np.ndarray  # (N,) int64

    _metric_fields = ("weights",)

    _spec = {
        "tick": (np.int64, ()),
        "index": (np.int64, ()),
        "weights": (np.float64, (N_METRICS,)),
        "fitness": (np.float64, ()),
        "train_seed": (np.int64, ()),
    }

    @property
    def generation(self) -> np.ndarray:
        return self.tick


@dataclass(frozen=True, eq=False)
class GenerationArrays(_Batch):
    """A GA run's generations: fitness statistics and the best individual so far. ``tick`` is the generation."""

    tick: np.ndarray  # (N,) int64, the generation
    best: np.ndarray  # (N,) float64, best fitness of the generation
    mean: np.ndarray  # (N,) float64
    std: np.ndarray  # (N,) float64
    best_so_far: np.ndarray  # (N,) float64
    best_weights: np.ndarray  # (N, 12) float64, the weights of the best individual so far (14: extended)
    best_generation: np.ndarray  # (N,) int64
    best_index: np.ndarray  # (N,) int64

    _metric_fields = ("best_weights",)

    _spec = {
        "tick": (np.int64, ()),
        "best": (np.float64, ()),
        "mean": (np.float64, ()),
        "std": (np.float64, ()),
        "best_so_far": (np.float64, ()),
        "best_weights": (np.float64, (N_METRICS,)),
        "best_generation": (np.int64, ()),
        "best_index": (np.int64, ()),
    }

    @property
    def generation(self) -> np.ndarray:
        return self.tick


@dataclass(frozen=True)
class Event:
    """Something that happened in a tick: ``kind`` is one of schema.EVENT_KINDS (a plain string)."""

    tick: int
    kind: str
    detail: dict[str, str | int | float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "tick", int(self.tick))
        detail: dict[str, str | int | float] = {}
        for key, value in dict(self.detail).items():
            if not isinstance(key, str):
                raise TypeError(f"Event detail keys must be strings, not {key!r}")
            if isinstance(value, np.generic):
                value = value.item()
            if not isinstance(value, str | int | float):
                raise TypeError(f"Event detail {key!r}: value must be str, int or float, not {type(value).__name__}")
            detail[key] = value
        object.__setattr__(self, "detail", detail)
