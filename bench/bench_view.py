"""Time `soccerlog view --save`: a 10-minute game (12,000 ticks) log -> .rrd with its blueprint.

Run: ``.venv/bin/python bench/bench_view.py [--log GAME.mcap] [--repeats 5]``. Without ``--log`` it first
records a real 10-minute game (sibhetero v kechze, seed 0; not timed). Prints best-of-N wall times of
reading the log (``analysis.view.game.open_log``: every channel, events, config), of building and writing the
Rerun recording (``analysis.view.outputs.save_rrd``), and of both together, the figure the issue's budget is for
(must: under 2 s; goal: under 0.5 s).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from analysis.view.game import open_log
from analysis.view.outputs import save_rrd

MUST_S = 2.0
GOAL_S = 0.5


def record(path: Path, seconds: float) -> None:
    from soccerlog.logs.recording import RecordingSink
    from soccerlog.play.game import GameConfig, play_game

    t0 = time.perf_counter()
    result = play_game(GameConfig("sibhetero", "kechze", seconds=seconds, seed=0), sinks=[RecordingSink(path)])
    print(
        f"recorded {path.name}: {result.ticks} ticks, score {result.score_west}-{result.score_east} "
        f"({time.perf_counter() - t0:.1f} s, not timed)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", type=Path, help="an existing log (default: record a 10-minute game)")
    ap.add_argument("--seconds", type=float, default=600.0, help="length of the recorded game (default 600)")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        log = args.log
        if log is None:
            log = Path(tmp) / "game.mcap"
            record(log, args.seconds)
        out = Path(tmp) / "game.rrd"
        reads, writes, totals = [], [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            data = open_log(log)
            t1 = time.perf_counter()
            save_rrd(data, out)
            t2 = time.perf_counter()
            reads.append(t1 - t0)
            writes.append(t2 - t1)
            totals.append(t2 - t0)
        n = len(data.states)
        size = out.stat().st_size / 1e6
    best = min(totals)
    verdict = "goal met" if best < GOAL_S else ("must met, goal missed" if best < MUST_S else "MUST MISSED")
    print(f"read log        best {min(reads):.3f} s")
    print(f"build+write rrd best {min(writes):.3f} s  ({size:.1f} MB)")
    print(
        f"log -> .rrd: {best:.3f} s for {n} ticks (best of {args.repeats}; must < {MUST_S} s, "
        f"goal < {GOAL_S} s: {verdict})"
    )


if __name__ == "__main__":
    main()
