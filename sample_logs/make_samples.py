"""Rebuild the curated sample logs (deterministic: the same code and packages give the same logs).

.venv/bin/python sample_logs/make_samples.py
"""

from __future__ import annotations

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


def main() -> None:
    for name, weights in WEIGHTS.items():
        (HERE / "weights" / f"{name}.json").write_text(json.dumps(weights.to_dict(), indent=2) + "\n")
    for name, (west, east, seconds, seed, weights_name, params) in SAMPLES.items():
        path = HERE / f"{name}.mcap"
        path.unlink(missing_ok=True)
        sink = RecordingSink(path, weights=WEIGHTS[weights_name], weights_source=f"{weights_name}.json", params=params)
        result = play_game(GameConfig(west, east, seconds=seconds, seed=seed), sinks=[sink])
        print(f"{path.name}: {west} {result.score_west} - {result.score_east} {east}, {path.stat().st_size} bytes")


if __name__ == "__main__":
    main()
