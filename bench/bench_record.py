"""Recording overhead: a recorded 10-minute game vs the same game unrecorded (must <= 1.3x, goal 1.1x).

    .venv/bin/python bench/bench_record.py [--west sibhetero --east kechze] [--repeats 7]

Both runs play the same seeded game; the recorded one also scores every batch (metrics and rewards of
both teams) and writes the MCAP log. The runs are interleaved so machine load hits both alike; on a shared
machine single runs vary by 10-30%, so the script prints the ratio of the best runs, the median of the
paired ratios, and the recording work timed inside the recorded runs (the sink's calls), which varies
least.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from soccerlog.logs.recording import RecordingSink
from soccerlog.play.game import GameConfig, play_game


class TimedSink:
    """A RecordingSink whose calls are timed (the recording work done inside the game loop, but for the ticks
    the compiled loop packs into `rows` itself: the sink's calls are its start, each full batch and its end)."""

    def __init__(self, sink: RecordingSink) -> None:
        self.sink, self.seconds = sink, 0.0
        self.rows = sink.rows  # the game loop fills the sink's rows and calls batch_full

    def batch_full(self) -> None:
        self._timed(self.sink.batch_full)

    def _timed(self, method: Any, *args: Any) -> None:
        t0 = time.perf_counter()
        method(*args)
        self.seconds += time.perf_counter() - t0

    def start(self, *args: Any) -> None:
        self._timed(self.sink.start, *args)

    def tick(self, *args: Any) -> None:
        self._timed(self.sink.tick, *args)

    def end(self, *args: Any) -> None:
        self._timed(self.sink.end, *args)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--west", default="sibhetero")
    ap.add_argument("--east", default="kechze")
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    config = GameConfig(args.west, args.east, seconds=args.seconds, seed=0)
    plain, recorded, work = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            t0 = time.perf_counter()
            play_game(config)
            plain.append(time.perf_counter() - t0)
            path = Path(tmp) / f"g{i}.mcap"
            sink = TimedSink(RecordingSink(path))
            t0 = time.perf_counter()
            play_game(config, sinks=[sink])
            recorded.append(time.perf_counter() - t0)
            work.append(sink.seconds)
            size = path.stat().st_size
    p, r = min(plain), min(recorded)
    paired = statistics.median(b / a for a, b in zip(plain, recorded, strict=True))
    w = min(work)
    print(f"unrecorded game: {p:.3f} s best of {args.repeats} ({config.ticks} ticks of {args.west} vs {args.east})")
    print(f"recorded game:   {r:.3f} s best of {args.repeats} (log {size / 1e6:.2f} MB)")
    print(f"recording work inside the game loop: {w * 1000:.0f} ms = {w / p:.1%} of the unrecorded game")
    print(f"recording overhead: {r / p:.3f}x best/best, {paired:.3f}x median of pairs (must <= 1.3x, goal 1.1x)")


if __name__ == "__main__":
    main()
