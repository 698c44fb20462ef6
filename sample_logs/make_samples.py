"""Rebuild the curated sample logs (deterministic: the same code and packages give the same logs).

.venv/bin/python sample_logs/make_samples.py [--out FOLDER]

With `--out`, the logs and weights are written there instead (sample_logs/ is left alone):
`tests/test_sample_logs.py` does that and checks that they are byte for byte the committed ones.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from soccerlog.game import GameConfig, play_game
from soccerlog.metrics import MetricParams
from soccerlog.recording import RecordingSink
from soccerlog.reward import PAPER_WEIGHTS, Weights

HERE = Path(__file__).parent
WEIGHTS = {"equal": Weights.equal(), "paper": PAPER_WEIGHTS}

# name -> (west, east, seconds, seed, weights name, metric params)
SAMPLES = {
    "brian-null-30s": ("brian", "null", 30.0, 0, "equal", MetricParams()),
    "sibhetero-kechze-30s-paper": ("sibhetero", "kechze", 30.0, 1, "paper", MetricParams()),
    "basic-brian-20s-wide": ("basic", "brian", 20.0, 2, "equal", MetricParams(ball_vicinity_radius_m=0.45)),
}


def make_samples(out: Path = HERE) -> list[Path]:
    """Write the weights files and the sample logs into `out` (default: this folder); return the files."""
    (out / "weights").mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    for name, weights in WEIGHTS.items():
        weights_path = out / "weights" / f"{name}.json"
        weights_path.write_text(json.dumps(weights.to_dict(), indent=2) + "\n")
        files.append(weights_path)
    for name, (west, east, seconds, seed, weights_name, params) in SAMPLES.items():
        path = out / f"{name}.mcap"
        path.unlink(missing_ok=True)
        sink = RecordingSink(path, weights=WEIGHTS[weights_name], weights_source=f"{weights_name}.json", params=params)
        result = play_game(GameConfig(west, east, seconds=seconds, seed=seed), sinks=[sink])
        print(f"{path.name}: {west} {result.score_west} - {result.score_east} {east}, {path.stat().st_size} bytes")
        files.append(path)
    return files


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE, help="folder to write into (default: sample_logs/)")
    make_samples(ap.parse_args().out)


if __name__ == "__main__":
    main()
