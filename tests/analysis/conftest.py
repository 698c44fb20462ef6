"""Shared fixtures of the view tests: real recorded games, and .rrd files read back with rerun's own reader."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
from rerun.chunk import RrdReader

from soccerlog.logs.recording import RecordingSink
from soccerlog.play.game import GameConfig, play_game


@dataclass
class Rrd:
    """An .rrd file read back with ``rerun.chunk.RrdReader``: chunks grouped by entity path."""

    path: Path
    temporal: dict[str, list[pa.RecordBatch]] = field(default_factory=lambda: defaultdict(list))
    static: dict[str, list[pa.RecordBatch]] = field(default_factory=lambda: defaultdict(list))
    blueprint: list[pa.RecordBatch] = field(default_factory=list)

    @classmethod
    def read(cls, path: Path) -> Rrd:
        reader = RrdReader(path)
        out = cls(Path(path))
        for chunk in reader.stream().to_chunks():
            (out.static if chunk.is_static else out.temporal)[chunk.entity_path].append(chunk.to_record_batch())
        for store in reader.blueprints():
            out.blueprint.extend(c.to_record_batch() for c in reader.stream(store=store).to_chunks())
        return out

    def column(self, entity: str, component: str) -> tuple[np.ndarray, pa.Array]:
        """(ticks, per-row values) of a temporal component over all chunks of ``entity``, sorted by tick."""
        batches = [b for b in self.temporal[entity] if component in b.schema.names]
        assert batches, f"{entity} has no temporal {component}"
        ticks = np.concatenate([b.column("tick").to_numpy() for b in batches])
        values = pa.concat_arrays([b.column(component) for b in batches])
        order = np.argsort(ticks, kind="stable")
        return ticks[order], values.take(pa.array(order))

    def times(self, entity: str, component: str) -> np.ndarray:
        """The sim_time (ns) of each row of a temporal component, sorted by tick."""
        batches = [b for b in self.temporal[entity] if component in b.schema.names]
        ticks = np.concatenate([b.column("tick").to_numpy() for b in batches])
        t = np.concatenate([b.column("sim_time").cast(pa.int64()).to_numpy() for b in batches])
        return t[np.argsort(ticks, kind="stable")]

    def static_value(self, entity: str, component: str) -> list:
        for b in self.static[entity]:
            if component in b.schema.names:
                return b.column(component).to_pylist()[-1]
        raise AssertionError(f"{entity} has no static {component}")


def points(values: pa.Array, per_row: int) -> np.ndarray:
    """A list<fixed_size_list<float>[2]> column with ``per_row`` points per row as an (N, per_row, 2) array."""
    flat = values.flatten().flatten().to_numpy(zero_copy_only=False)
    return flat.reshape(len(values), per_row, 2)


def scalars(values: pa.Array) -> np.ndarray:
    """A list<double> column with one scalar per row as an (N,) array."""
    assert all(n == 1 for n in values.value_lengths().to_pylist())
    return values.flatten().to_numpy(zero_copy_only=False)


@pytest.fixture(scope="session")
def game_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real 30 s game (brian v basic, seed 1: goals of both sides, resets), recorded through the recorder."""
    path = tmp_path_factory.mktemp("view") / "game.mcap"
    play_game(GameConfig("brian", "basic", seconds=30.0, seed=1), sinks=[RecordingSink(path)])
    return path


@pytest.fixture(scope="session")
def train_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real 30 s training game of the learning team (west) against schemademo: decisions, Q-tables."""
    from soccerlog.learn.games import train
    from soccerlog.scoring.reward import Weights

    path = tmp_path_factory.mktemp("train") / "train.mcap"
    train(Weights.equal(), path=path, seconds=30.0, seed=0, background=False)
    return path


@pytest.fixture(scope="session")
def ga_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny GA run (3 individuals x 2 generations, 20 s training, 20 s evaluation against null and brian:
    fitness that differs between individuals), one worker."""
    from soccerlog.evolve.backends import LocalBackend
    from soccerlog.evolve.fitness import FitnessSettings
    from soccerlog.evolve.run import EvolveSettings, evolve

    run_dir = tmp_path_factory.mktemp("ga") / "run"
    fit = FitnessSettings(train_seconds=20.0, eval_seconds=20.0, eval_opponents=("null", "brian"))
    evolve(run_dir, EvolveSettings(population=3, generations=2, seed=6, fitness=fit), LocalBackend(1))
    return run_dir


@pytest.fixture(scope="session")
def reproduction(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real, tiny reproduction: 2 GA runs of 2 x 1, 2 policies per weight set, 20-s games v null and brian."""
    from soccerlog.evolve.backends import LocalBackend
    from soccerlog.evolve.fitness import FitnessSettings
    from soccerlog.evolve.reproduce import ReproduceSettings, reproduce
    from soccerlog.evolve.run import EvolveSettings

    out = tmp_path_factory.mktemp("repro") / "r"
    fit = FitnessSettings(train_seconds=20.0, eval_seconds=10.0)
    settings = ReproduceSettings(
        evolve=EvolveSettings(population=2, generations=1, fitness=fit),
        ga_runs=2,
        policies=2,
        eval_games=1,
        eval_seconds=20.0,
        opponents=("null", "brian"),
    )
    reproduce(out, settings, LocalBackend(1))
    return out
