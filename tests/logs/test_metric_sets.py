"""Games recorded over the extended metric set, and rescoring across metric sets: an extended log rescores to
its recorder's own values; a log of the twelve rescored under extended weights gives what recording the same
game under them logs; a rescored copy of another metric set than its log's is refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import recorder
from soccerlog.infra.errors import UserError
from soccerlog.logs.recording import RecordingSink
from soccerlog.logs.rescore import NamedWeights, rescore_log, write_rescored_log
from soccerlog.play.game import GameConfig, play_game
from soccerlog.scoring.metric_sets import EXTENDED
from soccerlog.scoring.reward import PAPER_WEIGHTS, SIDES, RewardVariant, Weights
from tests.logs.test_rescore import assert_reproduces

EXTENDED_WEIGHTS = Weights(np.concatenate([PAPER_WEIGHTS.vector, [10.0, -0.5]]))
GAME = GameConfig("brian", "basic", seconds=30.0, seed=5)


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The same game recorded under the paper's weights (twelve) and under extended weights (fourteen)."""
    folder = tmp_path_factory.mktemp("sets")
    out = {}
    for name, weights in (("paper12", PAPER_WEIGHTS), ("extended", EXTENDED_WEIGHTS)):
        out[name] = folder / f"{name}.mcap"
        play_game(GAME, sinks=[RecordingSink(out[name], weights=weights, weights_source=name, background=False)])
    return out


def test_an_extended_log_holds_fourteen_metrics_and_rescores_to_them(logs: dict[str, Path]) -> None:
    log = recorder.open(logs["extended"])
    assert log.metric_set == "extended" and log.config["weights"] == EXTENDED_WEIGHTS.to_dict()
    assert log.metrics("west").values.shape[1] == 14
    assert_reproduces(log)  # the twelve from the states, the rewards bit for bit
    r = rescore_log(log, [NamedWeights("recorded", EXTENDED_WEIGHTS)])
    for side in SIDES:
        assert np.array_equal(r.values(side, 14), log.metrics(side).values)  # the two past the twelve too


def test_the_twelve_are_the_same_whichever_set_a_game_is_recorded_with(logs: dict[str, Path]) -> None:
    paper, extended = recorder.open(logs["paper12"]), recorder.open(logs["extended"])
    assert paper.states().equals(extended.states())
    for side in SIDES:
        assert np.array_equal(paper.metrics(side).values, extended.metrics(side).values[:, :12])
        assert np.array_equal(paper.metrics(side).possession, extended.metrics(side).possession)


def test_a_log_of_the_twelve_rescores_under_extended_weights_from_its_states(logs: dict[str, Path]) -> None:
    """The metrics past the twelve are computed from the poses: rescoring the paper12 log under extended
    weights gives bit for bit the rewards the game recorded under them logged."""
    paper, extended = recorder.open(logs["paper12"]), recorder.open(logs["extended"])
    both = [NamedWeights("paper", PAPER_WEIGHTS), NamedWeights("ext", EXTENDED_WEIGHTS)]
    r = rescore_log(paper, both)
    for side in SIDES:
        assert np.array_equal(r.immediate(side)[:, 0], paper.rewards(side).immediate)
        assert np.array_equal(r.immediate(side)[:, 1], extended.rewards(side).immediate)
        assert np.array_equal(r.reward(side)[:, 1], extended.rewards(side).total)
        assert r.returns(side)[1] == pytest.approx(extended.rewards(side).total.sum(), rel=1e-12)
    with pytest.raises(ValueError, match="several metric sets"):
        _ = r.matrix


def test_a_potential_over_the_extended_set_rescores_as_recorded(tmp_path: Path) -> None:
    """ballProgress as a potential (shaping=potential): the recorder and rescore agree bit for bit."""
    path = tmp_path / "p.mcap"
    variant = RewardVariant(goal_weight=10.0, shaping="potential")
    weights = Weights(np.concatenate([np.zeros(12), [1.0, 0.0]]))
    sink = RecordingSink(path, weights=weights, weights_source="progress", variant=variant, background=False)
    play_game(GameConfig("aik", "null", seconds=20.0, seed=1), sinks=[sink])
    log = recorder.open(path)
    r = rescore_log(log, [NamedWeights("p", weights)])
    west = log.rewards("west")
    assert np.array_equal(r.immediate("west")[:, 0], west.immediate)
    progress = log.metrics("west").values[:, EXTENDED.names.index("ballProgress")]
    shaped = variant.discount_per_tick * progress - np.concatenate([[0.0], progress[:-1]])
    assert np.array_equal(west.immediate, shaped)  # its per-tick difference: the ball's forward motion


def test_a_rescored_copy_of_another_metric_set_is_refused(logs: dict[str, Path], tmp_path: Path) -> None:
    paper = recorder.open(logs["paper12"])
    r = rescore_log(paper, [NamedWeights("ext.json", EXTENDED_WEIGHTS)])
    with pytest.raises(UserError, match=r"ext.json: weights over the extended metric set, but paper12.mcap holds"):
        write_rescored_log(paper, r, tmp_path / "out.mcap")
    extended = recorder.open(logs["extended"])
    r = rescore_log(extended, [NamedWeights("ext2", Weights(EXTENDED_WEIGHTS.vector * 2))])
    write_rescored_log(extended, r, tmp_path / "copy.mcap")
    copy = recorder.open(tmp_path / "copy.mcap")
    assert copy.metric_set == "extended" and copy.metrics("east").equals(extended.metrics("east"))
    assert np.array_equal(copy.rewards("east").immediate, r.immediate("east")[:, 0])
