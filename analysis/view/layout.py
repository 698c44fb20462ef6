"""The viewer's layout for a game: :func:`game_blueprint`, the field large on the left (events below it), the
rewards, the score and the metrics on the right, over the entities :mod:`analysis.view.send` logs."""

from __future__ import annotations

from typing import Literal

import rerun as rr
import rerun.blueprint as rrb
import rerun.blueprint.encodings as rrbe

from analysis.view.field import FieldGeometry
from analysis.view.game import GameData
from analysis.view.send import METRIC_GROUPS, TIMELINE_TIME

__all__ = ["game_blueprint"]

FIELD_BACKGROUND = (34, 96, 52)

# Fixed y ranges of the groups' plots (the metrics' ranges, a little margin); None: fit the data.
_GROUP_RANGE: dict[str, tuple[float, float] | None] = {
    "occupancy": (-1.1, 1.1),
    "separation": (-0.05, 1.05),
    "hull": None,
    "possession": (-1.1, 1.1),
}


def game_blueprint(
    data: GameData | None = None,
    *,
    window_s: float = 30.0,
    play_state: Literal["paused", "playing", "following"] | None = None,
    metrics_tab: int = 0,
) -> rrb.Blueprint:
    """The layout: the field view large on the left (events below it); on the right the rewards, the score
    and the twelve metrics, one plot per metric with both teams, in tabs by group (:data:`METRIC_GROUPS`).

    The plots show the last ``window_s`` seconds of simulated time before the time cursor (pan or zoom out
    for the rest of the game); ``play_state`` ("paused", "playing", "following") sets the time panel's
    initial state (default: the viewer's choice, which plays a file from the start); ``metrics_tab`` is the
    metric group shown first (an index into :data:`METRIC_GROUPS`)."""
    window = rrb.TimeAxis(  # the plots: the last window_s seconds before the cursor
        view_range=rr.TimeRange(
            start=rr.TimeRangeBoundary.cursor_relative(seconds=-window_s),
            end=rr.TimeRangeBoundary.cursor_relative(seconds=window_s / 10),
        )
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(_field_view(data), _events_view(), row_shares=[5, 1]),
            rrb.Vertical(
                _rewards_view(window), _score_view(), _metrics_tabs(window, metrics_tab), row_shares=[2, 1, 4]
            ),
            column_shares=[3, 2],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE_TIME, play_state=play_state),
    )


def _field_view(data: GameData | None) -> rrb.Spatial2DView:
    """The field, titled with the game, a little margin around it."""
    g = data.geometry if data is not None else FieldGeometry()
    title = data.title if data is not None else "soccerlog"
    margin = 0.1
    return rrb.Spatial2DView(
        name=title,
        origin="/",  # not /field: the y-flip transform at /field must apply
        contents=["/field/**"],
        background=rrb.Background(color=FIELD_BACKGROUND),
        visual_bounds=rrb.VisualBounds2D(
            x_range=[-(g.half_length_m + margin), g.half_length_m + margin],
            y_range=[-(g.half_width_m + 2 * margin), g.half_width_m + margin],  # screen y: down
        ),
    )


def _events_view() -> rrb.TextLogView:
    """The events as a text log: simulated time, level, text."""
    return rrb.TextLogView(
        name="Events",
        origin="/events",
        columns=rrb.TextLogColumns(
            timeline_columns=[rrbe.TimelineColumn(TIMELINE_TIME)],
            text_log_columns=[
                rrbe.TextLogColumn("EntityPath", visible=False),
                rrbe.TextLogColumn("LogLevel"),
                rrbe.TextLogColumn("Body"),
            ],
        ),
    )


def _rewards_view(window: rrb.TimeAxis) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(
        name="Rewards", origin="/rewards", axis_x=window, plot_legend=rrb.PlotLegend(corner="LeftTop", visible=True)
    )


def _score_view() -> rrb.TimeSeriesView:
    """The score plot: the whole game up to the cursor."""
    so_far = rrb.TimeAxis(
        view_range=rr.TimeRange(start=rr.TimeRangeBoundary.infinite(), end=rr.TimeRangeBoundary.cursor_relative())
    )
    return rrb.TimeSeriesView(
        name="Score", origin="/score", axis_x=so_far, plot_legend=rrb.PlotLegend(corner="LeftTop")
    )


def _metrics_tabs(window: rrb.TimeAxis, active_tab: int) -> rrb.Tabs:
    """One tab per metric group (:data:`METRIC_GROUPS`), one plot per metric with both teams."""
    tabs = []
    for group, group_title, names in METRIC_GROUPS:
        y_range = _GROUP_RANGE[group]
        views = [
            rrb.TimeSeriesView(
                name=name,
                origin=f"/metrics/{group}/{name}",
                axis_x=window,
                axis_y=rrb.ScalarAxis(range=y_range) if y_range else None,
                plot_legend=rrb.PlotLegend(visible=False),
            )
            for name in names
        ]
        tabs.append(rrb.Grid(*views, grid_columns=2 if len(views) > 1 else 1, name=group_title))
    return rrb.Tabs(*tabs, name="Metrics", active_tab=active_tab)
