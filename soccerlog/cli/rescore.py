"""`soccerlog rescore`: recompute a log's rewards from its logged states under any weight vectors."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import polars as pl

from soccerlog.cli.logs import open_log, warnings_reported
from soccerlog.errors import UserError
from soccerlog.metrics import MetricParams
from soccerlog.rescore import Rescored, load_weight_sets, rescore_log, write_rescored_log
from soccerlog.reward import SIDES


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "rescore",
        help="recompute a log's rewards under other weights",
        description="Recompute the twelve metrics of each log from its logged states and apply each weight "
        "vector: per log, weights and team, print the shaped return (sum of rewards), the goals and the score "
        "rate. Several --weights (files or folders of *.json) are applied in one pass over each log.",
    )
    p.add_argument("logs", nargs="+", metavar="LOG", help="soccerlog MCAP logs")
    p.add_argument(
        "--weights",
        action="append",
        required=True,
        metavar="W.json|DIR",
        help="weights file or folder of them; repeat for several",
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="rewards.parquet / rewards.csv: the per-tick rewards; out.mcap: a copy of the (one) log "
        "with its reward channels rescored (one weights file)",
    )
    p.add_argument(
        "--default-params",
        action="store_true",
        help="use the default metric parameters instead of the ones each log was recorded with",
    )
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    weights = load_weight_sets(args.weights)
    out = Path(args.output) if args.output else None
    if out is not None:
        if out.suffix not in (".parquet", ".csv", ".mcap"):
            raise UserError(f"-o {out}: unknown output type; use .parquet, .csv or .mcap")
        if out.exists() and not args.force:
            raise UserError(f"{out} exists; pass --force to overwrite it")
        if out.suffix == ".mcap" and (len(args.logs) != 1 or len(weights) != 1):
            raise UserError("-o out.mcap rewrites one log under one weights file")
    params = MetricParams() if args.default_params else None
    results: list[Rescored] = []
    for path in args.logs:
        with warnings_reported("rescore"):
            log = open_log(path)
            results.append(rescore_log(log, weights, params))
        if out is not None and out.suffix == ".mcap":
            write_rescored_log(log, results[-1], out)
    rows = [row for r in results for row in r.summary()]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print_table(rows)
    if out is not None and out.suffix in (".parquet", ".csv"):
        frame = rewards_frame(results, several_logs=len(results) > 1)
        frame.write_parquet(out) if out.suffix == ".parquet" else frame.write_csv(out)
    return 0


def print_table(rows: list[dict]) -> None:
    header = f"{'log':<28} {'weights':<24} {'team':<5} {'return':>12} {'goals':>7} {'score rate':>11}"
    print(header)
    for r in rows:
        log = Path(r["log"]).name
        weights = Path(r["weights"]).name
        goals = f"{r['goals_for']}-{r['goals_against']}"
        print(f"{log:<28.28} {weights:<24.24} {r['team']:<5} {r['return']:>12.3f} {goals:>7} {r['score_rate']:>11.3f}")


def rewards_frame(results: list[Rescored], several_logs: bool) -> pl.DataFrame:
    """The per-tick rewards: tick, west.immediate, west.delayed, west.reward, east.* (+ weights, + log)."""
    frames = []
    for r in results:
        n_w = len(r.weights)
        immediate_by_side = {side: r.immediate(side) for side in SIDES}
        for k, nw in enumerate(r.weights):
            cols: dict[str, object] = {"tick": r.tick}
            for side in SIDES:
                immediate = immediate_by_side[side][:, k]
                cols[f"{side}.immediate"] = immediate
                cols[f"{side}.delayed"] = r.delayed[side]
                cols[f"{side}.reward"] = immediate + r.delayed[side]
            frame = pl.DataFrame(cols)
            if n_w > 1:
                frame = frame.with_columns(pl.lit(nw.name).alias("weights"))
            if several_logs:
                frame = frame.with_columns(pl.lit(r.log_path).alias("log"))
            frames.append(frame)
    return pl.concat(frames, how="diagonal") if frames else pl.DataFrame()
