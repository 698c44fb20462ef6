"""Time the metrics and the rewards on a 10-minute game (12,000 ticks) of random but plausible states.

Run: ``.venv/bin/python bench/bench_metrics.py``. Prints best-of-5 wall times on labelled lines.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from soccerlog.scoring.metrics import compute_metrics
from soccerlog.scoring.reward import Weights, immediate_reward, immediate_rewards

TICKS = 12_000
REPEATS = 5
FIELD_HALF_M = np.array([1.37, 0.7625])


def plausible_state(rng: np.random.Generator, ticks: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A ball on a bounded random walk; robots drifting toward the ball or their formation spots."""
    steps = rng.normal(0.0, 0.02, (ticks, 2))
    ball = np.clip(np.cumsum(steps, axis=0), -FIELD_HALF_M, FIELD_HALF_M)
    spots = rng.uniform(-FIELD_HALF_M, FIELD_HALF_M, (2, 5, 2))
    spots[0, :, 0] = -np.abs(spots[0, :, 0])  # west starts in its own half
    spots[1, :, 0] = np.abs(spots[1, :, 0])
    chase = rng.random((ticks, 2, 5, 1)) < 0.3
    jitter = rng.normal(0.0, 0.08, (ticks, 2, 5, 2))
    teams = np.where(chase, ball[:, None, None, :], spots[None]) + jitter
    teams = np.clip(teams, -FIELD_HALF_M, FIELD_HALF_M)
    return teams[:, 0], teams[:, 1], ball


def best_of(fn: Callable[[], object], repeats: int = REPEATS) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    rng = np.random.default_rng(2024)
    west, east, ball = plausible_state(rng, TICKS)
    metrics = compute_metrics(west, east, ball)
    t_metrics = best_of(lambda: compute_metrics(west, east, ball))

    values = metrics.west
    one = rng.normal(size=(1, 12))
    many = rng.normal(size=(1000, 12))
    single = Weights(one[0])
    t_single = best_of(lambda: immediate_reward(values, single))
    t_one = best_of(lambda: immediate_rewards(values, one))
    t_many = best_of(lambda: immediate_rewards(values, many))

    print(f"ticks:                                        {TICKS}")
    print(f"metrics, both perspectives (best of {REPEATS}):     {t_metrics * 1e3:8.2f} ms")
    print(f"metrics per tick:                             {t_metrics / TICKS * 1e6:8.2f} us")
    print(f"immediate_reward, 1 Weights (canonical sum):  {t_single * 1e3:8.3f} ms")
    print(f"immediate_rewards, 1 weight vector:           {t_one * 1e3:8.3f} ms")
    print(f"immediate_rewards, 1000 weight vectors:       {t_many * 1e3:8.3f} ms")
    print(f"ratio 1000 / 1 vectors:                       {t_many / t_one:8.1f} x")


if __name__ == "__main__":
    main()
