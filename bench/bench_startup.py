"""Time the `soccerlog` command's whole process: start-up, argument parsing, imports, the work, exit.

    .venv/bin/python bench/bench_startup.py [--repeats 7] [--soccerlog PATH]

Issue 20: `soccerlog --help` must take under 0.15 s and `soccerlog info` of a small log (the 30-s sample)
under 0.3 s, median of the runs. The commands are run in turn (round-robin) so that machine load hits them
alike, after one untimed warm-up round (the file cache); the bare interpreter (`python -c pass`) is timed
beside them as the floor no command can go under. Each line gives the wall time (the must) and the process's
CPU time (user + system: what the command costs, less moved by other work on a shared machine).
`--soccerlog` times another install's entry point (for instance the main checkout's, to compare before and after).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SAMPLE = ROOT / "sample_logs" / "brian-null-30s.mcap"


def commands(soccerlog: str) -> dict[str, list[str]]:
    return {
        "python -c pass": [sys.executable, "-c", "pass"],
        "soccerlog --help": [soccerlog, "--help"],
        "soccerlog info sample_logs/brian-null-30s.mcap": [soccerlog, "info", str(SAMPLE)],
        "soccerlog play --seconds 0.05": [soccerlog, "play", "--seconds", "0.05"],
    }


def timed(argv: list[str]) -> tuple[float, float]:
    """Wall time and CPU time (user + system) of one run of `argv`, in s."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7, help="timed runs of each command (default 7)")
    ap.add_argument(
        "--soccerlog",
        default=str(Path(sys.executable).parent / "soccerlog"),
        help="the entry point to time (default: the one beside this Python)",
    )
    args = ap.parse_args()
    todo = commands(args.soccerlog)
    for argv in todo.values():  # warm-up: the file cache, .pyc files
        timed(argv)
    walls: dict[str, list[float]] = {name: [] for name in todo}
    cpus: dict[str, list[float]] = {name: [] for name in todo}
    for _ in range(args.repeats):
        for name, argv in todo.items():
            wall, cpu = timed(argv)
            walls[name].append(wall)
            cpus[name].append(cpu)
    print(f"{args.soccerlog}, whole process, {args.repeats} runs each (os.getloadavg {os.getloadavg()[0]:.1f}):")
    for name, ts in walls.items():
        print(
            f"  {name:<48} median {statistics.median(ts):.3f} s, best {min(ts):.3f} s, worst {max(ts):.3f} s; "
            f"CPU time median {statistics.median(cpus[name]):.3f} s"
        )


if __name__ == "__main__":
    main()
