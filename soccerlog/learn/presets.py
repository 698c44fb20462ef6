"""Named learner configurations (``--learner-preset`` on ``train``, ``evolve`` and ``reproduce``).

A preset is learner settings (``LearnerSettings.changed`` assignments over the defaults), how many 600-s
training games a policy gets, and the training opponent. ``paper`` is the paper's learner (the defaults,
one game against SchemaDemo: its logs and results are what they were before presets existed); ``learns``
is the best configuration the learnability study of docs/learning.md found
(``experiments/learnability.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

from soccerlog.errors import UserError
from soccerlog.learn.qlearning import LearnerSettings


@dataclass(frozen=True)
class LearnerPreset:
    """Learner settings (as assignments), training games per policy and the training opponent."""

    name: str
    assignments: tuple[str, ...]
    train_games: int
    opponent: str  # the training opponent; several, comma-separated, take turns over the games
    description: str

    def settings(self, base: LearnerSettings | None = None) -> LearnerSettings:
        return (base or LearnerSettings()).changed(list(self.assignments))


LEARNER_PRESETS: dict[str, LearnerPreset] = {
    "paper": LearnerPreset("paper", (), 1, "schemademo", "the paper's learner: the defaults, one game v schemademo"),
    # The best of docs/learning.md's study (offline 4.41 [3.35, 5.46] null+brian v random 2.61, p = 0.005;
    # online, ten 600-s games: 4.08 [2.96, 5.20], p = 0.03): better than random, short of always attacking.
    "learns": LearnerPreset(
        "learns",
        ("credit=difference", "shaping=potential"),
        10,
        "null,brian,schemademo",
        "the study's best: difference credit, the metrics as a potential; ten 600-s games v null, brian, "
        "schemademo in turn",
    ),
}


def learner_preset(name: str) -> LearnerPreset:
    """The preset of that name; an unknown name is a UserError listing the known ones."""
    try:
        return LEARNER_PRESETS[name]
    except KeyError:
        raise UserError(f"unknown learner preset {name!r}; known: {', '.join(LEARNER_PRESETS)}") from None
