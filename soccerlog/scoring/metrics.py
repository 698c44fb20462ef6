"""The twelve position-based metrics of the spec (shared/spec/metrics.md), vectorised over ticks.

Every function is pure numpy over arrays of ticks: team positions ``(T, 5, 2)`` (player number = index),
ball ``(T, 2)``, metres in the field frame. No Python loop runs per tick. ``compute_metrics`` gives both
perspectives at once and carries the possession history, so a recorder can call it batch by batch and get
exactly what one call over the whole game gives.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from enum import IntEnum
from typing import Any

import numpy as np

from soccerlog.infra.errors import UserError, cut, did_you_mean

#: The twelve metric names, in the spec's canonical order (columns of every values array). The log format's
#: ``recorder.schema.METRIC_NAMES`` is the same list, written there too so that a game does not load the log
#: layer (tests/scoring/test_metrics.py checks they agree).
METRIC_NAMES: tuple[str, ...] = (
    "ballVicinityOccupancy",
    "ownGoalVicinityOccupancy",
    "oppGoalVicinityOccupancy",
    "ballSeparationOwn",
    "ballSeparationOpp",
    "ownGoalSeparationOwn",
    "ownGoalSeparationOpp",
    "oppGoalSeparationOwn",
    "oppGoalSeparationOpp",
    "ownAreaOfConvexHull",
    "oppAreaOfConvexHull",
    "ballPossession",
)
N_METRICS = len(METRIC_NAMES)

#: Goal centres used by the metrics (shared/spec/soccerbots.md): west defends WEST_GOAL_XY.
WEST_GOAL_XY: tuple[float, float] = (-1.37, 0.0)
EAST_GOAL_XY: tuple[float, float] = (1.37, 0.0)

#: Maximum number of separation triples: C(5, 2) pairs times 5 opponents.
_SEP_MAX = 50
_PAIR_I, _PAIR_J = np.triu_indices(5, k=1)  # the 10 pairs i < j, in lexicographic order
_BLOCK = 1024  # ticks per block of the separation test (temporaries of ~1 MB stay in cache)


@dataclass(frozen=True)
class MetricParams:
    """Metric parameters (spec defaults). ``to_dict`` uses the spec's names, without unit suffix."""

    ball_vicinity_radius_m: float = 0.30
    goal_vicinity_radius_m: float = 0.50
    possession_radius_m: float = 0.10
    field_area_m2: float = 2.74 * 1.525

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"MetricParams.{name} must be a finite number > 0, got {value!r}")

    def to_dict(self) -> dict[str, float]:
        """``{"ball_vicinity_radius": 0.3, "goal_vicinity_radius": 0.5, "possession_radius": 0.1,
        "field_area": 4.1785}``: the spec's parameter names, metres / square metres, as floats."""
        return {_DICT_KEY[name]: float(value) for name, value in asdict(self).items()}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> MetricParams:
        """Inverse of ``to_dict``. Values may be numbers or decimal strings (MCAP metadata is
        string-to-string; ``repr(float)`` round-trips exactly). Missing, unknown or bad keys raise
        ``UserError`` naming the key."""
        unknown = sorted(set(d) - set(_FIELD_OF))
        if unknown:
            hint = did_you_mean(unknown[0], _FIELD_OF)
            raise UserError(f"metric parameters: unknown key {cut(repr(unknown[0]))}{hint}")
        kwargs: dict[str, float] = {}
        for key, field in _FIELD_OF.items():
            if key not in d:
                raise UserError(f"metric parameters: missing key {key!r}")
            raw = d[key]
            try:
                if isinstance(raw, bool) or not isinstance(raw, int | float | str):
                    raise ValueError
                value = float(raw)
            except (ValueError, OverflowError):
                raise UserError(f"metric parameters: {key!r} is not a number: {cut(repr(raw))}") from None
            if not (math.isfinite(value) and value > 0):
                raise UserError(f"metric parameters: {key!r} must be finite and > 0, got {cut(repr(raw))}")
            kwargs[field] = value
        return cls(**kwargs)


DEFAULT_PARAMS = MetricParams()

_DICT_KEY = {
    "ball_vicinity_radius_m": "ball_vicinity_radius",
    "goal_vicinity_radius_m": "goal_vicinity_radius",
    "possession_radius_m": "possession_radius",
    "field_area_m2": "field_area",
}
_FIELD_OF = {key: field for field, key in _DICT_KEY.items()}


class Possession(IntEnum):
    """Ball possession state of the perspective team at a tick (spec table); code = int8 value logged."""

    NONE = 0  # neither team has the ball
    BOTH = 1  # both teams have it
    OWN = 2  # own only, and own had it at t-1
    GAINED = 3  # own only, and own did not have it at t-1
    LOST = 4  # opponent only, and own had it at t-1
    OPP = 5  # opponent only, and own did not have it at t-1


#: Metric value of each possession state, indexed by ``Possession`` code.
POSSESSION_VALUES: np.ndarray = np.array([0.0, 0.0, 0.5, 1.0, -1.0, -0.5], dtype=np.float64)
POSSESSION_VALUES.flags.writeable = False


@dataclass(frozen=True, eq=False)
class TeamMetrics:
    """Metrics of T ticks from both perspectives.

    ``west``/``east``: float64 ``(T, 12)`` in ``METRIC_NAMES`` order; ``west_possession``/``east_possession``:
    int8 ``(T,)`` ``Possession`` codes; ``last_has``: (has_west, has_east) at the last tick, the
    ``prev_has`` of the next batch.
    """

    west: np.ndarray
    east: np.ndarray
    west_possession: np.ndarray
    east_possession: np.ndarray
    last_has: tuple[bool, bool]

    def values(self, side: str) -> np.ndarray:
        """The ``(T, 12)`` values of ``side`` ("west" or "east")."""
        return {"west": self.west, "east": self.east}[side]

    def possession(self, side: str) -> np.ndarray:
        """The ``(T,)`` possession codes of ``side`` ("west" or "east")."""
        return {"west": self.west_possession, "east": self.east_possession}[side]


# ---------------------------------------------------------------------------------------- building blocks


def within(points: np.ndarray, centre: np.ndarray, radius_m: float) -> np.ndarray:
    """Mask of ``points (..., N, 2)`` within ``radius_m`` of ``centre (..., 2)``: dx*dx + dy*dy <= r*r."""
    centre = np.asarray(centre, dtype=np.float64)
    dx = points[..., 0] - centre[..., None, 0]
    dy = points[..., 1] - centre[..., None, 1]
    inside: np.ndarray[Any, np.dtype[np.bool_]] = dx * dx + dy * dy <= radius_m * radius_m
    return inside


def _occupancy(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(a - b)/(a + b) from robot counts, 0 where a + b = 0."""
    n = a + b
    return np.where(n > 0, (a - b) / np.maximum(n, 1), 0.0)


def vicinity_occupancy(own: np.ndarray, opp: np.ndarray, point: np.ndarray, *, radius_m: float) -> np.ndarray:
    """VO: (a - b)/(a + b) with a, b the own/opp robots within ``radius_m`` of ``point``; 0 when a + b = 0."""
    return _occupancy(within(own, point, radius_m).sum(axis=-1), within(opp, point, radius_m).sum(axis=-1))


def _orient(  # noqa: PLR0917 - a numpy kernel over coordinate arrays, called with points unpacked (*p)
    ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, cx: np.ndarray, cy: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """orient(a, b, c) as the masks (> 0, < 0) of (b.x - a.x)*(c.y - a.y) - (b.y - a.y)*(c.x - a.x),
    computed exactly as the spec writes it; neither mask set means 0."""
    c = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return c > 0, c < 0


def _in_box(  # noqa: PLR0917 - a numpy kernel over coordinate arrays, called with points unpacked (*p)
    qx: np.ndarray, qy: np.ndarray, ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray
) -> np.ndarray:
    """Point q lies in the closed bounding box of segment a-b."""
    inside: np.ndarray[Any, np.dtype[np.bool_]] = (
        (np.minimum(ax, bx) <= qx)
        & (qx <= np.maximum(ax, bx))
        & (np.minimum(ay, by) <= qy)
        & (qy <= np.maximum(ay, by))
    )
    return inside


def _separation_hits_players_first(  # noqa: PLR0917 - a numpy kernel over coordinate arrays
    ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, ox: np.ndarray, oy: np.ndarray
) -> np.ndarray:
    """``separation_hits`` in the internal layout: ``ax, ay, bx, by`` ``(5, *batch)``, ``ox, oy`` ``batch``
    (broadcastable); returns ``(10, 5, *batch)``. The batch (ticks) is last so numpy's inner loops are long;
    each term is computed at the smallest shape it depends on, then broadcast or gathered per pair."""
    # d1/d2 = orient(p3, p4, p1/p2) with p3 = B_k, p4 = obj: once per (i, k), then gathered per pair.
    p_ik = ax[:, None], ay[:, None]  # A_i as (5i, 1, ...)
    q_k = bx[None, :], by[None, :]  # B_k as (1, 5k, ...)
    pos_ik, neg_ik = _orient(*q_k, ox, oy, *p_ik)  # (5i, 5k, ...)
    touch_ik = ~(pos_ik | neg_ik) & _in_box(*p_ik, *q_k, ox, oy)  # d = 0 and A_i in the box of B_k-obj
    p1 = ax[_PAIR_I, None], ay[_PAIR_I, None]  # (10, 1, ...)
    p2 = ax[_PAIR_J, None], ay[_PAIR_J, None]
    pos1, neg1 = pos_ik[_PAIR_I], neg_ik[_PAIR_I]  # (10, 5, ...)
    pos2, neg2 = pos_ik[_PAIR_J], neg_ik[_PAIR_J]
    pos3, neg3 = _orient(*p1, *p2, *q_k)  # (10, 5, ...)
    pos4, neg4 = _orient(*p1, *p2, ox, oy)  # (10, 1, ...)
    touch3 = ~(pos3 | neg3) & _in_box(*q_k, *p1, *p2)
    touch4 = ~(pos4 | neg4) & _in_box(ox, oy, *p1, *p2)
    proper = ((pos1 & neg2) | (neg1 & pos2)) & ((pos3 & neg4) | (neg3 & pos4))
    hits: np.ndarray[Any, np.dtype[np.bool_]] = proper | touch_ik[_PAIR_I] | touch_ik[_PAIR_J] | touch3 | touch4
    return hits


def _separation_blocks(  # noqa: PLR0917 - a numpy kernel over coordinate arrays
    ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, ox: np.ndarray, oy: np.ndarray, *, count: bool
) -> np.ndarray:
    """``_separation_hits_players_first`` over blocks of ``_BLOCK`` along the last (tick) axis, so the
    temporaries stay in cache; ``count`` sums the hits per batch element instead of returning them."""
    n = np.broadcast_shapes(ax.shape[1:], bx.shape[1:], np.shape(ox), np.shape(oy))[-1]
    out = []
    for lo in range(0, max(n, 1), _BLOCK):
        sl = (Ellipsis, slice(lo, lo + _BLOCK))
        hits = _separation_hits_players_first(ax[sl], ay[sl], bx[sl], by[sl], ox[sl], oy[sl])
        out.append(hits.sum(axis=(0, 1)) if count else hits)
    return np.concatenate(out, axis=-1)


def separation_hits(team_a: np.ndarray, team_b: np.ndarray, obj: np.ndarray) -> np.ndarray:
    """Hit mask ``(..., 10, 5)``: pair p = (i, j), i < j, of A (``np.triu_indices(5, 1)`` order) against
    opponent k of B: the closed segment A_i-A_j intersects the closed segment B_k-obj (spec predicate, no
    epsilon). ``team_a``, ``team_b`` ``(..., 5, 2)``, ``obj`` ``(..., 2)``; leading axes broadcast."""
    a = np.asarray(team_a, dtype=np.float64)
    b = np.asarray(team_b, dtype=np.float64)
    o = np.asarray(obj, dtype=np.float64)
    lead = np.broadcast_shapes(a.shape[:-2], b.shape[:-2], o.shape[:-1])
    # Players and x/y first, the flattened batch last and contiguous: (5, 2, N) and (2, N).
    a = np.ascontiguousarray(np.broadcast_to(a, (*lead, 5, 2)).reshape(-1, 5, 2).transpose(1, 2, 0))
    b = np.ascontiguousarray(np.broadcast_to(b, (*lead, 5, 2)).reshape(-1, 5, 2).transpose(1, 2, 0))
    o = np.ascontiguousarray(np.broadcast_to(o, (*lead, 2)).reshape(-1, 2).T)
    hits = _separation_blocks(a[:, 0], a[:, 1], b[:, 0], b[:, 1], o[0], o[1], count=False)  # (10, 5, N)
    return hits.transpose(2, 0, 1).reshape(*lead, 10, 5)


def pairwise_separation(team_a: np.ndarray, team_b: np.ndarray, obj: np.ndarray) -> np.ndarray:
    """SEP(obj; A, B) in [0, 1]: the fraction of the 50 triples ({i, j}, k) whose segments intersect."""
    # numpy types a sum over axes as Any
    fraction: np.ndarray[Any, np.dtype[np.float64]] = separation_hits(team_a, team_b, obj).sum(axis=(-2, -1)) / _SEP_MAX
    return fraction


def _cross(  # noqa: PLR0917 - a numpy kernel over coordinate arrays, called with points unpacked (*p)
    ox: np.ndarray, oy: np.ndarray, ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray
) -> np.ndarray:
    """Monotone-chain turn test: (a - o) x (b - o)."""
    turn: np.ndarray[Any, np.dtype[np.float64]] = (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)
    return turn


def _half_hull(
    x: np.ndarray, y: np.ndarray, keep: np.ndarray, *, order: range
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One monotone-chain pass over sorted points ``x, y (N, M)`` (M point sets of N, batch last) in
    ``order``, skipping points where ``keep`` is false, popping while cross <= 0. Returns the stack
    coordinates ``sx, sy (N, M)`` and the stack lengths ``(M,)``. Loops only over the N points and their
    pops; the stacks are addressed by flat index ``slot * M + column``."""
    n, m = x.shape
    cols = np.arange(m)
    sx = np.zeros(n * m)
    sy = np.zeros(n * m)
    length = np.zeros(m, dtype=np.intp)
    for q in order:
        px, py = x[q], y[q]
        popping = keep[q] & (length >= 2)
        while popping.any():
            i_o = np.maximum(length - 2, 0) * m + cols
            i_a = np.maximum(length - 1, 0) * m + cols
            cr = _cross(sx[i_o], sy[i_o], sx[i_a], sy[i_a], px, py)
            popping &= cr <= 0
            length -= popping
            popping &= length >= 2
        # Writing the slot above the top is harmless where the point is skipped: that slot is dead.
        slot = np.minimum(length, n - 1) * m + cols
        sx[slot] = np.where(keep[q], px, sx[slot])
        sy[slot] = np.where(keep[q], py, sy[slot])
        length += keep[q]
    return sx.reshape(n, m), sy.reshape(n, m), length


def convex_hull_area_m2(team: np.ndarray) -> np.ndarray:
    """Area of the convex hull of ``team (..., N, 2)`` points, in m^2, shape ``(...)``.

    Andrew's monotone chain on the distinct points sorted by (x, y), popping while the cross product is
    <= 0, then |shoelace| / 2 over lower[:-1] + upper[:-1]; fewer than 3 hull vertices give 0. Same
    operations in the same order as the plain per-set algorithm, vectorised over the sets.
    """
    pts = np.asarray(team, dtype=np.float64)
    lead, n = pts.shape[:-2], pts.shape[-2]
    flat = pts.reshape(-1, n, 2)
    m = flat.shape[0]
    x0 = np.ascontiguousarray(flat[..., 0].T)  # (N, M): batch last
    y0 = np.ascontiguousarray(flat[..., 1].T)
    order = np.lexsort((y0, x0), axis=0)
    x = np.take_along_axis(x0, order, axis=0)
    y = np.take_along_axis(y0, order, axis=0)
    keep = np.ones((n, m), dtype=bool)
    keep[1:] = (x[1:] != x[:-1]) | (y[1:] != y[:-1])
    lx, ly, n_low = _half_hull(x, y, keep, order=range(n))
    ux, uy, n_up = _half_hull(x, y, keep, order=range(n - 1, -1, -1))
    n_low1 = np.maximum(n_low - 1, 0)
    h = n_low1 + np.maximum(n_up - 1, 0)  # hull = lower[:-1] + upper[:-1], h vertices
    both_x = np.concatenate([lx, ux]).ravel()  # slots 0..N-1 lower, N..2N-1 upper, flat slot * M + column
    both_y = np.concatenate([ly, uy]).ravel()
    cols = np.arange(m)

    def slot(q: np.ndarray) -> np.ndarray:
        """Flat index of hull vertex q (0 <= q < h) in the two stacks."""
        s = np.where(q < n_low1, q, n + q - n_low1)
        return np.clip(s, 0, 2 * n - 1) * m + cols

    twice = np.zeros(m)
    for q in range(int(h.max(initial=0))):
        here = slot(np.full(m, q))
        nxt = slot(np.where(q + 1 < h, q + 1, 0))
        term = both_x[here] * both_y[nxt] - both_x[nxt] * both_y[here]
        twice = np.where(q < h, twice + term, twice)
    area = np.where(h >= 3, np.abs(twice) / 2, 0.0)
    return area.reshape(lead)


def _stream_hulls(teams: np.ndarray) -> np.ndarray:
    """``convex_hull_area_m2`` of ``teams (K, S, T, N, 2)`` (K teams, S streams of T ticks), flattened to
    ``(K, S * T)``, computed once for a stream whose team stands exactly where stream 0's does (a learner's
    counterfactual moves its own team only): each set's area is its own, whatever the batch."""
    k, n_streams, t = teams.shape[:3]
    blocks = [(team, s) for team in range(k) for s in range(n_streams)]
    first = {
        (team, s): (team, 0) if s > 0 and np.array_equal(teams[team, s], teams[team, 0]) else (team, s)
        for team, s in blocks
    }
    distinct = [b for b in blocks if first[b] == b]
    areas = convex_hull_area_m2(np.stack([teams[b] for b in distinct]))  # (len(distinct), T)
    row = {b: i for i, b in enumerate(distinct)}
    out = np.stack([areas[row[first[b]]] for b in blocks])  # (K * S, T)
    return out.reshape(k, n_streams * t)


def has_ball(team: np.ndarray, ball: np.ndarray, radius_m: float) -> np.ndarray:
    """``(T,)`` bool: some robot of ``team (T, 5, 2)`` within ``radius_m`` of ``ball (T, 2)``."""
    return np.asarray(within(team, ball, radius_m).any(axis=-1))


def possession_states(has_own: np.ndarray, has_opp: np.ndarray, *, prev_own: bool = False) -> np.ndarray:
    """``(T,)`` int8 ``Possession`` codes from has_own/has_opp per tick; ``prev_own`` = has_own at t = -1."""
    own = np.asarray(has_own, dtype=bool)
    opp = np.asarray(has_opp, dtype=bool)
    before = np.empty_like(own)
    if own.size:
        before[0] = prev_own
        before[1:] = own[:-1]
    codes = np.full(own.shape, Possession.NONE, dtype=np.int8)
    codes[own & opp] = Possession.BOTH
    codes[own & ~opp & before] = Possession.OWN
    codes[own & ~opp & ~before] = Possession.GAINED
    codes[~own & opp & before] = Possession.LOST
    codes[~own & opp & ~before] = Possession.OPP
    return codes


# -------------------------------------------------------------------------------------------- all metrics


def _check(name: str, arr: np.ndarray, *, shape: tuple[int, ...], spelled: str) -> None:
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {spelled} with T = len(ball_xy), got {arr.shape}")


def compute_metrics(
    west_xy: np.ndarray,
    east_xy: np.ndarray,
    ball_xy: np.ndarray,
    *,
    params: MetricParams = DEFAULT_PARAMS,
    prev_has: tuple[bool, bool] = (False, False),
) -> TeamMetrics:
    """All twelve metrics, both perspectives, for T ticks.

    ``west_xy``, ``east_xy``: ``(T, 5, 2)``; ``ball_xy``: ``(T, 2)``. ``prev_has`` = (has_west, has_east)
    at the tick before the first one (False, False at tick 0 of a game); pass the previous result's
    ``last_has`` to continue a game batch by batch.
    """
    w = np.asarray(west_xy, dtype=np.float64)
    e = np.asarray(east_xy, dtype=np.float64)
    ball = np.asarray(ball_xy, dtype=np.float64)
    t = ball.shape[0] if ball.ndim == 2 else -1
    _check("ball_xy", ball, shape=(max(t, 0), 2), spelled="(T, 2)")
    _check("west_xy", w, shape=(t, 5, 2), spelled="(T, 5, 2)")
    _check("east_xy", e, shape=(t, 5, 2), spelled="(T, 5, 2)")
    return compute_metrics_streams(w[None], e[None], ball[None], params=params, prev_has=[prev_has])[0]


def compute_metrics_streams(
    west_xy: np.ndarray,
    east_xy: np.ndarray,
    ball_xy: np.ndarray,
    *,
    params: MetricParams = DEFAULT_PARAMS,
    prev_has: Sequence[tuple[bool, bool]] | None = None,
) -> list[TeamMetrics]:
    """``compute_metrics`` of S streams of T ticks in one call, each stream bit for bit its own
    ``compute_metrics``: ``west_xy``, ``east_xy`` ``(S, T, 5, 2)``, ``ball_xy`` ``(S, T, 2)``, ``prev_has`` one
    pair a stream. Every metric but possession is a function of its tick alone, so the S x T ticks are
    computed as one long batch (numpy's fixed cost paid once); possession runs along each stream. What a
    learner's difference credit uses for its team and counterfactual games."""
    w = np.asarray(west_xy, dtype=np.float64)
    e = np.asarray(east_xy, dtype=np.float64)
    ball_s = np.asarray(ball_xy, dtype=np.float64)
    n_streams, t = ball_s.shape[:2]
    prev = list(prev_has) if prev_has is not None else [(False, False)] * n_streams
    if w.shape != (n_streams, t, 5, 2) or e.shape != w.shape or len(prev) != n_streams:
        raise ValueError(f"streams must be (S, T, 5, 2) teams, (S, T, 2) balls and S prev_has, got {w.shape}")
    n = n_streams * t
    w, e, ball = w.reshape(n, 5, 2), e.reshape(n, 5, 2), ball_s.reshape(n, 2)
    goal_w = np.array(WEST_GOAL_XY)
    goal_e = np.array(EAST_GOAL_XY)

    # Occupancy: the same counts serve both perspectives.
    def counts(point: np.ndarray, r: float) -> tuple[np.ndarray, np.ndarray]:
        return within(w, point, r).sum(axis=-1), within(e, point, r).sum(axis=-1)

    ball_w, ball_e = counts(ball, params.ball_vicinity_radius_m)
    gw_w, gw_e = counts(goal_w, params.goal_vicinity_radius_m)
    ge_w, ge_e = counts(goal_e, params.goal_vicinity_radius_m)

    # Separation: A in (west, east) x obj in (ball, west goal, east goal), B the other team, in one call,
    # laid out (player, [A side, obj,] tick) so that the tick axis is the long inner one.
    xy = np.ascontiguousarray(np.stack([w, e, w]).transpose(3, 2, 0, 1))  # (x/y, player, west/east/west, N)
    ax, ay = xy[0, :, 0:2, None], xy[1, :, 0:2, None]  # (5, 2, 1, N): A = west, east
    bx, by = xy[0, :, 1:3, None], xy[1, :, 1:3, None]  # B = east, west
    ox = np.stack([ball[:, 0], np.full(n, goal_w[0]), np.full(n, goal_e[0])])  # (3, N)
    oy = np.stack([ball[:, 1], np.full(n, goal_w[1]), np.full(n, goal_e[1])])
    sep = _separation_blocks(ax, ay, bx, by, ox, oy, count=True) / _SEP_MAX  # (2, 3, N)
    sw, se = sep[0].T, sep[1].T  # A = west / A = east: (N, 3) with columns ball, west goal, east goal

    hull_w, hull_e = _stream_hulls(np.stack([w, e]).reshape(2, n_streams, t, 5, 2)) / params.field_area_m2

    has_w = has_ball(w, ball, params.possession_radius_m).reshape(n_streams, t)
    has_e = has_ball(e, ball, params.possession_radius_m).reshape(n_streams, t)
    # Every column but possession (the last) is per tick: built once for all the streams' rows.
    no_possession = np.zeros(n)
    west_all = np.column_stack(
        [
            _occupancy(ball_w, ball_e),
            _occupancy(gw_w, gw_e),
            _occupancy(ge_w, ge_e),
            sw[:, 0],
            se[:, 0],
            sw[:, 1],
            se[:, 1],
            sw[:, 2],
            se[:, 2],
            hull_w,
            hull_e,
            no_possession,
        ]
    )
    east_all = np.column_stack(
        [
            _occupancy(ball_e, ball_w),
            _occupancy(ge_e, ge_w),
            _occupancy(gw_e, gw_w),
            se[:, 0],
            sw[:, 0],
            se[:, 2],
            sw[:, 2],
            se[:, 1],
            sw[:, 1],
            hull_e,
            hull_w,
            no_possession,
        ]
    )
    out = []
    for k in range(n_streams):
        poss_w = possession_states(has_w[k], has_e[k], prev_own=bool(prev[k][0]))
        poss_e = possession_states(has_e[k], has_w[k], prev_own=bool(prev[k][1]))
        rows = slice(k * t, (k + 1) * t)
        west_all[rows, -1] = POSSESSION_VALUES[poss_w]
        east_all[rows, -1] = POSSESSION_VALUES[poss_e]
        last = (bool(has_w[k, -1]), bool(has_e[k, -1])) if t > 0 else (bool(prev[k][0]), bool(prev[k][1]))
        out.append(
            TeamMetrics(
                west=west_all[rows].reshape(t, N_METRICS),
                east=east_all[rows].reshape(t, N_METRICS),
                west_possession=poss_w,
                east_possession=poss_e,
                last_has=last,
            )
        )
    return out
