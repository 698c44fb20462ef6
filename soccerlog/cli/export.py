"""`soccerlog export LOG -o steps.parquet|steps.csv`: the per-tick table of a game log."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import recorder
from soccerlog.cli.logs import add_strict_option, open_log, require_game, warnings_reported
from soccerlog.infra.errors import UserError
from soccerlog.infra.outputs import atomic_output, check_output, write_frame
from soccerlog.logs.damage import describe_damage

FORMATS = {".parquet": "parquet", ".pq": "parquet", ".csv": "csv"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "export",
        help="write a log's per-tick table (state, metrics, rewards) as Parquet or CSV",
        description=(
            "Write the per-tick table of a soccerlog game log: one row per tick with tick, t, ball and "
            "robot positions and headings, score, goal, both teams' twelve metrics and possession state, "
            "and both rewards (the columns are listed in recorder/FORMAT.md, 'The per-tick table'). Channels "
            "the log lacks leave their columns out (with a note). A damaged log exports what is readable: "
            "ticks whose state is lost have no row, values of a damaged channel are empty (null) cells, and "
            "a warning names the missing ticks."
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
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists (never the LOG)")
    add_strict_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    out = Path(args.output)
    fmt = args.format or FORMATS.get(out.suffix.lower())
    if fmt is None:
        raise UserError(f"cannot tell the format of {out} from its extension; use .parquet or .csv, or --format")
    out = check_output(out, force=args.force, inputs=[args.log])
    with warnings_reported("export", strict=args.strict):
        log = open_log(args.log, strict=args.strict)
        require_game(log, "export")
        if args.table == "decisions" and not log.has(recorder.schema.TOPIC_DECISIONS):
            raise UserError(f"{args.log} has no learner decisions (/learner/decisions); it is not a learner's game")
        frame = log.steps_frame() if args.table == "steps" else log.decisions_frame()
    damage = describe_damage(log, log.states().tick if args.table == "decisions" else frame["tick"].to_numpy())
    nulls = {c: n for c, n in zip(frame.columns, frame.null_count().row(0), strict=True) if n and c != "goal"}
    if args.table == "decisions":
        nulls.pop("action_name", None)
    with atomic_output(out, force=args.force) as tmp:
        write_frame(frame, tmp, fmt)
    print(f"wrote {frame.height} rows x {frame.width} columns to {out}")
    if damage.damaged:
        print(f"soccerlog export: warning: {damage.note()}; those ticks have no row", file=sys.stderr)
    if nulls:
        worst = max(nulls.values())
        print(
            f"soccerlog export: warning: {len(nulls)} columns have empty cells (up to {worst} rows) where "
            "their channel's ticks were lost",
            file=sys.stderr,
        )
    return 0
