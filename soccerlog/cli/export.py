"""`soccerlog export LOG -o steps.parquet|steps.csv`: the per-tick table of a game log."""

from __future__ import annotations

import argparse
from pathlib import Path

import recorder
from soccerlog.cli.logs import open_log, warnings_reported
from soccerlog.errors import UserError

FORMATS = {".parquet": "parquet", ".pq": "parquet", ".csv": "csv"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help="write a log's per-tick table (state, metrics, rewards) as Parquet or CSV",
        description=(
            "Write the per-tick table of a soccerlog game log: one row per tick with tick, t, ball and "
            "robot positions and headings, score, goal, both teams' twelve metrics and possession state, "
            "and both rewards (docs: spec/metrics.md, 'Per-tick table'). Channels the log lacks leave "
            "their columns out (with a note); a damaged log exports what is readable, with warnings."
        ),
    )
    p.add_argument("log", metavar="LOG", help="the .mcap game log")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="output file: .parquet or .csv")
    p.add_argument("--format", choices=("parquet", "csv"), help="output format (default: from the output's extension)")
    p.add_argument(
        "--table",
        choices=("steps", "decisions"),
        default="steps",
        help="steps: the per-tick table (default); decisions: the learners' decisions, one row each "
        "(tick, t, robot, team, player, state, action, action_name, reward, epsilon, x, y)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    out = Path(args.output)
    fmt = args.format or FORMATS.get(out.suffix.lower())
    if fmt is None:
        raise UserError(f"cannot tell the format of {out} from its extension; use .parquet or .csv, or --format")
    if not out.parent.is_dir():
        raise UserError(f"output directory {out.parent} does not exist")
    if out.exists() and out.resolve() == Path(args.log).resolve():
        raise UserError("the output would overwrite the log itself")
    with warnings_reported("export"):
        log = open_log(args.log)
        if args.table == "decisions" and not log.has(recorder.schema.TOPIC_DECISIONS):
            raise UserError(f"{args.log} has no learner decisions (/learner/decisions); it is not a learner's game")
        frame = log.steps_frame() if args.table == "steps" else log.decisions_frame()
    try:
        if fmt == "parquet":
            frame.write_parquet(out)
        else:
            frame.write_csv(out)
    except OSError as exc:
        raise UserError(f"cannot write {out}: {exc.strerror or exc}") from exc
    print(f"wrote {frame.height} rows x {frame.width} columns to {out}")
    return 0
