"""Tabular Q-learning over decisions: the settings, the tables, the epsilon-greedy choice and the update.

A *decision* is one learner choosing an action in a state at a tick; it lasts until that learner's next
decision (``n`` ticks, ``n <= decision_ticks``). Its reward is the discounted sum of the per-tick rewards
over those ticks, ``R = sum_j gamma**(j / D) * r(k + j)`` (``D = decision_ticks``, ``gamma`` = ``discount``
per decision), and its update bootstraps from the next decision's state with ``gamma**(n / D)``:

    Q[s, a] += alpha * (R - b + gamma**(n / D) * max_a' Q[s', a'] - Q[s, a])

where ``b`` is the learner's running mean of its decision rewards when ``centre_rewards`` is on (rewards
centred on it, so that an action tried once does not lock in because every reward is positive; a
feasibility prototype found that, and the mean's update ``b += baseline_rate * (R - b)`` follows the
update). The last decision of a game has no successor: no bootstrap.

With ``n_step = n > 1`` (not the paper's) the target of a decision is an n-step return: its own and the
next ``n - 1`` decisions' centred rewards, each discounted by the ticks before it, plus the bootstrap from
the state after the n-th, ``gamma**(m / D) max_a' Q[s_{t+n}, a']`` (``m`` the ticks the n decisions span);
the game's end truncates it (no bootstrap). ``n_step = 0`` is the Monte-Carlo return, to the game's end.
A decision's update then waits for the n - 1 decisions after it (``PendingReturns``, carried across
batches by the learning team and flushed at the game's end).

With ``decision_timing = "events"`` (not the paper's) the learners decide one by one, when their own
decision ends (``learn/team.py``): the ball player's at its kick, when another robot takes the ball, at a
goal or after ``ball_cap_ticks``; the others' after ``decision_ticks`` or when the ball player changes. A
decision then lasts up to ``max_decision_ticks`` ticks, and the same formulas discount it by its ticks
(``gamma`` stays the discount per ``decision_ticks`` ticks).

``apply_updates`` is the one update function: the learning team calls it when a batch of ticks closes,
``learn_offline`` calls it on decisions read from logs; the same decisions in the same order give the
same tables bit for bit.
"""

from __future__ import annotations

import json
import math
from collections import deque
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any, Literal

import numpy as np

from soccerlog.infra.errors import UserError, cut, did_you_mean
from soccerlog.learn.actions import N_ACTIONS
from soccerlog.learn.state import N_STATES, STATE_ENCODINGS, StateEncoding, project_states
from soccerlog.play.game import MAX_GAME_SECONDS
from soccerlog.scoring.reward import SHAPINGS, RewardVariant, Shaping

Credit = Literal["team", "difference"]
CREDITS: tuple[str, ...] = ("team", "difference")
GoalCredit = Literal["team", "scorer"]
GOAL_CREDITS: tuple[str, ...] = ("team", "scorer")
ProgressCredit = Literal["team", "ball"]
PROGRESS_CREDITS: tuple[str, ...] = ("team", "ball")
DecisionTiming = Literal["clock", "events"]
DECISION_TIMINGS: tuple[str, ...] = ("clock", "events")
N_LEARNERS = 4  # players 1..4; player 0 is the hand-coded goalie
#: The longest decision: the ticks of the longest game (one simulated day of 50-ms ticks). A decision's
#: discount weights are an array of its length, so a longer one would only cost memory and time.
MAX_DECISION_TICKS = round(MAX_GAME_SECONDS / 0.05)
_DEFAULT_BALL_CAP_TICKS = 100
#: The boolean settings' words for ``--set`` (any case); anything else is refused.
_BOOLEAN_WORDS = {"true": True, "false": False}


@dataclass(frozen=True, kw_only=True)
class LearnerSettings:
    """Every setting of the learner, stored in the config of every log it plays in.

    >>> LearnerSettings().epsilon_at(0), round(LearnerSettings().epsilon_at(12000), 12)
    (0.3, 0.05)
    """

    decision_ticks: int = 10  # a decision every 0.5 s (and at once after a goal's kick-off placement)
    learning_rate: float = 0.1  # alpha
    discount: float = 0.9  # gamma, per decision_ticks ticks
    epsilon_start: float = 0.3  # exploration at the start of training ...
    epsilon_end: float = 0.05  # ... falling linearly to this ...
    epsilon_decay_s: float = 600.0  # ... over this much simulated training time, then constant
    centre_rewards: bool = True  # subtract the learner's running mean decision reward
    baseline_rate: float = 0.01  # step of that running mean
    shared_table: bool = False  # one table for the four learners instead of one each
    credit: Credit = "team"  # "team": the paper's team reward; "difference": see learn/credit.py
    initial_q: float = 0.0
    # The reward variants of docs/learning.md (learn/credit.py); the defaults are the paper's reward.
    goal_weight: float = 1.0  # a goal is worth +-goal_weight (the paper's +-1)
    goal_credit: GoalCredit = "team"  # "scorer": a goal for goes to the last learner to touch the ball before it
    # "ball": the ballProgress term of weights over the extended metric set goes only to the learner that last
    # touched the ball (learn/credit.py; docs/learning.md "Metrics past the twelve")
    progress_credit: ProgressCredit = "team"
    shaping: Shaping = "immediate"  # "potential": the weighted metrics as a potential, F = g Phi(s') - Phi(s)
    # with shaping potential, g per tick: 0 (the default) the learner's own discount per tick; 1 the undiscounted
    # difference Phi(s') - Phi(s) (VMAS's progress reward; `record`/`rescore --shaping-discount`)
    shaping_discount: float = 0.0
    state_encoding: StateEncoding = "full"  # "region", "region_ball": coarser projections of the full state
    n_step: int = 1  # decisions in a Q-target's return before its bootstrap (1: the paper's); 0: to the game's end
    # "clock": all four decide every decision_ticks (the paper's); "events": each when its decision ends (learn/team.py)
    decision_timing: DecisionTiming = "clock"
    ball_cap_ticks: int = _DEFAULT_BALL_CAP_TICKS  # with "events": the longest decision of the ball player (5 s)

    def __post_init__(self) -> None:
        def bad(name: str, why: str) -> UserError:
            return UserError(f"learner setting {name}: {why}, got {cut(repr(getattr(self, name)))}")

        if (
            isinstance(self.decision_ticks, bool)
            or not isinstance(self.decision_ticks, int)
            or not 1 <= self.decision_ticks <= MAX_DECISION_TICKS
        ):
            raise bad("decision_ticks", f"must be an integer in 1..{MAX_DECISION_TICKS} (the longest game's ticks)")
        if self.decision_timing not in DECISION_TIMINGS:
            raise bad("decision_timing", f"must be one of {', '.join(DECISION_TIMINGS)}")
        if (
            isinstance(self.ball_cap_ticks, bool)
            or not isinstance(self.ball_cap_ticks, int)
            or not 1 <= self.ball_cap_ticks <= MAX_DECISION_TICKS
        ):
            raise bad("ball_cap_ticks", f"must be an integer in 1..{MAX_DECISION_TICKS} (the longest game's ticks)")
        if self.decision_timing == "clock" and self.ball_cap_ticks != _DEFAULT_BALL_CAP_TICKS:
            raise bad("ball_cap_ticks", "applies only with decision_timing events")
        if isinstance(self.n_step, bool) or not isinstance(self.n_step, int) or self.n_step < 0:
            raise bad("n_step", "must be an integer >= 0 (1: one-step Q-learning, 0: to the game's end)")
        for name in ("learning_rate", "discount", "epsilon_start", "epsilon_end", "baseline_rate"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and 0.0 <= value <= 1.0):
                raise bad(name, "must be a number in [0, 1]")
        if not (isinstance(self.epsilon_decay_s, int | float) and math.isfinite(self.epsilon_decay_s)):
            raise bad("epsilon_decay_s", "must be a finite number")
        if self.epsilon_decay_s < 0:
            raise bad("epsilon_decay_s", "must be >= 0")
        if self.credit not in CREDITS:
            raise bad("credit", f"must be one of {', '.join(CREDITS)}")
        if not (isinstance(self.initial_q, int | float) and math.isfinite(self.initial_q)):
            raise bad("initial_q", "must be a finite number")
        if not (
            isinstance(self.goal_weight, int | float)
            and not isinstance(self.goal_weight, bool)
            and math.isfinite(self.goal_weight)
            and 0.0 <= self.goal_weight <= 1e6
        ):
            raise bad("goal_weight", "must be a number in [0, 1e6]")
        if self.shaping == "potential" and self.discount == 0.0:
            raise bad("discount", "must be > 0 with shaping potential")
        sd = self.shaping_discount
        if isinstance(sd, bool) or not isinstance(sd, int | float) or not (math.isfinite(sd) and 0.0 <= sd <= 1.0):
            raise bad("shaping_discount", "must be a number in [0, 1] (0: the learner's discount per tick)")
        if sd != 0.0 and self.shaping != "potential":
            raise bad("shaping_discount", "applies only with shaping potential")
        for name, allowed in (
            ("goal_credit", GOAL_CREDITS),
            ("progress_credit", PROGRESS_CREDITS),
            ("shaping", SHAPINGS),
            ("state_encoding", STATE_ENCODINGS),
        ):
            if getattr(self, name) not in allowed:
                raise bad(name, f"must be one of {', '.join(allowed)}")
        for name in _BOOLEAN_FIELDS:
            if not isinstance(getattr(self, name), bool):
                raise bad(name, "must be true or false")

    def check_game_ticks(self, ticks: int, what: str) -> None:
        """A UserError when a decision would outlast a training game of `ticks` ticks (`what` names the
        option that sets its length, e.g. ``--seconds``): its return would be cut by the game's end.

        >>> LearnerSettings(decision_ticks=200).check_game_ticks(100, "--seconds 5")
        Traceback (most recent call last):
        ...
        soccerlog.infra.errors.UserError: learner setting decision_ticks 200 is longer than the game (--seconds ...
        """
        if self.decision_ticks > ticks:
            raise UserError(
                f"learner setting decision_ticks {self.decision_ticks} is longer than the game ({what}: {ticks} ticks)"
            )

    @property
    def max_decision_ticks(self) -> int:
        """The longest a decision lasts: ``decision_ticks``, or with event timing the longer of it and the
        ball player's cap.

        >>> LearnerSettings(decision_timing="events", ball_cap_ticks=60).max_decision_ticks
        60
        """
        if self.decision_timing == "clock":
            return self.decision_ticks
        return max(self.decision_ticks, self.ball_cap_ticks)

    @property
    def n_tables(self) -> int:
        return 1 if self.shared_table else N_LEARNERS

    def epsilon_at(self, tick: int, tick_s: float = 0.05) -> float:
        """Exploration rate of a decision at `tick` of training (linear decay, then constant)."""
        decay_ticks = self.epsilon_decay_s / tick_s
        if decay_ticks <= 0:
            return self.epsilon_end
        f = min(1.0, tick / decay_ticks)
        return self.epsilon_start + (self.epsilon_end - self.epsilon_start) * f

    @property
    def tick_discount(self) -> float:
        """The discount per tick, ``discount ** (1 / decision_ticks)`` (potential shaping uses it)."""
        return float(self.discount ** (1.0 / self.decision_ticks))

    @property
    def variant(self) -> RewardVariant:
        """The team reward's form these settings give (goal weight; shaping with the discount per tick, which
        only a potential uses)."""
        potential = self.shaping == "potential"
        gamma = (self.shaping_discount or self.tick_discount) if potential else 1.0
        return RewardVariant(self.goal_weight, self.shaping, gamma)

    def discounts(self, n: int) -> np.ndarray:
        """``gamma**(j / D)`` for j = 0..n: the weights of a decision's n ticks and, last, its bootstrap."""
        return self.discount ** (np.arange(n + 1) / self.decision_ticks)

    def to_dict(self) -> dict[str, Any]:
        """Every setting; the reward-variant settings only where they differ from the paper's reward, so a
        log of the paper's learner is byte for byte what it was before they existed."""
        d = asdict(self)
        for name in _VARIANT_FIELDS:
            if d[name] == _PAPER_VARIANT[name]:
                del d[name]
        return d

    def assignments(self, *, leave_out: Sequence[str] = ()) -> tuple[str, ...]:
        """``NAME=VALUE`` for every setting that differs from the defaults (``changed`` takes them back).

        >>> LearnerSettings(goal_weight=100.0, credit="difference").assignments(leave_out=["credit"])
        ('goal_weight=100.0',)
        """
        d = LearnerSettings()
        return tuple(
            f"{f.name}={json.dumps(getattr(self, f.name))}"
            for f in fields(self)
            if f.name not in leave_out and getattr(self, f.name) != getattr(d, f.name)
        )

    def check_continues(self, start: LearnerSettings) -> None:
        """A UserError when tables trained under `start` cannot go on learning under these settings: their
        layout (``shared_table``: how many tables; ``state_encoding``: what a row means) must not change.
        ``train --continue`` and ``learn --start`` both ask this."""
        for name in ("shared_table", "state_encoding"):
            mine, theirs = getattr(self, name), getattr(start, name)
            if mine != theirs:
                raise UserError(
                    f"{name} {mine!r}: the policy to continue has {name} {theirs!r}, and its tables cannot change "
                    "their layout (a table of one state encoding read as another would mix two encodings); "
                    "train a fresh policy instead"
                )

    def changed(self, assignments: Sequence[str]) -> LearnerSettings:
        """These settings with ``NAME=VALUE`` assignments applied (the CLI's ``--set``); values are JSON
        (``0.05``) or bare words (``difference``); a boolean setting takes ``true`` or ``false`` in any case
        and nothing else. A bad name (with a "did you mean") or value is a UserError.

        >>> LearnerSettings().changed(["learning_rate=0.05", "credit=difference"]).learning_rate
        0.05
        >>> LearnerSettings().changed(["shared_table=False"]).shared_table
        False
        """
        known = sorted(f.name for f in fields(self))
        new: dict[str, Any] = {}
        for item in assignments:
            name, sep, text = item.partition("=")
            name = name.strip().replace("-", "_")
            if not sep or not name:
                raise UserError(f"--set {cut(repr(item))}: expected NAME=VALUE")
            if name not in known:
                raise UserError(f"--set {cut(repr(name))}: unknown learner setting{did_you_mean(name, known)}")
            text = text.strip()
            value: Any
            if name in _BOOLEAN_FIELDS:
                if text.lower() not in _BOOLEAN_WORDS:
                    raise UserError(f"--set {name}: must be true or false, got {cut(repr(text))}")
                value = _BOOLEAN_WORDS[text.lower()]
            else:
                try:
                    value = json.loads(text)
                except ValueError:  # a bare word, or a number too long for int() (past 4300 digits)
                    value = text
                default = getattr(self, name)
                if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
                    try:
                        value = float(value)
                    except OverflowError:
                        value = math.inf
            new[name] = value
        return replace(self, **new)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> LearnerSettings:
        """Settings from ``to_dict`` output; unknown keys are a UserError naming them, missing keys default."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            hint = did_you_mean(unknown[0], sorted(known))
            raise UserError(f"learner settings: unknown key {cut(repr(unknown[0]))}{hint}")
        return cls(**d)


_BOOLEAN_FIELDS = tuple(f.name for f in fields(LearnerSettings) if isinstance(f.default, bool))
#: Left out of ``to_dict`` at their defaults (so a paper log's config is what it was before they existed).
_VARIANT_FIELDS = (
    "goal_weight",
    "goal_credit",
    "progress_credit",
    "shaping",
    "shaping_discount",
    "state_encoding",
    "n_step",
    "decision_timing",
    "ball_cap_ticks",
)
_PAPER_VARIANT = {f.name: f.default for f in fields(LearnerSettings) if f.name in _VARIANT_FIELDS}


@dataclass(eq=False)
class QTables:
    """Q-values ``(n_tables, N_STATES, N_ACTIONS)``, visit counts of the same shape and each table's
    running mean reward. Learner ``i`` (player ``i + 1``) uses table ``i`` (or 0 when shared)."""

    q: np.ndarray
    visits: np.ndarray
    baseline: np.ndarray

    @classmethod
    def zeros(cls, settings: LearnerSettings) -> QTables:
        shape = (settings.n_tables, N_STATES, N_ACTIONS)
        return cls(
            np.full(shape, float(settings.initial_q)),
            np.zeros(shape, dtype=np.int64),
            np.zeros(settings.n_tables),
        )

    def copy(self) -> QTables:
        return QTables(self.q.copy(), self.visits.copy(), self.baseline.copy())

    def table_of(self, learner: int) -> int:
        return 0 if self.q.shape[0] == 1 else learner

    def equals(self, other: QTables) -> bool:
        return (
            np.array_equal(self.q, other.q)
            and np.array_equal(self.visits, other.visits)
            and np.array_equal(self.baseline, other.baseline)
        )

    def greedy(self) -> np.ndarray:
        """``(n_tables, N_STATES)`` the greedy action per state (the first on a tie; -1 where never visited)."""
        best = self.q.argmax(axis=-1)
        return np.where(self.visits.sum(axis=-1) > 0, best, -1)


def choose(row: np.ndarray, epsilon: float, rng: np.random.Generator) -> int:
    """Epsilon-greedy over one state's Q-values; ties among the best broken by `rng` too.

    >>> choose(np.array([0.0, 2.0, 1.0, 2.0, 0.0]), 0.0, np.random.default_rng(0)) in (1, 3)
    True
    """
    if epsilon > 0.0 and rng.random() < epsilon:
        return int(rng.integers(N_ACTIONS))
    best = np.flatnonzero(row == row.max())
    return int(best[0]) if best.size == 1 else int(best[rng.integers(best.size)])


def decision_return(rewards: np.ndarray, weights: np.ndarray) -> float:
    """``sum_j weights[j] * rewards[j]``, the same arithmetic online and offline (numpy's sum)."""
    return float((rewards * weights[: rewards.shape[0]]).sum())


@dataclass(eq=False)
class PendingReturns:
    """Each learner's decisions whose n-step return is not yet complete, oldest first, as
    ``(table, state, action, centred reward, ticks)``: with ``n_step != 1`` their updates wait for the
    decisions after them, which a later batch brings. Empty again after a game's last decisions."""

    queues: list[deque[tuple[int, int, int, float, int]]] = field(
        default_factory=lambda: [deque() for _ in range(N_LEARNERS)]
    )

    def __len__(self) -> int:
        return sum(len(q) for q in self.queues)

    def clear(self) -> int:
        """Drop every pending decision (their outcome is lost); returns how many there were."""
        n = len(self)
        for q in self.queues:
            q.clear()
        return n


@dataclass(frozen=True, kw_only=True, eq=False)
class DecisionBatch:
    """Decisions to learn from, in the order of their updates, as parallel arrays (one row a decision).

    learner: 0..3; state, action: the learner's; reward: the decision's discounted reward R; length: its
    ticks n; next_state: the learner's next state, -1 for none (the game ended).
    """

    learner: np.ndarray
    state: np.ndarray
    action: np.ndarray
    reward: np.ndarray
    length: np.ndarray
    next_state: np.ndarray

    def __len__(self) -> int:
        return len(self.state)

    def select(self, index: Any) -> DecisionBatch:
        """The decisions at `index` (a slice, boolean mask or integer array), in that order."""
        return DecisionBatch(**{f.name: getattr(self, f.name)[index] for f in fields(self)})


def apply_updates(
    tables: QTables, settings: LearnerSettings, batch: DecisionBatch, *, pending: PendingReturns | None = None
) -> None:
    """Q-updates of the decisions of `batch` in its order (in place).

    With ``settings.n_step != 1`` the updates of decisions whose return is not complete yet wait in
    `pending` (required then), which the next call (the next batch of the same game) continues; a learner's
    decision without a successor ends its game and applies all of its pending updates.
    """
    if settings.n_step != 1:
        if pending is None:
            raise ValueError("n-step updates need a PendingReturns to carry decisions across calls")
        _apply_n_step(tables, settings, batch, pending=pending)
        return
    learner, action, reward, length = batch.learner, batch.action, batch.reward, batch.length
    state, next_state = batch.state, batch.next_state
    q, visits, base = tables.q, tables.visits, tables.baseline
    alpha, gamma, d = settings.learning_rate, settings.discount, settings.decision_ticks
    rate = settings.baseline_rate if settings.centre_rewards else 0.0
    shared = q.shape[0] == 1
    state = project_states(np.asarray(state), settings.state_encoding)
    next_state = project_states(np.asarray(next_state), settings.state_encoding)
    for i in range(len(state)):
        t = 0 if shared else int(learner[i])
        s, a, r = int(state[i]), int(action[i]), float(reward[i])
        target = r - base[t] if settings.centre_rewards else r
        s2 = int(next_state[i])
        if s2 >= 0:
            target += gamma ** (int(length[i]) / d) * q[t, s2].max()
        q[t, s, a] += alpha * (target - q[t, s, a])
        visits[t, s, a] += 1
        if rate:
            base[t] += rate * (r - base[t])


def _apply_n_step(tables: QTables, settings: LearnerSettings, batch: DecisionBatch, *, pending: PendingReturns) -> None:
    """``apply_updates`` with n-step (or, n_step 0, Monte-Carlo) returns.

    The baseline: each decision's reward is centred on the learner's running mean *as it stood when that
    decision completed* (``R_i - b_i``, then ``b += baseline_rate * (R_i - b)``, exactly the one-step
    rule), and the return sums those centred rewards; the mean is not applied again at the update of the
    decision that opened the window. So the centring of every reward is the same whatever n, and n = 1
    would give the one-step update.
    """
    learner, action, reward, length = batch.learner, batch.action, batch.reward, batch.length
    state, next_state = batch.state, batch.next_state
    q, visits, base = tables.q, tables.visits, tables.baseline
    alpha, gamma, d, n = settings.learning_rate, settings.discount, settings.decision_ticks, settings.n_step
    centre, rate = settings.centre_rewards, settings.baseline_rate if settings.centre_rewards else 0.0
    shared = q.shape[0] == 1
    state = project_states(np.asarray(state), settings.state_encoding)
    next_state = project_states(np.asarray(next_state), settings.state_encoding)

    def update(t: int, s: int, a: int, *, target: float) -> None:
        q[t, s, a] += alpha * (target - q[t, s, a])
        visits[t, s, a] += 1

    for i in range(len(state)):
        j = int(learner[i])
        t = 0 if shared else j
        r = float(reward[i])
        queue = pending.queues[j]
        queue.append((t, int(state[i]), int(action[i]), r - base[t] if centre else r, int(length[i])))
        if rate:
            base[t] += rate * (r - base[t])
        s2 = int(next_state[i])
        if s2 < 0:  # the game's end: every pending return is complete, truncated here
            returns = []
            g = 0.0
            for _, _, _, c, m in reversed(queue):
                g = c + gamma ** (m / d) * g
                returns.append(g)
            for (tt, s, a, _, _), g in zip(queue, reversed(returns), strict=True):
                update(tt, s, a, target=g)
            queue.clear()
        elif n and len(queue) == n:  # the oldest decision's n-step window is complete: bootstrap from s2
            g = float(q[t, s2].max())
            for _, _, _, c, m in reversed(queue):
                g = c + gamma ** (m / d) * g
            tt, s, a, _, _ = queue.popleft()
            update(tt, s, a, target=g)
