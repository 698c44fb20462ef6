"""Time a 10-minute game (12,000 ticks) of brian vs brian, headless, and print ticks per second.

.venv/bin/python bench/bench_game.py [--repeats 3] [--west brian --east brian]
"""

from __future__ import annotations

import argparse
import time

from soccerlog.game import GameConfig, play_game


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--west", default="brian")
    ap.add_argument("--east", default="brian")
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    times = []
    for seed in range(args.repeats):
        config = GameConfig(args.west, args.east, seconds=args.seconds, seed=seed)
        t0 = time.perf_counter()
        result = play_game(config)
        times.append(time.perf_counter() - t0)
        print(
            f"seed {seed}: {result.ticks} ticks in {times[-1]:.3f} s ({result.ticks / times[-1]:,.0f} ticks/s), "
            f"score {result.score_west}-{result.score_east}"
        )
    best = min(times)
    ticks = GameConfig(args.west, args.east, seconds=args.seconds).ticks
    print(f"best: {best:.3f} s per {args.seconds:g} s game of {args.west} vs {args.east} = {ticks / best:,.0f} ticks/s")


if __name__ == "__main__":
    main()
