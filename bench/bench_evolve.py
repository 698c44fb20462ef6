"""Throughput of fitness evaluations and the wall time of a GA run.

.venv/bin/python bench/bench_evolve.py [--workers 2] [--population 30] [--generations 10] [--evals 8]

First plays --evals individuals at the paper's fitness (600-s training game + one 200-s evaluation game) on
--workers processes and prints evaluations per minute; then, with --full, times one whole GA run of
--population x --generations at that budget (the issue's must: under 60 minutes on 2 cores; goal under 10).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from soccerlog.evolve.backends import LocalBackend
from soccerlog.evolve.fitness import FitnessSettings, Individual
from soccerlog.evolve.run import EvolveSettings, evolve, make_optimizer


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--evals", type=int, default=8)
    ap.add_argument("--population", type=int, default=30)
    ap.add_argument("--generations", type=int, default=10)
    ap.add_argument("--full", action="store_true", help="also time a whole GA run")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    fitness = FitnessSettings()
    pop = make_optimizer(EvolveSettings(population=args.evals)).ask()
    inds = [
        Individual(
            run_dir=str(tmp / "evals"),
            generation=0,
            index=i,
            weights=tuple(map(float, pop[i])),
            seed=1000 + i,
            fitness=fitness,
            run_name="bench",
        )
        for i in range(args.evals)
    ]
    t0 = time.perf_counter()
    LocalBackend(args.workers).map(inds, lambda r: None)
    dt = time.perf_counter() - t0
    print(
        f"{args.evals} fitness evaluations (600 s training + 200 s evaluation each) on {args.workers} workers: "
        f"{dt:.1f} s = {args.evals / dt * 60:.1f} evaluations per minute"
    )
    est = args.population * args.generations / (args.evals / dt) / 60
    print(f"a GA run of {args.population} x {args.generations} at this rate: about {est:.1f} minutes")
    if args.full:
        s = EvolveSettings(population=args.population, generations=args.generations, fitness=fitness)
        t0 = time.perf_counter()
        evolve(tmp / "run", s, LocalBackend(args.workers))
        print(f"GA run of {args.population} x {args.generations}: {(time.perf_counter() - t0) / 60:.1f} minutes")


if __name__ == "__main__":
    main()
