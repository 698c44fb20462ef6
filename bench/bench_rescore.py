"""Rescoring speed: metrics of a 10-minute game from its states, and one log under 1 vs 1,000 weight vectors.

    .venv/bin/python bench/bench_rescore.py [--log game.mcap]

Without --log it records a 10-minute sibhetero vs kechze game first (not timed). Best of 5.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import recorder
from soccerlog.logs.recording import RecordingSink
from soccerlog.logs.rescore import NamedWeights, rescore_log
from soccerlog.play.game import GameConfig, play_game
from soccerlog.scoring.metrics import compute_metrics
from soccerlog.scoring.reward import Weights


def best(fn: Callable[[], object], repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", type=Path)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = args.log
        if path is None:
            path = Path(tmp) / "game.mcap"
            play_game(GameConfig("sibhetero", "kechze"), sinks=[RecordingSink(path)])
        log = recorder.open(path)
        s = log.states()
        t = best(lambda: compute_metrics(s.robot_xy[:, :5], s.robot_xy[:, 5:], s.ball_xy))
        print(f"all metrics, both perspectives, {len(s)} ticks from states: {t * 1e3:.1f} ms (must < 500, goal < 100)")
        rng = np.random.default_rng(0)
        many = [NamedWeights(f"w{k}", Weights(rng.normal(size=12))) for k in range(1000)]

        def rescore(weights: list[NamedWeights]) -> None:
            r = rescore_log(recorder.open(path), weights)
            r.summary()

        one = best(lambda: rescore(many[:1]))
        thousand = best(lambda: rescore(many))
        print(f"rescore one log (open, read states, metrics, returns), 1 weight vector: {one * 1e3:.1f} ms")
        print(
            f"rescore one log, 1,000 weight vectors at once: {thousand * 1e3:.1f} ms "
            f"= {thousand / one:.2f}x of one (must < 2x)"
        )
        per_tick = best(lambda: recorder.open(path) and rescore_log(recorder.open(path), many).immediate("west"), 3)
        print(f"  with the full per-tick (12,000 x 1,000) reward table of one team: {per_tick * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
