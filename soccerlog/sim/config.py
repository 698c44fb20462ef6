"""Rules and constants of the SoccerBots domain as one frozen config (see shared spec soccerbots.md)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

Vec = tuple[float, float]

# Kick-off and receive positions of the west team by player number; east mirrors x.
KICKOFF_POSITIONS_WEST_M: tuple[Vec, ...] = (
    (-1.20, 0.00),
    (-0.50, 0.00),
    (-0.15, 0.50),
    (-0.15, 0.00),
    (-0.15, -0.50),
)
RECEIVE_POSITIONS_WEST_M: tuple[Vec, ...] = (
    (-1.20, 0.00),
    (-0.50, 0.25),
    (-0.15, 0.50),
    (-0.50, -0.25),
    (-0.15, -0.50),
)


@dataclass(frozen=True)
class SimConfig:
    """Every constant the simulator uses. The defaults are the original TeamBots SoccerBots values.

    >>> SimConfig().ticks_for(600.0)
    12000
    """

    tick_s: float = 0.05
    players_per_team: int = 5
    # Field: walls at x = +-half_length_m, y = +-half_width_m; goals at the ends, abs(y) < goal_half_width_m.
    half_length_m: float = 1.37
    half_width_m: float = 0.7625
    goal_half_width_m: float = 0.25
    corner_disc_radius_m: float = 1.0
    corner_disc_centre_m: Vec = (2.047, 1.4396)  # one per corner, signs mirrored
    defence_zone_depth_m: float = 0.225  # drawn only
    defence_zone_width_m: float = 1.0  # drawn only
    centre_circle_radius_m: float = 0.15  # drawn only
    # Robots.
    robot_radius_m: float = 0.06
    robot_max_speed_m_per_s: float = 0.30
    robot_turn_rate_rad_per_s: float = 2.0 * math.pi
    kick_point_ahead_m: float = 0.06
    kick_zone_radius_m: float = 0.02
    kick_speed_m_per_s: float = 0.5
    # Ball.
    ball_radius_m: float = 0.02
    ball_deceleration_m_per_s2: float = 0.1
    noise_max_rad: float = 0.1  # uniform in [0, noise_max_rad), counter-clockwise only
    shot_clock_s: float = 60.0
    stuck_decay: float = 0.9
    stuck_threshold_m: float = 0.01
    # Quirk of the original: the ball bounces off the east end wall at x = +1.35 but off the west one only at
    # x = -1.39 (a sign slip); when off, both end walls bounce at +-(half_length_m - ball_radius_m).
    quirk_west_wall_slip: bool = True
    # The original's kick does not check can_kick; the port does, so a learner cannot kick from afar.
    kick_requires_can_kick: bool = True
    kickoff_positions_west_m: tuple[Vec, ...] = field(default=KICKOFF_POSITIONS_WEST_M)
    receive_positions_west_m: tuple[Vec, ...] = field(default=RECEIVE_POSITIONS_WEST_M)

    def ticks_for(self, seconds: float) -> int:
        """Number of whole ticks in `seconds` of simulated time."""
        return round(seconds / self.tick_s)

    @property
    def shot_clock_ticks(self) -> int:
        return self.ticks_for(self.shot_clock_s)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready copy (tuples become lists)."""
        return asdict(self)
