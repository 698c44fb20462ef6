"""A game as the view reads it: every channel of a log as arrays (:class:`GameData`), read by :func:`open_log`.

This module reads logs through ``recorder`` and knows nothing of the simulator's code: the field geometry comes
from the log's config (``config["sim"]``), with the SoccerBots defaults for keys a log does not have.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import recorder
from analysis.view.field import FieldGeometry
from recorder.arrays import ActionArrays, Event, MetricArrays, RewardArrays, StateArrays
from recorder.schema import SIDES
from soccerlog.infra.errors import UserError
from soccerlog.logs.kinds import require_game
from soccerlog.scoring.metrics import DEFAULT_PARAMS, MetricParams
from soccerlog.sim.config import SimConfig

__all__ = ["GameData", "open_log"]

_DEFAULT_TICK_S = SimConfig().tick_s  # the simulator's tick, for a log whose config does not give one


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
            object.__setattr__(self, "tick_ns", round(float(self.game.get("tick_s", _DEFAULT_TICK_S)) * 1e9))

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
