"""The team reward's variants on `record` and `rescore` (docs/learning.md): a goal weight and
potential-based shaping, recorded in the log's config and rescored bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import recorder
from soccerlog.cli.main import main
from soccerlog.infra.errors import UserError
from soccerlog.logs.recording import RecordingSink
from soccerlog.logs.rescore import NamedWeights, rescore_log
from soccerlog.play.game import GameConfig, play_game
from soccerlog.scoring.reward import PAPER_WEIGHTS, RewardVariant


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    """The same 40-s brian v null game (goals happen) recorded under the paper's reward and a variant."""
    folder = tmp_path_factory.mktemp("variant")
    variant = RewardVariant(goal_weight=50.0, shaping="potential")
    paths = {}
    for name, v in (("paper", None), ("variant", variant)):
        paths[name] = folder / f"{name}.mcap"
        sink = RecordingSink(paths[name], weights=PAPER_WEIGHTS, variant=v, background=False)
        result = play_game(GameConfig("brian", "null", seconds=40.0, seed=1), sinks=[sink])
    assert result.score_west >= 1
    return paths, variant


def test_the_variant_log_holds_the_shaped_and_weighted_goal_rewards(logs):
    paths, variant = logs
    paper, var = recorder.open(paths["paper"]), recorder.open(paths["variant"])
    assert "reward_variant" not in paper.config and var.config["reward_variant"] == variant.to_dict()
    p, v = paper.rewards("west"), var.rewards("west")
    assert np.array_equal(v.delayed, 50.0 * p.delayed) and v.delayed.max() == 50.0
    g = variant.discount_per_tick
    phi = p.immediate
    assert np.allclose(v.immediate[1:], g * phi[1:] - phi[:-1]) and np.isclose(v.immediate[0], g * phi[0])
    assert np.array_equal(v.total, v.immediate + v.delayed)
    assert paper.states().equals(var.states())  # the same game


def test_rescore_reproduces_the_recorded_variant_bit_for_bit_and_can_change_it(logs):
    paths, variant = logs
    log = recorder.open(paths["variant"])
    rescored = rescore_log(log, [NamedWeights("paper", PAPER_WEIGHTS)])
    assert rescored.variant == variant
    assert np.array_equal(rescored.reward("west")[:, 0], log.rewards("west").total)
    assert np.isclose(rescored.returns("west")[0], log.rewards("west").total.sum())
    as_paper = rescore_log(log, [NamedWeights("paper", PAPER_WEIGHTS)], variant=RewardVariant())
    assert np.array_equal(as_paper.reward("west")[:, 0], recorder.open(paths["paper"]).rewards("west").total)


def test_rescore_cli_takes_the_variant_options(logs, capsys, tmp_path):
    paths, _ = logs
    w = tmp_path / "w.json"
    w.write_text('{"' + '": 0, "'.join(PAPER_WEIGHTS.to_dict()) + '": 0}')
    assert main(["rescore", "--weights", str(w), "--goal-weight", "7", "--json", str(paths["paper"])]) == 0
    out = capsys.readouterr().out
    import json

    rows = {r["team"]: r for r in json.loads(out)}
    goals = rows["west"]["goals_for"] - rows["west"]["goals_against"]
    assert goals >= 1 and rows["west"]["return"] == 7.0 * goals  # zero weights: the goals alone


def test_bad_variants_are_one_line_errors(tmp_path, capsys):
    for args, word in ((["--goal-weight", "-1"], "goal_weight"), (["--shaping-discount", "0"], "discount_per_tick")):
        assert main(["record", "--seconds", "1", "-o", str(tmp_path / "x.mcap"), *args]) == 2
        assert word in capsys.readouterr().err
    with pytest.raises(UserError, match="reward variant"):
        RewardVariant.from_dict({"nope": 1})
