"""`soccerlog rescore`: recompute a log's rewards from its logged states under any weight vectors."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import polars as pl

from soccerlog.cli.logs import add_strict_option, open_log, require_game, warnings_reported
from soccerlog.cli.options import add_variant_options, variant_from
from soccerlog.infra.errors import UserError
from soccerlog.infra.outputs import atomic_output, check_output, write_frame
from soccerlog.logs.rescore import (
    Rescored,
    check_copy_metric_set,
    load_weight_sets,
    log_variant,
    rescore_log,
    write_rescored_log,
)
from soccerlog.scoring.metrics import MetricParams
from soccerlog.scoring.reward import SIDES

SCORE_RATE_HELP = (
    "The score rate is the paper's Equation 3 from the team's goals for (s_own) and against (s_opp): "
    "s_own * (s_own - s_opp) / (s_own + s_opp) when it wins, s_opp * (s_own - s_opp) / (s_own + s_opp) when "
    "it loses, 0 for a draw (5-0 gives 5, 3-1 gives 1.5, 1-3 gives -1.5)."
)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "rescore",
        help="recompute a log's rewards under other weights",
        description="Recompute the metrics of each log (the twelve; with weights of the extended set, "
        "also the two past them) from its logged states and apply each weight "
        "vector: per log, weights and team, print the shaped return (sum of rewards), the goals and the score "
        "rate. Several --weights (files or folders of *.json) are applied in one pass over each log. "
        + SCORE_RATE_HELP
        + " A damaged log is rescored over the ticks that read back, with a warning; the JSON rows say how "
        "many ticks each return covers (ticks) and how many were lost (ticks_lost).",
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
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists (never one of the LOGs)")
    add_variant_options(p, default_note="default: the reward each log was recorded with")
    add_strict_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    weights = load_weight_sets(args.weights)
    out = None
    if args.output:
        suffix = Path(args.output).suffix
        if suffix not in (".parquet", ".csv", ".mcap"):
            raise UserError(f"-o {args.output}: unknown output type; use .parquet, .csv or .mcap")
        if suffix == ".mcap" and (len(args.logs) != 1 or len(weights) != 1):
            raise UserError("-o out.mcap rewrites one log under one weights file")
        inputs = [*args.logs, *(w.name for w in weights)]
        out = check_output(args.output, force=args.force, inputs=inputs, aside=True)
    params = MetricParams() if args.default_params else None
    with warnings_reported("rescore", strict=args.strict):
        logs = [open_log(path, strict=args.strict) for path in args.logs]  # every log checked before the work
    for log in logs:
        require_game(log, "rescore")
    if out is not None and out.suffix == ".mcap":
        check_copy_metric_set(logs[0], weights[0])
    variants = [variant_from(args, log_variant(log)) for log in logs]  # the options over each log's own reward
    results: list[Rescored] = []
    for log, variant in zip(logs, variants, strict=True):
        with warnings_reported("rescore", strict=args.strict):
            results.append(rescore_log(log, weights, params=params, variant=variant))
    if out is not None:
        with atomic_output(out, force=args.force, inputs=inputs) as tmp:
            if out.suffix == ".mcap":
                with warnings_reported("rescore"):
                    write_rescored_log(logs[0], results[0], tmp)
                wrote = f"wrote {args.logs[0]} rescored under {weights[0].name} to {out}"
            else:
                frame = rewards_frame(results, several_logs=len(results) > 1)
                write_frame(frame, tmp, out.suffix[1:])
                wrote = f"wrote {frame.height} rows x {frame.width} columns to {out}"
    rows = [row for r in results for row in r.summary()]
    if args.json:
        print(json.dumps(rows, indent=2, allow_nan=False))
    else:
        print_table(rows)
    if out is not None:  # on stderr under --json, which keeps stdout one JSON document
        print(wrote, file=sys.stderr if args.json else sys.stdout)
    return 0


def distinct_names(paths: list[str]) -> dict[str, str]:
    """Each path's shortest trailing part that tells it from the others (its name when that is enough).

    >>> distinct_names(["a/w.json", "b/w.json", "c/x.json"])
    {'a/w.json': 'a/w.json', 'b/w.json': 'b/w.json', 'c/x.json': 'x.json'}
    """
    parts = {p: Path(p).parts for p in dict.fromkeys(paths)}
    out = {}
    for p, own in parts.items():
        for n in range(1, len(own) + 1):
            tail = own[-n:]
            if all(other[-n:] != tail for q, other in parts.items() if q != p) or n == len(own):
                out[p] = str(Path(*tail))
                break
    return out


def print_table(rows: list[dict[str, Any]]) -> None:
    """The summary as a text table: whole log and weights names (told apart where two files share a name)."""
    logs = distinct_names([r["log"] for r in rows])
    weights = distinct_names([r["weights"] for r in rows])
    log_w = max([3, *(len(v) for v in logs.values())])
    w_w = max([7, *(len(v) for v in weights.values())])
    print(f"{'log':<{log_w}}  {'weights':<{w_w}}  {'team':<5} {'return':>12} {'goals':>7} {'score rate':>11}")
    for r in rows:
        goals = f"{r['goals_for']}-{r['goals_against']}"
        print(
            f"{logs[r['log']]:<{log_w}}  {weights[r['weights']]:<{w_w}}  {r['team']:<5} {r['return']:>12.3f} "
            f"{goals:>7} {r['score_rate']:>11.3f}"
        )


def rewards_frame(results: list[Rescored], *, several_logs: bool) -> pl.DataFrame:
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
                cols[f"{side}.delayed"] = r.goal(side)
                cols[f"{side}.reward"] = immediate + r.goal(side)
            frame = pl.DataFrame(cols)
            if n_w > 1:
                frame = frame.with_columns(pl.lit(nw.name).alias("weights"))
            if several_logs:
                frame = frame.with_columns(pl.lit(r.log_path).alias("log"))
            frames.append(frame)
    return pl.concat(frames, how="diagonal") if frames else pl.DataFrame()
