"""The learner's costs: a recorded 600-s training game against the ratio to scripted games in the same run,
and offline learning from one 600-s training log under new weights (both credit settings).

.venv/bin/python bench/bench_learn.py [--repeats 3]

Printed: best-of-N seconds of (a) brian v brian headless, (b) a recorded schemademo v schemademo game,
(c) a recorded training game (learner v schemademo, paper weights), for each credit setting, with the
ratios c/a (must <= 3x, goal <= 1.5x) and c/b; then offline learning (must < 1 s, goal < 0.2 s).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from soccerlog.learn.games import train
from soccerlog.learn.offline import learn_offline
from soccerlog.learn.qlearning import LearnerSettings
from soccerlog.logs.recording import RecordingSink
from soccerlog.play.game import GameConfig, play_game
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights


def best(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    scripted = best(lambda: play_game(GameConfig("brian", "brian", seconds=600.0)), args.repeats)
    recorded = best(
        lambda: play_game(
            GameConfig("schemademo", "schemademo", seconds=600.0), sinks=[RecordingSink(tmp / "s.mcap", force=True)]
        ),
        args.repeats,
    )
    print(f"brian v brian, 600 s, headless:               {scripted:.2f} s")
    print(f"schemademo v schemademo, 600 s, recorded:     {recorded:.2f} s")
    for credit in ("team", "difference"):
        path = tmp / f"train-{credit}.mcap"

        def training(path: Path = path, credit: str = credit) -> None:
            train(PAPER_WEIGHTS, path=path, seconds=600.0, seed=0, settings=LearnerSettings(credit=credit), force=True)

        t = best(training, args.repeats)
        print(
            f"training game ({credit:>10} credit), recorded: {t:.2f} s = {t / scripted:.2f}x brian v brian, "
            f"{t / recorded:.2f}x a recorded scripted game"
        )
        off = best(lambda path=path: learn_offline([path], Weights.equal()), args.repeats)
        print(f"offline learning from it under new weights:   {off:.3f} s")


if __name__ == "__main__":
    main()
