"""The GA over the extended metric set: 14 genes, individuals trained and logged over the fourteen metrics,
a run log and best.json of fourteen weights; the paper's settings (and their JSON) as they were."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import recorder
from soccerlog.evolve.backends import LocalBackend
from soccerlog.evolve.cmaes import CMAES, CMASettings
from soccerlog.evolve.fitness import FitnessSettings
from soccerlog.evolve.ga import GASettings, GeneticAlgorithm
from soccerlog.evolve.reproduce import table2
from soccerlog.evolve.run import EvolveSettings, evolve
from soccerlog.infra.errors import UserError
from soccerlog.logs.folders import BEST_JSON, RUN_LOG
from soccerlog.scoring.metric_sets import EXTENDED
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights, load_weights

EXT = FitnessSettings(train_seconds=3.0, eval_seconds=3.0, eval_opponents=("null",), metric_set="extended")


def test_the_optimisers_search_one_gene_per_weight_of_the_set() -> None:
    assert EvolveSettings(fitness=EXT).optimizer_settings().dims == 14
    assert EvolveSettings().optimizer_settings().dims == 12
    rng = np.random.default_rng(0)
    ga = GeneticAlgorithm(GASettings(population=4, dims=14), rng)
    assert ga.ask().shape == (4, 14)
    ga.tell(np.arange(4.0))
    assert ga.ask().shape == (4, 14)
    assert CMAES(CMASettings(population=4, dims=14), rng).ask().shape == (4, 14)


def test_the_papers_settings_are_written_as_before() -> None:
    """No dims or metric_set key at the paper's twelve, so a run folder from before still resumes."""
    d = EvolveSettings().to_dict()
    assert "dims" not in d["optimizer_settings"] and "metric_set" not in d["fitness"]
    ext = EvolveSettings(fitness=EXT).to_dict()
    assert ext["optimizer_settings"]["dims"] == 14 and ext["fitness"]["metric_set"] == "extended"
    assert FitnessSettings.from_dict(ext["fitness"]) == EXT


def test_bad_metric_set_settings_are_one_line_errors() -> None:
    with pytest.raises(UserError, match="unknown metric set 'paper13'"):
        FitnessSettings(metric_set="paper13")
    with pytest.raises(UserError, match="progress_credit 'ball': needs --metric-set extended"):
        FitnessSettings(learner=("progress_credit=ball",))
    FitnessSettings(learner=("progress_credit=ball",), metric_set="extended")


def test_an_extended_run_trains_logs_and_keeps_fourteen_weights(tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    settings = EvolveSettings(population=2, generations=1, seed=1, fitness=EXT)
    result = evolve(run_dir, settings, LocalBackend(1))
    best = load_weights(run_dir / BEST_JSON)
    assert best.metric_set is EXTENDED and best == result.best_weights
    run = recorder.open(run_dir / RUN_LOG)
    assert run.metric_set == "extended" and run.individuals().weights.shape == (2, 14)
    assert np.array_equal(run.individuals().weights, result.generations[0].weights)
    train = recorder.open(next(run_dir.glob("g00/i00-train*.mcap")))
    assert train.metric_set == "extended" and train.metrics("west").values.shape[1] == 14
    assert Weights.from_mapping(train.config["weights"]).vector.tolist() == list(result.generations[0].weights[0])
    assert json.loads((run_dir / "settings.json").read_text())["fitness"]["metric_set"] == "extended"


def test_table2_over_the_extended_set() -> None:
    w = Weights(np.concatenate([PAPER_WEIGHTS.vector, [5.0, -4.0]]))
    text = table2({"ga-0": w, "ga-1": Weights(w.vector * 0.5)})
    assert "| ballProgress | 5.000 |" in text
    assert "| ballProgress | 3.750 | 1.768 | 2/2 |  |" in text  # no paper column past the twelve
