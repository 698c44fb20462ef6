"""Reward of the spec (shared/spec/metrics.md): weights, immediate/delayed/total reward, score rate.

``immediate(t) = sum_i w_i * m_i(t)`` over the twelve metrics in ``METRIC_NAMES`` order,
``delayed(t) = +1 / -1`` when the side scores / concedes at tick t, ``reward = immediate + delayed``.
Who scored at a tick is encoded as an int8 ``Goal`` code per tick: 0 none, 1 west, 2 east.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import IntEnum
from pathlib import Path
from typing import Any, Literal

import numpy as np

from soccerlog.infra.errors import UserError, cut, did_you_mean
from soccerlog.scoring.metric_sets import ALL_METRIC_NAMES, EXTRA_METRIC_NAMES, PAPER12, MetricSet, metric_set_of_width
from soccerlog.scoring.metrics import METRIC_NAMES, N_METRICS

SIDES: tuple[str, ...] = ("west", "east")

#: The largest sum of |weights| taken: every metric lies in [-1, 1] (at the default field area), so an
#: immediate reward is at most this in size and a game's return (at most 1,728,000 ticks, one simulated
#: day) stays far below the largest double (1.8e308); larger weights would overflow to inf.
MAX_WEIGHT_SUM = 1e300


class Goal(IntEnum):
    """Who scored at a tick (int8 per tick in arrays): nobody, the west team, the east team."""

    NONE = 0
    WEST = 1
    EAST = 2


def _json_repr(value: Any) -> str:
    """A value as JSON would spell it (true, null, "text"), for error messages; cut past ``ECHO_CHARS``."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):
        try:
            text = repr(value)
        except ValueError:  # an int past the conversion limit (sys.get_int_max_str_digits())
            return f"an integer of about {int(value.bit_length() * math.log10(2))} digits"
    return cut(text)


@dataclass(frozen=True, eq=False)
class Weights:
    """Finite reward weights of one metric set, in its order; ``vector`` is a read-only float64 (12,) for
    the paper's twelve or (14,) for the extended set (``metric_sets``): its length says the set."""

    vector: np.ndarray

    def __post_init__(self) -> None:
        vec = np.array(self.vector, dtype=np.float64)  # a private copy
        if vec.ndim != 1 or vec.shape[0] not in (N_METRICS, len(ALL_METRIC_NAMES)):
            raise ValueError(
                f"Weights need a ({N_METRICS},) or ({len(ALL_METRIC_NAMES)},) vector, got shape {vec.shape}"
            )
        if not np.isfinite(vec).all():
            raise ValueError(f"Weights must be finite, got {vec.tolist()}")
        if not np.abs(vec).sum() <= MAX_WEIGHT_SUM:
            raise ValueError(f"Weights must sum to at most {MAX_WEIGHT_SUM:g} in absolute value, got {vec.tolist()}")
        vec.flags.writeable = False
        object.__setattr__(self, "vector", vec)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Weights) and bool(np.array_equal(self.vector, other.vector))

    def __hash__(self) -> int:
        return hash(tuple(self.vector.tolist()))

    def __getitem__(self, name: str) -> float:
        """The weight of metric ``name``."""
        return float(self.vector[self.metric_set.names.index(name)])

    @property
    def metric_set(self) -> MetricSet:
        """The metric set these weights are over (paper12: 12 weights, extended: 14)."""
        return metric_set_of_width(self.vector.shape[0])

    @property
    def n(self) -> int:
        """The number of weights (of metrics the reward reads)."""
        return int(self.vector.shape[0])

    @classmethod
    def equal(cls, metric_set: MetricSet = PAPER12) -> Weights:
        """All weights 1.0: the paper's baseline (over the twelve unless another set is given)."""
        return cls(np.ones(metric_set.n))

    @classmethod
    def from_mapping(cls, d: Any, source: str = "weights") -> Weights:
        """Weights from ``{metric name: number}`` with exactly the names of one metric set: the twelve
        (paper12), or the twelve and the extended set's two (a file that names either of those is over the
        extended set and needs all fourteen). Raises ``UserError`` (one line, prefixed by ``source``,
        naming the key) for a non-object, unknown or missing keys, non-numbers (strings, booleans, null),
        non-finite numbers, and weights whose absolute values sum past ``MAX_WEIGHT_SUM`` (the rewards
        would overflow)."""
        if not isinstance(d, Mapping):
            raise UserError(
                f"{source}: expected a JSON object mapping the {N_METRICS} metric names to numbers, got {_json_type(d)}"
            )
        for key in d:
            if key not in ALL_METRIC_NAMES:
                raise UserError(f"{source}: unknown key {cut(repr(key))}{did_you_mean(key, ALL_METRIC_NAMES)}")
        names = ALL_METRIC_NAMES if any(key in EXTRA_METRIC_NAMES for key in d) else METRIC_NAMES
        missing = [name for name in names if name not in d]
        if missing:
            plural = "s" if len(missing) > 1 else ""
            extended = " (of the extended metric set)" if names is ALL_METRIC_NAMES else ""
            raise UserError(f"{source}: missing key{plural} {', '.join(repr(k) for k in missing)}{extended}")
        values = []
        for name in names:
            raw = d[name]
            if isinstance(raw, bool) or not isinstance(raw, int | float):
                raise UserError(f"{source}: {name!r} must be a number, got {_json_repr(raw)}")
            try:
                value = float(raw)
            except OverflowError:
                value = math.inf
            if not math.isfinite(value):
                raise UserError(f"{source}: {name!r} must be a finite number, got {_json_repr(raw)}")
            values.append(value)
        total = sum(abs(v) for v in values)  # inf when it overflows (math.fsum would raise)
        if not total <= MAX_WEIGHT_SUM:
            raise UserError(
                f"{source}: the weights sum to {total:g} in absolute value; the rewards cannot be computed "
                f"beyond {MAX_WEIGHT_SUM:g} (they would overflow)"
            )
        return cls(np.array(values))

    def to_dict(self) -> dict[str, float]:
        """``{metric name: weight}`` in canonical order (the weights file format)."""
        return dict(zip(self.metric_set.names, self.vector.tolist(), strict=True))


def _json_type(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list | tuple):
        return "an array"
    return type(value).__name__


def load_weights(path: str | Path) -> Weights:
    """Read a weights file (a JSON object of one metric set's names to finite numbers).
    Every problem raises a one-line ``UserError`` naming the file and the key or JSON line."""
    path = Path(path)
    source = f"weights file {path}"
    if path.exists() and not path.is_dir() and not path.is_file():  # a FIFO or a device would block for ever
        raise UserError(f"{source} is not a regular file (a pipe, a socket or a device)")
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserError(f"{source} not found") from None
    except IsADirectoryError:
        raise UserError(f"{source} is a directory") from None
    except UnicodeDecodeError:
        raise UserError(f"{source} is not UTF-8 text") from None
    except OSError as exc:
        raise UserError(f"cannot read {source}: {exc.strerror or exc}") from None

    def no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in pairs:
            if key in out:
                raise UserError(f"{source}: duplicate key {cut(repr(key))}")
            out[key] = value
        return out

    try:
        data = json.loads(text, object_pairs_hook=no_duplicates)
    except json.JSONDecodeError as exc:
        raise UserError(f"{source}: not valid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    except ValueError:  # an integer past Python's conversion limit (sys.get_int_max_str_digits())
        raise UserError(
            f"{source}: holds an integer of more than {sys.get_int_max_str_digits()} digits; weights are finite numbers"
        ) from None
    except RecursionError:
        raise UserError(f"{source}: JSON nested too deeply") from None
    return Weights.from_mapping(data, source=source)


#: The paper's learned weights (Table 2). Their scale fits the paper's unnormalised metrics, not ours.
PAPER_WEIGHTS = Weights.from_mapping(
    {
        "ownGoalVicinityOccupancy": 3.745,
        "ballSeparationOwn": 2.116,
        "oppGoalSeparationOpp": -1.604,
        "oppGoalVicinityOccupancy": 1.266,
        "ballVicinityOccupancy": 1.124,
        "ownAreaOfConvexHull": 0.910,
        "ownGoalSeparationOpp": -0.748,
        "ballPossession": 0.634,
        "oppAreaOfConvexHull": -0.425,
        "ownGoalSeparationOwn": 0.336,
        "oppGoalSeparationOwn": -0.199,
        "ballSeparationOpp": 0.039,
    },
    source="PAPER_WEIGHTS",
)


# ------------------------------------------------------------------------------------------------- rewards


def _values(values: np.ndarray, n: int = N_METRICS) -> np.ndarray:
    v = np.asarray(values, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != n:
        raise ValueError(f"metric values must have shape (T, {n}), got {v.shape}")
    return v


def _width_of(values: np.ndarray) -> int:
    """The metric set's width of a values array: its columns when a set has that many, else the twelve."""
    shape = np.shape(values)
    return shape[1] if len(shape) == 2 and shape[1] in (N_METRICS, len(ALL_METRIC_NAMES)) else N_METRICS


def immediate_reward(values: np.ndarray, weights: Weights) -> np.ndarray:
    """``(T,)`` immediate reward: sum_i w_i * m_i, summed left to right in canonical order (so the
    result is the same on every platform, whatever BLAS numpy uses). ``values`` has one column per weight
    (the weights' metric set)."""
    w = weights.vector
    v = _values(values, w.shape[0])
    out = np.zeros(v.shape[0])
    for i in range(w.shape[0]):
        out += w[i] * v[:, i]
    return out


def immediate_rewards(values: np.ndarray, weights: np.ndarray | Sequence[Weights]) -> np.ndarray:
    """``(T, K)`` immediate rewards under K weight vectors at once (``(K, 12)`` array or K ``Weights``):
    one matrix product. Agrees with ``immediate_reward`` per column to rounding (~1e-15), not bit for bit."""
    if isinstance(weights, np.ndarray):
        w = np.asarray(weights, dtype=np.float64)
    else:
        n = weights[0].n if len(weights) else N_METRICS
        w = np.array([wt.vector for wt in weights], dtype=np.float64).reshape(-1, n)
    v = _values(values, _width_of(values))
    if w.ndim != 2 or w.shape[1] != v.shape[1]:
        raise ValueError(f"weight matrix must have shape (K, {v.shape[1]}), got {w.shape}")
    return v @ w.T


def immediate_rewards_exact(values: np.ndarray, weights: np.ndarray, block_ticks: int = 512) -> np.ndarray:
    """``(T, K)`` immediate rewards under K weight vectors (``(K, 12)``), each column bit for bit equal to
    ``immediate_reward`` under that vector: the same products summed in the same order, vectorised over
    K and computed in blocks of ticks that stay in cache. What ``rescore`` uses to reproduce logged rewards.
    """
    w = np.asarray(weights, dtype=np.float64)
    v = _values(values, _width_of(values))
    if w.ndim != 2 or w.shape[1] != v.shape[1]:
        raise ValueError(f"weight matrix must have shape (K, {v.shape[1]}), got {w.shape}")
    out = np.zeros((v.shape[0], w.shape[0]))
    product = np.empty((min(block_ticks, v.shape[0]), w.shape[0]))
    for start in range(0, v.shape[0], block_ticks):
        block = out[start : start + block_ticks]
        tmp = product[: block.shape[0]]
        for i in range(w.shape[1]):
            np.multiply(v[start : start + block_ticks, i, None], w[None, :, i], out=tmp)
            block += tmp
    return out


def _side(side: str) -> Goal:
    if side not in SIDES:
        raise ValueError(f"side must be 'west' or 'east', got {side!r}")
    return Goal.WEST if side == "west" else Goal.EAST


def delayed_reward(goal_by: np.ndarray, side: str) -> np.ndarray:
    """``(T,)`` delayed reward of ``side``: +1.0 at ticks it scores, -1.0 at ticks it concedes, else 0.
    ``goal_by``: ``(T,)`` ``Goal`` codes (0 none, 1 west, 2 east)."""
    codes = np.asarray(goal_by)
    if codes.ndim != 1:
        raise ValueError(f"goal_by must have shape (T,), got {codes.shape}")
    if not np.isin(codes, (Goal.NONE, Goal.WEST, Goal.EAST)).all():
        raise ValueError("goal_by codes must be 0 (none), 1 (west) or 2 (east)")
    own = _side(side)
    opp = Goal.EAST if own == Goal.WEST else Goal.WEST
    delayed: np.ndarray[Any, np.dtype[np.float64]] = (codes == own).astype(np.float64) - (codes == opp)
    return delayed


def potential_shaping(phi: np.ndarray, gamma_per_tick: float, prev_phi: float | np.ndarray = 0.0) -> np.ndarray:
    """``(T,)`` potential-based shaping (Ng, Harada and Russell 1999) of a potential per tick:
    ``F(t) = gamma * phi(t) - phi(t - 1)``, ``phi(-1) = prev_phi`` (the previous batch's last potential, 0
    at the start of a game). Over a decision of n ticks from tick k the discounted sum telescopes to
    ``gamma**n * phi(k + n - 1) - phi(k - 1)``: the shaping cannot change which policy is best.

    >>> potential_shaping(np.array([1.0, 3.0, 3.0]), 0.5).tolist()
    [0.5, 0.5, -1.5]
    """
    phi = np.asarray(phi, dtype=np.float64)  # (T,) or (T, K): ticks on the first axis
    before = np.empty_like(phi)
    if phi.shape[0]:
        before[0] = prev_phi
        before[1:] = phi[:-1]
    shaping: np.ndarray[Any, np.dtype[np.float64]] = gamma_per_tick * phi - before
    return shaping


#: How the weighted metrics enter a reward: as the paper's immediate reward, or as a potential.
Shaping = Literal["immediate", "potential"]
SHAPINGS: tuple[str, ...] = ("immediate", "potential")


@dataclass(frozen=True)
class RewardVariant:
    """A team reward other than the paper's (docs/learning.md): a goal worth +-``goal_weight`` and, with
    ``shaping="potential"``, the weighted metrics as a potential (``potential_shaping`` with
    ``discount_per_tick``). The defaults are the paper's reward; ``record``, ``rescore`` and the
    environment take one, and a log stores it in its config (``reward_variant``) only when it is not the
    paper's.

    >>> v = RewardVariant(goal_weight=10.0)
    >>> [x.tolist() for x in v.apply(np.array([1.0, 2.0]), np.array([0.0, 1.0]))]
    [[1.0, 2.0], [0.0, 10.0]]
    """

    goal_weight: float = 1.0
    shaping: Shaping = "immediate"
    discount_per_tick: float = 0.9**0.1  # the learner's default: 0.9 per 10-tick decision

    def __post_init__(self) -> None:
        g, d = self.goal_weight, self.discount_per_tick
        if isinstance(g, bool) or not isinstance(g, int | float) or not (math.isfinite(g) and 0.0 <= g <= 1e6):
            raise UserError(f"reward variant goal_weight: must be a number in [0, 1e6], got {cut(repr(g))}")
        if self.shaping not in SHAPINGS:
            raise UserError(
                f"reward variant shaping: must be one of {', '.join(SHAPINGS)}, got {cut(repr(self.shaping))}"
            )
        if isinstance(d, bool) or not isinstance(d, int | float) or not (math.isfinite(d) and 0.0 < d <= 1.0):
            raise UserError(f"reward variant discount_per_tick: must be a number in (0, 1], got {cut(repr(d))}")
        object.__setattr__(self, "goal_weight", float(g))
        object.__setattr__(self, "discount_per_tick", float(d))

    @property
    def is_paper(self) -> bool:
        return self.goal_weight == 1.0 and self.shaping == "immediate"

    def to_dict(self) -> dict[str, Any]:
        return {"goal_weight": self.goal_weight, "shaping": self.shaping, "discount_per_tick": self.discount_per_tick}

    @classmethod
    def from_dict(cls, d: Any) -> RewardVariant:
        """A variant from ``to_dict`` output; anything else is a UserError."""
        if not isinstance(d, Mapping) or set(d) - {"goal_weight", "shaping", "discount_per_tick"}:
            raise UserError(f"reward variant: expected goal_weight, shaping, discount_per_tick, got {cut(repr(d))}")
        return cls(**d)

    def apply(
        self, immediate: np.ndarray, delayed: np.ndarray, prev_phi: float | np.ndarray = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """(shaped, goal) parts of T ticks (first axis) from the paper's immediate and delayed rewards;
        `prev_phi` is the previous tick's immediate reward (the potential) when a game goes on in batches."""
        return self.shaped(immediate, prev_phi), self.goal(delayed)

    def shaped(self, immediate: np.ndarray, prev_phi: float | np.ndarray = 0.0) -> np.ndarray:
        """The shaped part: the paper's immediate reward, or its potential-based shaping."""
        if self.shaping == "potential":
            return potential_shaping(immediate, self.discount_per_tick, prev_phi)
        return immediate

    def goal(self, delayed: np.ndarray) -> np.ndarray:
        """The goal part: the paper's +-1 per goal tick times ``goal_weight``."""
        return delayed if self.goal_weight == 1.0 else self.goal_weight * delayed


def total_reward(values: np.ndarray, weights: Weights, *, goal_by: np.ndarray, side: str) -> np.ndarray:
    """``(T,)`` reward(t) = immediate(t) + delayed(t) of ``side``; ``values`` are that side's metrics."""
    total: np.ndarray[Any, np.dtype[np.float64]] = immediate_reward(values, weights) + delayed_reward(goal_by, side)
    return total


def score_rate(own_goals: int, opp_goals: int) -> float:
    """The paper's Equation 3: s_own * (s_own - s_opp) / (s_own + s_opp) when winning, s_opp * (...) when
    losing, 0 for a draw. 5-0 -> 5, 3-1 -> 1.5, 1-3 -> -1.5, 0-5 -> -5."""
    for name, goals in (("own_goals", own_goals), ("opp_goals", opp_goals)):
        if isinstance(goals, bool) or not isinstance(goals, int | np.integer) or goals < 0:
            raise ValueError(f"{name} must be a non-negative integer, got {goals!r}")
    s_own, s_opp = int(own_goals), int(opp_goals)
    if s_own > s_opp:
        return s_own * (s_own - s_opp) / (s_own + s_opp)
    if s_own < s_opp:
        return s_opp * (s_own - s_opp) / (s_own + s_opp)
    return 0.0
