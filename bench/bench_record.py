"""Recording overhead: a recorded 10-minute game vs the same game unrecorded (must <= 1.3x, goal 1.1x).

    .venv/bin/python bench/bench_record.py [--west sibhetero --east kechze] [--repeats 5]

Both runs play the same seeded game; the recorded one also scores every batch (metrics and rewards of
both teams) and writes the MCAP log. Best of `--repeats`, interleaved so machine load hits both alike.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from soccerlog.game import GameConfig, play_game
from soccerlog.recording import RecordingSink


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--west", default="sibhetero")
    ap.add_argument("--east", default="kechze")
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    config = GameConfig(args.west, args.east, seconds=args.seconds, seed=0)
    plain, recorded = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            t0 = time.perf_counter()
            play_game(config)
            plain.append(time.perf_counter() - t0)
            path = Path(tmp) / f"g{i}.mcap"
            t0 = time.perf_counter()
            play_game(config, sinks=[RecordingSink(path)])
            recorded.append(time.perf_counter() - t0)
            size = path.stat().st_size
    p, r = min(plain), min(recorded)
    print(f"unrecorded game: {p:.3f} s ({config.ticks} ticks of {args.west} vs {args.east})")
    print(f"recorded game:   {r:.3f} s (log {size / 1e6:.2f} MB)")
    print(f"recording overhead: {r / p:.3f}x (must <= 1.3x, goal 1.1x)")


if __name__ == "__main__":
    main()
