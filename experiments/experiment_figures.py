"""The fitness curves of docs/experiment.md: every individual's fitness per generation, best and mean.

    .venv/bin/python experiments/experiment_figures.py -o docs/img/fitness-curves.png \\
        "paper preset=runs/paper/ga-0,runs/paper/ga-1,runs/paper/ga-2" "CMA-ES=runs/cma" ...

Each argument is one panel: a title, '=', and the GA run directories drawn in it (comma-separated; one
colour per run). Reads each run's `run.mcap` (`soccerlog.evolve.run.load_run`); prints the plotted
numbers (per run and generation: best, mean, std) so the figure can be checked against them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from soccerlog.evolve.run import load_run  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("panels", nargs="+", help="TITLE=RUN_DIR[,RUN_DIR...]")
    ap.add_argument("-o", "--output", type=Path, required=True, help="the PNG to write")
    args = ap.parse_args()
    panels = []
    for spec in args.panels:
        title, _, dirs = spec.partition("=")
        panels.append((title, [Path(d) for d in dirs.split(",") if d]))
    fig, axes = plt.subplots(1, len(panels), figsize=(5.0 * len(panels), 4.0), sharey=True, squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (title, dirs) in zip(axes[0], panels, strict=True):
        for j, run_dir in enumerate(dirs):
            _, inds, gens = load_run(run_dir)
            c = colours[j % len(colours)]
            gen = inds.tick.astype(float)
            jitter = np.random.default_rng(j).uniform(-0.15, 0.15, gen.size)  # only spreads the dots
            ax.scatter(gen + jitter, inds.fitness, s=6, color=c, alpha=0.3, linewidths=0)
            ax.plot(gens.tick, gens.best, color=c, lw=1.5, label=f"{run_dir.name}: best")
            ax.plot(gens.tick, gens.mean, color=c, lw=1.5, ls="--", label=f"{run_dir.name}: mean")
            for g in range(gens.tick.size):
                print(f"{title} {run_dir}: generation {int(gens.tick[g])}: best {gens.best[g]:.2f}, "
                      f"mean {gens.mean[g]:.2f}, std {gens.std[g]:.2f}, best so far {gens.best_so_far[g]:.2f}")
        ax.set_title(title)
        ax.set_xlabel("generation")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.legend(fontsize=7, loc="upper left")
    axes[0][0].set_ylabel("fitness (score rate per 200-s game)")
    fig.suptitle("Fitness of every individual (dots), best and mean per generation")
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
