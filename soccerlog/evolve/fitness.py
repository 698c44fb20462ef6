"""Fitness of a weight vector, through logs: train a fresh learner under the weights, play evaluation games
with the policy read back from its training log, and read the score rates back from the evaluation logs.

An individual's files live in its generation's folder of the run directory::

    g03/i07-train.mcap                      the training game (its log carries the policy)
    g03/i07-eval-schemademo-west-0.mcap     evaluation game 0 against schemademo, learners west

Seeds come from the run seed, the generation and the index (``individual_seed``): the training game
uses it, evaluation game k uses it + 1 + k. So an individual's games are the same whether it is played
in this process, a worker process or on a Ray cluster, and whether the run was interrupted or not.

An individual whose files are all complete (every log finished, with its game's end, the training log
carrying its policy, and each evaluation log naming that policy's fingerprint) is read back and never
played again; one that a crash left unfinished is played again from the start.
"""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

import recorder
from recorder import open_quietly
from soccerlog.infra.errors import UserError
from soccerlog.infra.limits import check_count, check_unique
from soccerlog.infra.outputs import partial_path
from soccerlog.learn.evaluate import EvalGame, EvalResult, read_result
from soccerlog.learn.games import PolicySpec, play_policy, sequence_paths, train
from soccerlog.learn.policy import Policy, policy_from_log
from soccerlog.learn.presets import LearnerPreset
from soccerlog.learn.qlearning import CREDITS, Credit, LearnerSettings
from soccerlog.logs.folders import generation_dir, refuse_foreign
from soccerlog.scoring.metric_sets import metric_set as metric_set_named
from soccerlog.scoring.reward import Weights
from soccerlog.sim.config import SimConfig
from soccerlog.sim.types import SIDES, Side
from soccerlog.teams import make_team


@dataclass(frozen=True, kw_only=True)
class FitnessSettings:
    """How one weight vector is scored. The defaults are the paper's reading (method.md): one 600-s training
    game against SchemaDemo, then one 200-s evaluation game, the learners west, credit team."""

    train_seconds: float = 600.0
    opponent: str = "schemademo"  # the training opponent
    eval_games: int = 1  # per evaluation opponent and side
    eval_seconds: float = 200.0
    eval_opponents: tuple[str, ...] = ("schemademo",)
    eval_sides: tuple[Side, ...] = ("west",)
    side: Side = "west"  # the learners' side in training
    credit: Credit = "team"
    learner: tuple[str, ...] = ()  # LearnerSettings.changed assignments after credit (--learner-preset, --set)
    train_games: int = 1  # training games of train_seconds in sequence per individual
    metric_set: str = "paper12"  # the metrics the weights are over (docs/learning.md "Metrics past the twelve")

    def __post_init__(self) -> None:
        metric_set_named(self.metric_set)  # an unknown name is a UserError
        for name in ("train_seconds", "eval_seconds"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise UserError(f"--{name.replace('_', '-')} must be a positive number, got {v}")
        for team in (*self.opponents, *self.eval_opponents):
            make_team(team)
        if not self.eval_opponents:
            raise UserError("fitness needs at least one evaluation opponent")
        if any(s not in SIDES for s in (*self.eval_sides, self.side)) or not self.eval_sides:
            raise UserError("sides must be west or east")
        # a repeat would play the same evaluation game twice under one log name
        check_unique("--eval-opponents", self.eval_opponents)
        check_unique("--eval-sides", self.eval_sides)
        check_count("--eval-games", self.eval_games, per=len(self.eval_opponents) * len(self.eval_sides))
        if self.credit not in CREDITS:
            raise UserError(f"credit must be one of {', '.join(CREDITS)}, got {self.credit!r}")
        check_count("--train-games", self.train_games)
        settings = self.learner_settings()  # a bad assignment is a UserError now, not in a worker
        if settings.progress_credit == "ball" and metric_set_named(self.metric_set).is_paper:
            raise UserError(
                "learner setting progress_credit 'ball': needs --metric-set extended (the ballProgress term)"
            )
        settings.check_game_ticks(SimConfig().ticks_for(self.train_seconds), f"--train-seconds {self.train_seconds:g}")

    def learner_settings(self) -> LearnerSettings:
        """The learners' settings: the defaults with this credit, then the ``learner`` assignments."""
        return LearnerSettings(credit=self.credit).changed(list(self.learner))

    def to_dict(self) -> dict[str, Any]:
        """The settings as JSON; ``learner`` and ``train_games`` only when not the paper's (so a run folder's
        settings.json from before they existed still matches)."""
        d = asdict(self)
        d["eval_opponents"], d["eval_sides"] = list(self.eval_opponents), list(self.eval_sides)
        d["learner"] = list(self.learner)
        for name, default in (("learner", []), ("train_games", 1), ("metric_set", "paper12")):
            if d[name] == default:
                del d[name]
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> FitnessSettings:
        d = dict(d)
        d["eval_opponents"], d["eval_sides"] = tuple(d["eval_opponents"]), tuple(d["eval_sides"])
        d["learner"] = tuple(d.get("learner", ()))
        return cls(**d)

    def trained_as(
        self,
        settings: LearnerSettings,
        preset: LearnerPreset,
        *,
        train_games: int | None = None,
        opponent: str | None = None,
    ) -> FitnessSettings:
        """These settings with every individual trained by `settings` (credit and the other assignments) as
        `preset` trains: its training games and opponents unless given (the paper's preset keeps this
        fitness's opponent). ``evolve``/``reproduce --learner-preset`` and the study scripts use it."""
        games = preset.train_games if train_games is None else train_games
        opponent = opponent or (preset.opponent if preset.name != "paper" else self.opponent)
        return replace(
            self,
            credit=settings.credit,
            learner=settings.assignments(leave_out=["credit"]),
            train_games=games,
            opponent=opponent,
        )

    @property
    def opponents(self) -> list[str]:
        """The training opponents, taking turns over the training games (``opponent``: comma-separated)."""
        return [o.strip() for o in self.opponent.split(",") if o.strip()] or [self.opponent]

    @property
    def games_per_individual(self) -> int:
        return self.train_games + self.eval_games * len(self.eval_opponents) * len(self.eval_sides)


#: Named fitness settings (``reproduce --preset``). "paper": the paper's reading. "signal": the variant the
#: fitness-signal measurement of docs/experiment.md (experiments/fitness_signal.py: 6 weight vectors x 8
#: training seeds) found to separate weight vectors best: difference credit, one game per side against
#: null (ICC 0.35, F 5.37, p = 0.001; the paper's reading: ICC -0.04, p = 0.64).
PRESETS: dict[str, FitnessSettings] = {
    "paper": FitnessSettings(),
    "signal": FitnessSettings(eval_games=1, eval_opponents=("null",), eval_sides=("west", "east"), credit="difference"),
}


def individual_seed(run_seed: int, generation: int, index: int) -> int:
    """The training seed of an individual (a 31-bit integer from the run seed, generation and index)."""
    return int(np.random.SeedSequence([run_seed, generation, index]).generate_state(1, np.uint32)[0] >> 1)


@dataclass(frozen=True, kw_only=True)
class Individual:
    """One fitness evaluation to do: where its files go and what decides its games (built by keyword)."""

    run_dir: str
    generation: int
    index: int
    weights: tuple[float, ...]
    seed: int
    fitness: FitnessSettings
    run_name: str = ""
    folder_name: str = ""  # default g<generation>; the reproduction names its policies' folders itself

    def log_config(self, role: str) -> dict[str, Any]:
        """The ``evolve`` entry of the individual's logs' config."""
        return {"evolve": {"run": self.run_name, "generation": self.generation, "index": self.index, "role": role}}

    @property
    def folder(self) -> Path:
        return Path(self.run_dir) / (self.folder_name or generation_dir(self.generation))

    @property
    def stem(self) -> str:
        return f"{'p' if self.folder_name else 'i'}{self.index:02d}"

    @property
    def train_path(self) -> Path:
        """The (last) training log, which carries the policy."""
        return self.folder / f"{self.stem}-train.mcap"

    def train_paths(self) -> list[Path]:
        """Every training log, in the order played (``sequence_paths``: the last is ``train_path``)."""
        return sequence_paths(self.train_path, self.fitness.train_games)

    def train_seed(self, game: int) -> int:
        """The seed of training game `game` (the individual's seed for the first)."""
        return self.seed if game == 0 else self.seed + 1000 + game

    def eval_games(self) -> list[EvalGame]:
        f = self.fitness
        out = []
        for opp in f.eval_opponents:
            for side in f.eval_sides:
                for k in range(f.eval_games):
                    path = self.folder / f"{self.stem}-eval-{opp}-{side}-{k}.mcap"
                    game = EvalGame(
                        opponent=opp, side=side, seed=self.seed + 1 + k, seconds=f.eval_seconds, path=str(path)
                    )
                    out.append(game)
        return out

    def paths(self) -> list[Path]:
        return self.train_paths() + [Path(g.path) for g in self.eval_games()]


@dataclass(frozen=True, kw_only=True)
class IndividualResult:
    generation: int
    index: int
    weights: tuple[float, ...]
    seed: int
    fitness: float
    games: tuple[EvalResult, ...]
    replayed: bool  # played now (False: read back from complete logs)


def _trained_policy(ind: Individual) -> Policy | None:
    """The policy of a complete training log of this individual, or None."""
    path = ind.train_path
    if not path.exists():
        return None
    try:
        log = open_quietly(path)
    except recorder.LogError:
        return None
    end = next((e for e in reversed(log.events) if e.kind == "game_end"), None)
    if log.recovered or end is None or end.detail.get("reason") != "complete":
        return None
    last_seed = ind.train_seed(ind.fitness.train_games - 1)
    if log.config.get("weights") != Weights(np.array(ind.weights)).to_dict() or log.config["game"]["seed"] != last_seed:
        return None
    try:
        return policy_from_log(log, ind.fitness.side)
    except UserError:
        return None


def _spec(ind: Individual, policy: Policy) -> PolicySpec:
    return PolicySpec(ind.train_path.name, "greedy", policy)


def read_individual(ind: Individual) -> IndividualResult | None:
    """The result of an individual whose logs are all complete, or None."""
    policy = _trained_policy(ind)
    if policy is None:
        return None
    fingerprint = _spec(ind, policy).fingerprint()
    results = []
    for g in ind.eval_games():
        r = read_result(g.path, g, fingerprint)
        if r is None:
            return None
        results.append(r)
    return _result(ind, results, replayed=False)


def _result(ind: Individual, results: list[EvalResult], *, replayed: bool) -> IndividualResult:
    fitness = float(np.mean([r.score_rate for r in results]))
    return IndividualResult(
        generation=ind.generation,
        index=ind.index,
        weights=ind.weights,
        seed=ind.seed,
        fitness=fitness,
        games=tuple(results),
        replayed=replayed,
    )


def refuse_foreign_files(individuals: list[Individual]) -> None:
    """Before the individuals to play are handed to a backend (which removes what is at their log names): a
    file there that is not a log of that individual (a text file, another game's log) is a UserError, as
    every command keeps what it did not write (``folders.refuse_foreign``; evolve and reproduce have no
    --force)."""
    for ind in individuals:
        expected = {"evolve.generation": ind.generation, "evolve.index": ind.index}
        for path in ind.paths():
            what = f"a log of individual {ind.index} of {ind.folder.name}"
            refuse_foreign(
                path, expected, force=False, what=what, remedy="move it away (the run replaces only its logs)"
            )


def evaluate_individual(ind: Individual) -> IndividualResult:
    """Read the individual back from its complete logs, or play it from the start (its old files removed)."""
    done = read_individual(ind)
    if done is not None:
        return done
    ind.folder.mkdir(parents=True, exist_ok=True)
    for path in ind.paths():
        for stale in (path, partial_path(path)):
            if stale.exists():
                os.remove(stale)
    f = ind.fitness
    weights = Weights(np.array(ind.weights))
    policy: Policy | None = None
    for k, path in enumerate(ind.train_paths()):
        policy, _ = train(
            weights,
            path=path,
            opponent=f.opponents[k % len(f.opponents)],
            side=f.side,
            seconds=f.train_seconds,
            seed=ind.train_seed(k),
            settings=f.learner_settings(),
            start=policy,
            start_source="untrained" if k == 0 else ind.train_paths()[k - 1].name,
            weights_source=f"{ind.folder.name}/{ind.stem}",
            background=False,
            extra_config=ind.log_config("train"),
        )
    assert policy is not None
    spec = _spec(ind, policy)
    results = []
    for g in ind.eval_games():
        play_policy(
            spec,
            opponent=g.opponent,
            side=g.side,
            seconds=g.seconds,
            seed=g.seed,
            path=g.path,
            background=False,
            extra_config=ind.log_config("eval"),
        )
        r = read_result(g.path)
        if r is None:
            raise RuntimeError(f"{g.path}: the evaluation game did not finish")
        results.append(r)
    return _result(ind, results, replayed=True)


def with_run(ind: Individual, run_dir: str) -> Individual:
    """The same individual with its files under another run directory (a Ray worker's scratch folder)."""
    return replace(ind, run_dir=run_dir)
