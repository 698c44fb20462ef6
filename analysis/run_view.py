"""A GA run directory as a Rerun recording: the fitness of every individual per generation, the best and
mean per generation, the best weights so far, and the best individual's evaluation game on the field.

It reads the run log ``RUN_DIR/run.mcap`` (``/evolve/individuals`` and ``/evolve/generations``) and the
best individual's first evaluation log, found by the run directory's naming
(``g<generation>/i<index>-eval-*.mcap``, see ``soccerlog/evolve/fitness.py``; the folder's names:
``soccerlog.logs.folders``), through ``recorder`` only.
Generations are on a ``generation`` timeline; the game keeps its ``tick`` and ``sim_time`` timelines.

Entities: ``fitness/individuals/i<index>`` (one point per generation), ``fitness/{best,mean,best_so_far}``
(lines), ``weights/best_so_far`` (a bar chart per generation, the twelve weights in canonical order, with
``weights/names`` naming the bars), and the game's entities of ``analysis/view/send.py``.
"""

from __future__ import annotations

import os
import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

import recorder
from analysis.view.game import GameData, open_log
from analysis.view.layout import game_blueprint
from analysis.view.outputs import write_stream
from analysis.view.send import APPLICATION_ID, send_game
from recorder.arrays import GenerationArrays, IndividualArrays
from soccerlog.infra.errors import UserError
from soccerlog.logs.folders import RUN_LOG, generation_dir
from soccerlog.scoring.metrics import METRIC_NAMES

TIMELINE_GENERATION = "generation"


@dataclass(frozen=True)
class RunData:
    name: str
    individuals: IndividualArrays
    generations: GenerationArrays
    best_game: GameData | None
    best_game_path: Path | None

    @classmethod
    def from_dir(cls, run_dir: str | os.PathLike[str]) -> RunData:
        run_dir = Path(run_dir)
        path = run_dir / RUN_LOG
        if not path.exists():
            raise UserError(f"{run_dir} is not a GA run directory (no {RUN_LOG})")
        try:
            log = recorder.open(path)
        except recorder.LogError as exc:
            raise UserError(str(exc)) from None
        ind, gen = log.individuals(), log.generations()
        if len(gen) == 0:
            raise UserError(f"{path} holds no finished generation yet")
        g, i = int(gen.best_generation[-1]), int(gen.best_index[-1])
        games = sorted((run_dir / generation_dir(g)).glob(f"i{i:02d}-eval-*.mcap"))
        best = open_log(games[0]) if games else None
        return cls(run_dir.name, ind, gen, best, games[0] if games else None)


def send_run(data: RunData, rec: rr.RecordingStream) -> None:
    """Log the run (and the best individual's game, if found) into ``rec``, in bulk."""
    ind, gen = data.individuals, data.generations
    for index in np.unique(ind.index):
        sel = ind.index == index
        path = f"fitness/individuals/i{int(index):02d}"
        rec.log(path, rr.SeriesPoints(colors=[120, 120, 120], marker_sizes=3.0, markers="circle"), static=True)
        rec.send_columns(
            path,
            indexes=[rr.TimeColumn(TIMELINE_GENERATION, sequence=ind.generation[sel])],
            columns=rr.Scalars.columns(scalars=ind.fitness[sel]),
        )
    colours = {"best": [230, 120, 30], "mean": [60, 120, 220], "best_so_far": [40, 170, 80]}
    for name, colour in colours.items():
        rec.log(f"fitness/{name}", rr.SeriesLines(colors=colour, names=name.replace("_", " "), widths=2.0), static=True)
        rec.send_columns(
            f"fitness/{name}",
            indexes=[rr.TimeColumn(TIMELINE_GENERATION, sequence=gen.generation)],
            columns=rr.Scalars.columns(scalars=getattr(gen, name)),
        )
    rec.log("weights/names", rr.TextDocument("Bars in order: " + ", ".join(METRIC_NAMES)), static=True)
    for k in range(len(gen)):
        rec.set_time(TIMELINE_GENERATION, sequence=int(gen.generation[k]))
        rec.log("weights/best_so_far", rr.BarChart(gen.best_weights[k], color=[40, 170, 80]))
    rec.reset_time()
    if data.best_game is not None:
        send_game(data.best_game, rec)


def run_blueprint(data: RunData) -> rrb.Blueprint:
    """Fitness and weights on the left, the best individual's game (field and rewards) on the right."""
    fitness = rrb.TimeSeriesView(
        name="Fitness of every individual; best, mean, best so far",
        origin="/fitness",
        plot_legend=rrb.PlotLegend(corner="LeftTop", visible=True),
    )
    weights = rrb.BarChartView(name="Best weights so far (canonical metric order)", origin="/weights/best_so_far")
    names = rrb.TextDocumentView(name="Metrics", origin="/weights/names")
    left = rrb.Vertical(fitness, weights, names, row_shares=[3, 3, 1])
    if data.best_game is None:
        return rrb.Blueprint(left, rrb.TimePanel(timeline=TIMELINE_GENERATION))
    game = game_blueprint(data.best_game)
    field = list(game.root_container.contents)[0]  # the game layout's left column: field and events
    return rrb.Blueprint(
        rrb.Horizontal(left, field, column_shares=[2, 3]), rrb.TimePanel(timeline=TIMELINE_GENERATION, state="expanded")
    )


def save_run_rrd(data: RunData, path: str | os.PathLike[str]) -> Path:
    out = Path(path)
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=uuid.uuid4())
    rec.send_recording_name(f"GA run {data.name}")
    stream = rec.binary_stream()  # type: ignore[misc]  # rerun-sdk's annotation of this method is wrong
    rec.send_blueprint(run_blueprint(data), make_active=False, make_default=True)
    send_run(data, rec)
    write_stream(stream, out)
    rec.disconnect()
    return out
