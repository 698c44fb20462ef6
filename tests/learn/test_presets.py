"""The named learner configurations: what each sets, and the error for a name that is not one."""

from __future__ import annotations

import pytest

from soccerlog.infra.errors import UserError
from soccerlog.learn.presets import LEARNER_PRESETS, learner_preset
from soccerlog.learn.qlearning import LearnerSettings


def test_each_preset_is_found_by_its_name_and_sets_what_it_says():
    assert all(learner_preset(name) is p and p.name == name for name, p in LEARNER_PRESETS.items())
    paper, learns = learner_preset("paper"), learner_preset("learns")
    assert paper.settings() == LearnerSettings() and (paper.train_games, paper.opponent) == (1, "schemademo")
    assert learns.settings() == LearnerSettings(credit="difference") and learns.train_games == 10
    base = LearnerSettings(learning_rate=0.05)
    assert learns.settings(base) == LearnerSettings(learning_rate=0.05, credit="difference")  # over a base


def test_an_unknown_preset_is_one_line_naming_the_known_ones():
    with pytest.raises(UserError, match=r"^unknown learner preset 'fast'; known: paper, learns$"):
        learner_preset("fast")
