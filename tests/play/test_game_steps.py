"""The steppable game (``game.Game``) is the game ``play_game`` plays; it ends once, also early."""

from __future__ import annotations

import pytest

from soccerlog.play.game import Game, GameConfig, GameResult, TickRecord, play_game
from soccerlog.sim.world import World


class Collect:
    def __init__(self) -> None:
        self.records: list[TickRecord] = []
        self.ends: list[GameResult] = []

    def start(self, config: GameConfig, world: World) -> None:
        pass

    def tick(self, record: TickRecord) -> None:
        self.records.append(record)

    def end(self, result: GameResult) -> None:
        self.ends.append(result)


def test_stepping_a_game_is_play_game():
    config = GameConfig("aik", "brian", seconds=60.0, seed=2)
    a, b = Collect(), Collect()
    played = play_game(config, sinks=[a])
    game = Game(config, sinks=[b])
    events = []
    while not game.over:
        events += game.step()
    stepped = game.end()
    assert played.score_west + played.score_east > 0  # a game with goals
    assert stepped.to_dict() == played.to_dict()
    assert [r.state for r in a.records] == [r.state for r in b.records]
    assert [r.commands for r in a.records] == [r.commands for r in b.records]
    assert stepped.events == played.events == tuple(events)


def test_a_game_ends_once_and_not_stepped_past_its_end():
    sink = Collect()
    game = Game(GameConfig("brian", "null", seconds=1.0), sinks=[sink])
    for _ in range(5):
        game.step()
    result = game.end()
    assert game.over and result.ticks == 5 and game.end() is result and len(sink.ends) == 1
    with pytest.raises(RuntimeError, match="the game is over after 5 ticks"):
        game.step()
