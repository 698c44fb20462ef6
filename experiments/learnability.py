"""A reward the learner can learn from (issue 18, docs/learning.md): resumable, every game recorded.

    .venv/bin/python experiments/learnability.py -o runs/learnability [--part data|offline|online|all]
        [--datasets 10] [--workers 2] [--only VARIANT ...]

- data: behaviour games of random actions (the learning team's ``random`` mode, every decision logged),
  600 s each, against null, brian and schemademo, one per side and opponent per dataset: ``--datasets``
  independent datasets (seeds ``10000 d + ...``), the data offline relearning sweeps over.
- offline: each reward variant (``VARIANTS``: weights and learner settings) learned offline from each
  dataset with ``learn_offline`` (the same updates as online training): one policy per dataset, so
  intervals are over independent policies. Each policy is evaluated greedy in 8 games of 200 s, one per
  side and seed against null and brian (evaluation seeds ``5000 + 2 k``, ``5000 + 2 k + 1`` for policy
  k; the reference teams random and fixed:attack play the same games).
- online: the variants named by ``--online`` trained online by ``soccerlog train`` itself, ``TRAIN_GAMES``
  600-s games in sequence (against the three opponents in turn), one policy per training seed k.

Everything lands under OUT (data/, policies/, train/, eval/), `results.parquet` (one row per evaluation
game) and `summary.md`. Rerun it to continue: finished logs are read back, not played again.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import polars as pl

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from soccerlog.cli.script import at_least, known_names, run_script, script_parser  # noqa: E402
from soccerlog.infra.outputs import atomic_file, writable_folder  # noqa: E402
from soccerlog.infra.pool import run_tasks  # noqa: E402
from soccerlog.learn.actions import Action  # noqa: E402
from soccerlog.learn.evaluate import EvalGame, evaluate  # noqa: E402
from soccerlog.learn.games import PolicySpec, parse_policy, play_policy  # noqa: E402
from soccerlog.learn.offline import learn_offline, write_policy_log  # noqa: E402
from soccerlog.learn.policy import load_policy  # noqa: E402
from soccerlog.learn.qlearning import LearnerSettings  # noqa: E402
from soccerlog.learn.state import N_BITS, project_states  # noqa: E402
from soccerlog.scoring.metric_sets import EXTENDED  # noqa: E402
from soccerlog.scoring.reward import PAPER_WEIGHTS, Weights  # noqa: E402
from soccerlog.stats import mean_ci, t_cdf, welch  # noqa: E402

OPPONENTS = ("null", "brian", "schemademo")
EVAL_OPPONENTS = ("null", "brian")
DATA_SECONDS = 600.0
EVAL_SECONDS = 200.0
TRAIN_GAMES = 10
WEIGHTS = {
    "paper": PAPER_WEIGHTS,
    "equal": Weights.equal(),
    "zero": Weights(np.zeros(12)),
    # the extended metric set (docs/learning.md "Metrics past the twelve"): the ball's progress alone, weight 1
    "progress": Weights(np.eye(EXTENDED.n)[EXTENDED.names.index("ballProgress")]),
}


@dataclass(frozen=True)
class Variant:
    """A reward variant: weights and learner settings (``LearnerSettings.changed`` assignments)."""

    name: str
    weights: str
    settings: tuple[str, ...] = field(default_factory=tuple)
    question: str = ""

    def learner(self) -> LearnerSettings:
        return LearnerSettings().changed(list(self.settings))


def _v(question: str, name: str, weights: str, *settings: str) -> Variant:
    return Variant(name, weights, tuple(settings), question)


#: In the order they are measured (the most informative first, so a partial run says most).
VARIANTS: tuple[Variant, ...] = (
    _v("reference", "paper-team", "paper"),
    _v("reference", "paper-diff", "paper", "credit=difference"),
    _v("goal", "paper-team-g100", "paper", "goal_weight=100"),
    _v("goal", "goals-team", "zero"),
    _v("scorer", "paper-diff-scorer-g1", "paper", "credit=difference", "goal_credit=scorer"),
    _v("scorer", "paper-diff-scorer-g100", "paper", "credit=difference", "goal_credit=scorer", "goal_weight=100"),
    _v("scorer", "goals-scorer", "zero", "goal_credit=scorer"),
    _v("potential", "paper-team-pot", "paper", "shaping=potential"),
    _v("potential", "paper-diff-pot", "paper", "credit=difference", "shaping=potential"),
    _v("potential", "paper-team-pot-g100", "paper", "shaping=potential", "goal_weight=100"),
    _v(
        "potential",
        "paper-diff-pot-scorer-g100",
        "paper",
        "credit=difference",
        "shaping=potential",
        "goal_credit=scorer",
        "goal_weight=100",
    ),
    _v("goal", "paper-team-g10", "paper", "goal_weight=10"),
    _v("goal", "paper-team-g1000", "paper", "goal_weight=1000"),
    _v("goal", "paper-diff-g100", "paper", "credit=difference", "goal_weight=100"),
    _v("state", "paper-diff-region", "paper", "credit=difference", "state_encoding=region"),
    _v("state", "paper-diff-regionball", "paper", "credit=difference", "state_encoding=region_ball"),
    _v("state", "goals-scorer-regionball", "zero", "goal_credit=scorer", "state_encoding=region_ball"),
    _v(
        "state",
        "paper-diff-pot-regionball",
        "paper",
        "credit=difference",
        "shaping=potential",
        "state_encoding=region_ball",
    ),
    _v(
        "state",
        "paper-diff-scorer-g100-regionball",
        "paper",
        "credit=difference",
        "goal_credit=scorer",
        "goal_weight=100",
        "state_encoding=region_ball",
    ),
    _v("horizon", "goals-team-d099", "zero", "discount=0.99"),
    _v("horizon", "goals-scorer-d099", "zero", "goal_credit=scorer", "discount=0.99"),
    _v(
        "horizon",
        "paper-diff-scorer-g100-d099",
        "paper",
        "credit=difference",
        "goal_credit=scorer",
        "goal_weight=100",
        "discount=0.99",
    ),
    _v("horizon", "paper-diff-pot-d099", "paper", "credit=difference", "shaping=potential", "discount=0.99"),
    # n-step returns (n decisions of 0.5 s; 0: Monte-Carlo, to the game's end)
    _v("horizon", "paper-diff-n4", "paper", "credit=difference", "n_step=4"),
    _v("horizon", "paper-diff-n20", "paper", "credit=difference", "n_step=20"),
    _v("horizon", "paper-team-n20", "paper", "n_step=20"),
    _v("horizon", "goals-scorer-n20", "zero", "goal_credit=scorer", "n_step=20"),
    _v("horizon", "paper-diff-mc", "paper", "credit=difference", "n_step=0"),
    # decision timing (issue 25, docs/learning.md "Decisions at the ball"): the clock at 1 and 2 s (paper-diff is
    # 0.5 s), and event decisions with the others' clock at 1 s and at 0.5 s (the ball player's cap 5 s)
    _v("timing", "paper-diff-c20", "paper", "credit=difference", "decision_ticks=20"),
    _v("timing", "paper-diff-c40", "paper", "credit=difference", "decision_ticks=40"),
    _v("timing", "paper-diff-events", "paper", "credit=difference", "decision_timing=events", "decision_ticks=20"),
    _v("timing", "paper-diff-events-c10", "paper", "credit=difference", "decision_timing=events"),
    # metrics past the twelve (issue 25, item 2; docs/learning.md "Metrics past the twelve"): `learns` (difference
    # credit) paid the ball's progress toward the goal as a potential, credited to the learner at the ball, with
    # the goal to its scorer at 10 (VMAS's ratio, goal 10x the progress of a whole attack) or 1 (at the shaping)
    _v(
        "progress",
        "progress-diff-ball-g10",
        "progress",
        "credit=difference",
        "progress_credit=ball",
        "shaping=potential",
        "goal_credit=scorer",
        "goal_weight=10",
    ),
    _v(  # the same paid as VMAS pays it: the undiscounted difference (the discount's charge on the level gone)
        "progress",
        "progress-diff-ball-g10-d1",
        "progress",
        "credit=difference",
        "progress_credit=ball",
        "shaping=potential",
        "shaping_discount=1",
        "goal_credit=scorer",
        "goal_weight=10",
    ),
    _v(
        "progress",
        "progress-diff-ball-g1",
        "progress",
        "credit=difference",
        "progress_credit=ball",
        "shaping=potential",
        "goal_credit=scorer",
    ),
)
#: The paired comparison of the timing variants (the same training seeds and evaluation games) is against this.
PAIRED_BASE = "online:paper-diff-c20"
REFERENCES = ("random", "fixed:attack")


def data_paths(out: Path, d: int) -> list[tuple[Path, str, str, int]]:
    """Dataset d's behaviour games: (path, opponent, side, seed)."""
    rows = []
    for i, opp in enumerate(OPPONENTS):
        for j, side in enumerate(("west", "east")):
            seed = 10000 * d + 10 * i + j
            rows.append((out / "data" / f"d{d:02d}" / f"random-{opp}-{side}-s{seed}.mcap", opp, side, seed))
    return rows


def _play_data(args: tuple[str, str, str, int]) -> str:
    path, opp, side, seed = args
    play_policy(
        parse_policy("random"),
        opponent=opp,
        side=side,  # type: ignore[arg-type]  # "west" or "east" by construction
        seconds=DATA_SECONDS,
        seed=seed,
        path=path,
        background=False,
        force=True,
    )
    return path


def eval_games(label: str, k: int, out: Path) -> list[EvalGame]:
    return [
        EvalGame(
            opponent=opp,
            side=side,
            seed=seed,
            seconds=EVAL_SECONDS,
            path=str(out / "eval" / label / f"{opp}-{side}-s{seed}.mcap"),
        )
        for opp in EVAL_OPPONENTS
        for side in ("west", "east")
        for seed in (5000 + 2 * k, 5000 + 2 * k + 1)
    ]


def _offline(args: tuple[Variant, int, str]) -> str:
    """Learn variant v from dataset d (or read its policy log back); returns the policy log's path."""
    v, d, out_s = args
    out = Path(out_s)
    path = out / "policies" / v.name / f"d{d:02d}.mcap"
    if path.exists():
        return str(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    logs = [p for p, *_ in data_paths(out, d)]
    policy = learn_offline(logs, WEIGHTS[v.weights], settings=v.learner())
    with atomic_file(path) as tmp:
        write_policy_log(tmp, policy, variant=v.name)
    return str(path)


def _online(args: tuple[Variant, int, str]) -> str:
    """Train variant v online as a user would: ``soccerlog train --games TRAIN_GAMES --opponent
    null,brian,schemademo --set ...`` from training seed 20000 + 100 k; returns the last log (the policy).
    An unfinished sequence is trained again from its start."""
    v, k, out_s = args
    out = Path(out_s)
    path = out / "train" / v.name / f"k{k:02d}" / "train.mcap"
    if path.exists():
        return str(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    weights = out / "weights" / f"{v.weights}.json"
    argv = ["train", "--weights", str(weights), "--games", str(TRAIN_GAMES), "--opponent", ",".join(OPPONENTS)]
    argv += ["--seconds", f"{DATA_SECONDS:g}", "--seed", str(20000 + 100 * k), "--quiet", "--force", "-o", str(path)]
    for a in v.settings:
        argv += ["--set", a]
    done = subprocess.run([str(Path(sys.executable).parent / "soccerlog"), *argv], capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"train {v.name} k={k} exited {done.returncode}: {done.stderr.strip()[-300:]}")
    return str(path)


def _eval(args: tuple[str, str, int, str]) -> list[dict]:
    label, source, k, out_s = args
    out = Path(out_s)
    spec = parse_policy(source) if source in REFERENCES else PolicySpec(source, "greedy", load_policy(source))
    games = eval_games(label, k, out)
    Path(games[0].path).parent.mkdir(parents=True, exist_ok=True)
    rows = []
    for r in evaluate(spec, games):
        rows.append({"label": label, "k": k, **r.to_dict()})
    return rows


def policy_values(path: str) -> dict[str, float]:
    """What a policy's values separate: in visited states where the learner is closest to the ball, the share
    whose greedy action is attack and the mean Q gap attack - best pass; over all visited cells, the share
    greedy on each action."""
    p = load_policy(path)
    q, visits = p.tables.q, p.tables.visits
    states = np.unique(project_states(np.arange(q.shape[1]), p.settings.state_encoding))
    q, visits = q[:, states], visits[:, states]
    seen = visits.sum(axis=-1) > 0
    greedy = q.argmax(axis=-1)
    closest = (states % N_BITS & 4) > 0
    sel = seen & closest[None, :]
    out = {f"greedy_{a.name.lower()}": float((greedy[seen] == a).mean()) if seen.any() else math.nan for a in Action}
    if sel.any():
        gap = q[..., Action.ATTACK] - np.maximum(q[..., Action.PASS_CLOSEST], q[..., Action.PASS_FORWARD])
        out["ball_greedy_attack"] = float((greedy[sel] == Action.ATTACK).mean())
        out["ball_gap_attack_pass"] = float(gap[sel].mean())
    return out


def run(
    out: Path, parts: Sequence[str], *, datasets: int, workers: int, only: Sequence[str], online: Sequence[str] = ()
) -> None:
    t0 = time.perf_counter()
    variants = [v for v in VARIANTS if not only or v.name in only]
    if "data" in parts or "offline" in parts:
        todo = [
            (str(p), opp, side, seed)
            for d in range(datasets)
            for p, opp, side, seed in data_paths(out, d)
            if not p.exists()
        ]
        for d in range(datasets):
            (out / "data" / f"d{d:02d}").mkdir(parents=True, exist_ok=True)
        print(f"data: {len(todo)} behaviour games to play", flush=True)
        for i, _ in enumerate(run_tasks(_play_data, todo, workers)):
            if (i + 1) % 10 == 0:
                print(f"data: {i + 1}/{len(todo)} ({time.perf_counter() - t0:.0f} s)", flush=True)
    refs = [(label, label, k, str(out)) for label in REFERENCES for k in range(datasets)]
    rows: list[dict] = []
    for batch in run_tasks(_eval, refs, workers):
        rows += batch
    save(out, rows, {})
    values: dict[tuple[str, int], dict[str, float]] = {}
    if "offline" in parts:
        for v in variants:
            paths = run_tasks(_offline, [(v, d, str(out)) for d in range(datasets)], workers)
            tasks = [(v.name, p, int(Path(p).stem[1:]), str(out)) for p in paths]
            for batch in run_tasks(_eval, tasks, workers):
                rows += batch
            for p in paths:
                values[(v.name, int(Path(p).stem[1:]))] = policy_values(p)
            save(out, rows, values)
            print(f"offline {v.name}: done ({time.perf_counter() - t0:.0f} s)", flush=True)
    if "online" in parts:
        (out / "weights").mkdir(exist_ok=True)
        for name, w in WEIGHTS.items():
            (out / "weights" / f"{name}.json").write_text(json.dumps(w.to_dict(), indent=2) + "\n")
        for v in [v for name in online for v in VARIANTS if v.name == name]:
            paths = run_tasks(_online, [(v, k, str(out)) for k in range(datasets)], workers)
            label = f"online:{v.name}"
            tasks = [(label, p, int(Path(p).parent.name[1:]), str(out)) for p in paths]
            for batch in run_tasks(_eval, tasks, workers):
                rows += batch
            for p in paths:
                values[(label, int(Path(p).parent.name[1:]))] = policy_values(p)
            save(out, rows, values)
            print(f"online {v.name}: done ({time.perf_counter() - t0:.0f} s)", flush=True)


#: The variants confirmed by online training by default (``--online`` names others).
ONLINE: tuple[str, ...] = ("paper-team", "paper-diff-pot", "paper-diff-scorer-g100")


def save(out: Path, rows: list[dict], values: dict[tuple[str, int], dict[str, float]]) -> None:
    if not rows:
        return
    frame = pl.DataFrame(rows).select(
        "label", "k", "opponent", "side", "seed", "goals_for", "goals_against", "score_rate"
    )
    frame = _merged(out / "results.parquet", frame)  # a run of some parts keeps the other parts' rows
    frame.write_parquet(out / "results.parquet")
    vals = pl.DataFrame([{"label": lab, "k": k, **v} for (lab, k), v in values.items()]) if values else None
    if vals is not None:
        vals = _merged(out / "values.parquet", vals)
        vals.write_parquet(out / "values.parquet")
    elif (out / "values.parquet").exists():
        vals = pl.read_parquet(out / "values.parquet")
    (out / "summary.md").write_text(summary(frame, vals))


def _merged(path: Path, new: pl.DataFrame) -> pl.DataFrame:
    """`new` with the rows of the file at `path` whose labels `new` does not have."""
    if not path.exists():
        return new
    old = pl.read_parquet(path)
    return pl.concat([old.filter(~pl.col("label").is_in(new["label"].unique().to_list())), new], how="diagonal")


def _fmt_ci(xs: list[float]) -> str:
    m = sum(xs) / len(xs)
    lo, hi = mean_ci(xs)
    return f"{m:.2f} [{lo:.2f}, {hi:.2f}]"


def per_policy(frame: pl.DataFrame) -> pl.DataFrame:
    """Each policy's null+brian score rate: the sum over the two opponents of its mean score rate."""
    return (
        frame.group_by("label", "k", "opponent")
        .agg(pl.col("score_rate").mean())
        .group_by("label", "k")
        .agg(pl.col("score_rate").sum().alias("null_brian"), pl.len().alias("n_opp"))
        .sort("label", "k")
    )


def summary(frame: pl.DataFrame, values: pl.DataFrame | None) -> str:
    pol = per_policy(frame)
    by = {lab: pol.filter(pl.col("label") == lab)["null_brian"].to_list() for lab in pol["label"].unique()}
    rnd, att = by.get("random", []), by.get("fixed:attack", [])
    lines = [
        "| variant | n | null+brian [95% CI] | vs random (diff, Welch p) | vs fixed:attack / 2 | "
        "greedy attack (ball) | Q attack - pass (ball) |",
        "|---|---|---|---|---|---|---|",
    ]
    order = [*REFERENCES, *[v.name for v in VARIANTS], *[f"online:{v.name}" for v in VARIANTS]]
    for lab in order:
        xs = by.get(lab)
        if not xs:
            continue
        cmp_r = cmp_a = ""
        if lab != "random" and len(rnd) > 1 and len(xs) > 1:
            w = welch(xs, rnd)
            cmp_r = f"{w.diff:+.2f}, p = {w.p:.3g}"
        if lab not in REFERENCES and len(att) > 1 and len(xs) > 1:
            half = [a / 2 for a in att]
            w = welch(xs, half)
            cmp_a = f"{w.diff:+.2f}, p = {w.p:.3g}"
        g = gap = ""
        if values is not None and "ball_greedy_attack" in values.columns:
            vv = values.filter(pl.col("label") == lab)
            ga, gp = (vv[c].mean() if len(vv) else None for c in ("ball_greedy_attack", "ball_gap_attack_pass"))
            if isinstance(ga, float) and isinstance(gp, float):  # (region only: no "closest to the ball" state)
                g, gap = f"{ga:.2f}", f"{gp:+.3g}"
        lines.append(f"| {lab} | {len(xs)} | {_fmt_ci(xs)} | {cmp_r} | {cmp_a} | {g} | {gap} |")
    paired = paired_lines(by)
    side = (
        frame.filter(pl.col("label").is_in(list(REFERENCES)))
        .group_by("label", "opponent", "side")
        .agg(pl.col("goals_for").mean().alias("goals_for"), pl.col("goals_against").mean().alias("goals_against"))
        .sort("label", "opponent", "side")
    )
    side_lines = ["| reference | opponent | side | goals for | goals against |", "|---|---|---|---|---|"]
    for r in side.iter_rows(named=True):
        side_lines.append(
            f"| {r['label']} | {r['opponent']} | {r['side']} | {r['goals_for']:.2f} | {r['goals_against']:.2f} |"
        )
    return "\n".join(["# Learnability", "", *lines, "", *paired, "## By side (reference teams)", "", *side_lines, ""])


def paired(xs: Sequence[float], ys: Sequence[float]) -> tuple[float, tuple[float, float], float]:
    """The mean of the differences x_k - y_k, its 95% t interval and the two-sided paired t test's p."""
    d = np.asarray(xs, dtype=np.float64) - np.asarray(ys, dtype=np.float64)
    m, sd = float(d.mean()), float(d.std(ddof=1))
    if sd == 0.0:
        return m, (m, m), 1.0 if m == 0.0 else 0.0
    t = m / (sd / math.sqrt(d.size))
    return m, mean_ci(d), float(2.0 * (1.0 - t_cdf(abs(t), d.size - 1)))


def paired_lines(by: dict[str, list[float]]) -> list[str]:
    """The timing variants against ``PAIRED_BASE``, policy k against policy k (per-policy lists are in k order)."""
    base = by.get(PAIRED_BASE, [])
    labels = [f"online:{v.name}" for v in VARIANTS if v.question == "timing"] + ["online:paper-diff"]
    rows = []
    for lab in labels:
        xs = by.get(lab, [])
        n = min(len(xs), len(base))
        if lab == PAIRED_BASE or n < 2:
            continue
        m, (lo, hi), p = paired(xs[:n], base[:n])
        rows.append(f"| {lab} | {n} | {m:+.2f} [{lo:.2f}, {hi:.2f}] | {p:.3g} |")
    if not rows:
        return []
    head = [f"## Paired with {PAIRED_BASE} (training seed k against k, the same evaluation games)", ""]
    return [*head, "| variant | n | difference [95% CI] | paired t p |", "|---|---|---|---|", *rows, ""]


def main() -> int:
    ap = script_parser(__doc__)
    ap.add_argument("-o", "--output", type=Path, required=True)
    ap.add_argument("--part", choices=("data", "offline", "online", "all"), default="all")
    ap.add_argument("--datasets", type=at_least(1), default=10, help="datasets, so policies per variant (default 10)")
    ap.add_argument("--workers", type=at_least(1), default=2)
    ap.add_argument("--only", nargs="*", default=[], help="variant names to run offline (default all)")
    ap.add_argument("--online", nargs="*", default=list(ONLINE), help="variant names to train online")
    a = ap.parse_args()
    names = [v.name for v in VARIANTS]
    only, online = known_names("--only", a.only, names), known_names("--online", a.online, names)
    parts = ("data", "offline", "online") if a.part == "all" else (a.part,)
    writable_folder(a.output, "-o")
    run(a.output, parts, datasets=a.datasets, workers=a.workers, only=only, online=online)
    return 0


if __name__ == "__main__":
    raise SystemExit(run_script(main))
