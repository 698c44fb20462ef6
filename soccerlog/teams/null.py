"""NullTeam: robots that never command anything (the paper's "Null Team"); they only stand in the way."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from soccerlog.sim.types import IDLE, Command, Observation, Side


class NullTeam:
    """Every robot turns to face east and stays at its kick-off or receive position."""

    name = "null"

    def reset(self, side: Side, rng: np.random.Generator) -> None:
        pass

    def act(self, observations: Sequence[Observation]) -> list[Command]:
        return [IDLE] * len(observations)
