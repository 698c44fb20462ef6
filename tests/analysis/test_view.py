"""analysis.view: a soccerlog log as a Rerun recording, checked by reading the .rrd back with rerun's reader."""

from __future__ import annotations

import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import recorder
from analysis.view.field import FieldGeometry, hull_strips
from analysis.view.game import GameData, open_log
from analysis.view.outputs import save_rrd
from analysis.view.send import REWARD_PARTS, metric_path, send_game
from recorder.arrays import ActionArrays, Event, MetricArrays, RewardArrays, StateArrays
from soccerlog.scoring.metrics import METRIC_NAMES, compute_metrics, convex_hull_area_m2
from tests.analysis.conftest import Rrd, points, scalars

SIDES = ("west", "east")
TEAM = {"west": slice(0, 5), "east": slice(5, 10)}


@pytest.fixture(scope="module")
def saved(game_log: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[recorder.Log, Rrd]:
    out = tmp_path_factory.mktemp("rrd") / "game.rrd"
    save_rrd(open_log(game_log), out)
    return recorder.open(game_log), Rrd.read(out)


def per_tick_entities() -> list[str]:
    paths = [f"/field/{kind}/{side}" for kind in ("robots", "headings", "hull") for side in SIDES]
    paths += ["/field/ball", "/field/vicinity/ball", "/score/west", "/score/east"]
    paths += [f"/{metric_path(name, side)}" for name in METRIC_NAMES for side in SIDES]
    paths += [f"/rewards/{side}/{part}" for side in SIDES for part in REWARD_PARTS]
    return paths


COMPONENT = {
    "robots": "Points2D:positions",
    "headings": "Arrows2D:vectors",
    "hull": "LineStrips2D:strips",
    "ball": "Points2D:positions",
    "vicinity": "Ellipses2D:centers",
}


def component_of(entity: str) -> str:
    parts = entity.strip("/").split("/")
    if parts[0] == "field":
        return COMPONENT[parts[1]]
    return "Scalars:scalars"


def test_every_entity_has_one_row_per_tick_on_both_timelines(saved: tuple[recorder.Log, Rrd]) -> None:
    log, rrd = saved
    n = log.n_ticks
    assert n == 600
    for entity in per_tick_entities():
        ticks, values = rrd.column(entity, component_of(entity))
        assert len(values) == n, entity
        np.testing.assert_array_equal(ticks, np.arange(n), err_msg=entity)
        np.testing.assert_array_equal(rrd.times(entity, component_of(entity)), (np.arange(n) + 1) * log.tick_ns)


def test_robot_and_ball_positions_equal_the_logged_states(saved: tuple[recorder.Log, Rrd]) -> None:
    log, rrd = saved
    st = log.states()
    n = len(st)
    for side in SIDES:
        _, pos = rrd.column(f"/field/robots/{side}", "Points2D:positions")
        np.testing.assert_array_equal(points(pos, 5), st.robot_xy[:, TEAM[side]].astype(np.float32))
        _, origins = rrd.column(f"/field/headings/{side}", "Arrows2D:origins")
        np.testing.assert_array_equal(points(origins, 5), st.robot_xy[:, TEAM[side]].astype(np.float32))
        _, vec = rrd.column(f"/field/headings/{side}", "Arrows2D:vectors")
        heading = np.arctan2(points(vec, 5)[..., 1], points(vec, 5)[..., 0])
        d = np.angle(np.exp(1j * (heading - st.robot_heading_rad[:, TEAM[side]])))
        assert np.abs(d).max() < 1e-5
        assert rrd.static_value(f"/field/robots/{side}", "Points2D:radii") == [pytest.approx(0.06)]
    _, ball = rrd.column("/field/ball", "Points2D:positions")
    np.testing.assert_array_equal(points(ball, 1)[:, 0], st.ball_xy.astype(np.float32))
    _, centres = rrd.column("/field/vicinity/ball", "Ellipses2D:centers")
    np.testing.assert_array_equal(points(centres, 1)[:, 0], st.ball_xy.astype(np.float32))
    assert rrd.static_value("/field/vicinity/ball", "Ellipses2D:half_sizes") == [[pytest.approx(0.3)] * 2]
    for s, side in enumerate(SIDES):
        _, score = rrd.column(f"/score/{side}", "Scalars:scalars")
        np.testing.assert_array_equal(scalars(score), st.score[:, s])
    assert len(st) == n


def test_metric_and_reward_series_equal_the_logged_ones(saved: tuple[recorder.Log, Rrd]) -> None:
    log, rrd = saved
    for side in SIDES:
        m = log.metrics(side)
        for i, name in enumerate(METRIC_NAMES):
            _, values = rrd.column(f"/{metric_path(name, side)}", "Scalars:scalars")
            np.testing.assert_array_equal(scalars(values), m.values[:, i], err_msg=f"{side} {name}")
        r = log.rewards(side)
        for part in REWARD_PARTS:
            _, values = rrd.column(f"/rewards/{side}/{part}", "Scalars:scalars")
            np.testing.assert_array_equal(scalars(values), getattr(r, part), err_msg=f"{side} {part}")
    # The twelve metrics are grouped: occupancy, separation, hull, possession.
    groups = Counter(metric_path(name, "west").split("/")[1] for name in METRIC_NAMES)
    assert groups == {"occupancy": 3, "separation": 6, "hull": 2, "possession": 1}


def _areas(vertices: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    bounds = np.concatenate([[0], np.cumsum(lengths)])
    pairs = zip(bounds[:-1], bounds[1:], strict=True)
    return np.array([_shoelace(vertices[a:b]) if b - a >= 3 else 0.0 for a, b in pairs])


def _shoelace(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return abs(float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1]))) / 2


def test_hull_strips_are_the_convex_hulls_of_the_metric(saved: tuple[recorder.Log, Rrd]) -> None:
    log, rrd = saved
    st = log.states()
    area_param = GameData.from_log(log).params.field_area_m2
    for side in SIDES:
        _, strips = rrd.column(f"/field/hull/{side}", "LineStrips2D:strips")
        assert strips.value_lengths().to_pylist() == [1] * len(st)  # one strip per tick
        one = strips.flatten()
        lengths = one.value_lengths().to_numpy()
        flat = one.flatten().flatten().to_numpy(zero_copy_only=False).reshape(-1, 2).astype(np.float64)
        bounds = np.concatenate([[0], np.cumsum(lengths)])
        areas = _areas(flat, lengths)
        expected = convex_hull_area_m2(st.robot_xy[:, TEAM[side]])
        np.testing.assert_allclose(areas, expected, atol=1e-6)
        metric = log.metrics(side).values[:, METRIC_NAMES.index("ownAreaOfConvexHull")]
        np.testing.assert_allclose(areas / area_param, metric, atol=1e-6)
        closed = lengths >= 2
        assert np.array_equal(flat[bounds[:-1][closed]], flat[bounds[1:][closed] - 1])  # closed strips


@pytest.mark.parametrize(
    ("pts", "corners"),
    [
        ([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]], 4),  # interior point
        ([[0, 0], [1, 0], [2, 0], [1, 1], [1, 1]], 3),  # collinear edge point, repeated corner
        ([[0, 0], [1, 1], [2, 2], [3, 3], [1, 1]], 2),  # all collinear: a segment
        ([[0.3, 0.2]] * 5, 0),  # all in one place: nothing
        ([[0, 0], [2, 0], [2, 1], [0, 1], [1, 2]], 5),
    ],
)
def test_hull_strips_degenerate_cases(pts: list[list[float]], corners: int) -> None:
    p = np.array([pts], dtype=np.float64)
    verts, lengths = hull_strips(p)
    assert lengths.tolist() == [corners + 1 if corners else 0]
    if corners >= 3:
        assert _shoelace(verts) == pytest.approx(float(convex_hull_area_m2(p)[0]))
        # counter-clockwise
        x, y = verts[:, 0], verts[:, 1]
        assert float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1])) > 0


def test_hull_strips_random_against_the_metric() -> None:
    rng = np.random.default_rng(7)
    p = rng.uniform(-1, 1, (2000, 5, 2))
    p[:200, 3] = p[:200, 1]  # repeated points
    p[200:400, 2] = (p[200:400, 0] + p[200:400, 1]) / 2  # midpoints
    verts, lengths = hull_strips(p)
    areas = _areas(verts, lengths)
    np.testing.assert_allclose(areas, convex_hull_area_m2(p), atol=1e-12)


def test_field_is_static_and_inside_its_walls(saved: tuple[recorder.Log, Rrd]) -> None:
    _, rrd = saved
    for entity in (
        "/field/walls",
        "/field/lines",
        "/field/defence_zones",
        "/field/goals/west",
        "/field/goals/east",
        "/field/vicinity/west_goal",
        "/field/vicinity/east_goal",
    ):
        assert entity in rrd.static and entity not in rrd.temporal, entity
        strips = rrd.static_value(entity, "LineStrips2D:strips")
        xy = np.array([p for strip in strips for p in strip])
        assert np.abs(xy[:, 0]).max() <= 1.37 + 0.06 + 1e-6 and np.abs(xy[:, 1]).max() <= 0.7625 + 1e-6, entity
    walls = np.array([p for strip in rrd.static_value("/field/walls", "LineStrips2D:strips") for p in strip])
    assert np.abs(walls[:, 0]).max() == pytest.approx(1.37) and np.abs(walls[:, 1]).max() == pytest.approx(0.7625)
    # corners are cut by the corner discs: no wall point at a rectangle corner
    assert np.min(np.hypot(np.abs(walls[:, 0]) - 1.37, np.abs(walls[:, 1]) - 0.7625)) > 0.03
    assert len(rrd.static_value("/field/lines", "LineStrips2D:strips")) == 2  # centre line and circle


def test_events_are_a_text_log(saved: tuple[recorder.Log, Rrd]) -> None:
    log, rrd = saved
    ticks, texts = rrd.column("/events", "TextLog:text")
    assert ticks.tolist() == sorted(e.tick for e in log.events)
    texts = [t[0] for t in texts.to_pylist()]
    goals = [e for e in log.events if e.kind == "goal"]
    assert goals and sum(t.startswith("GOAL") for t in texts) == len(goals)
    first = goals[0].detail
    scorer = "brian" if first["side"] == "west" else "basic"
    assert f"GOAL {scorer} ({first['side']}), brian {first['west']}-{first['east']} basic" in texts
    assert any(t.startswith("kickoff") for t in texts) and any(t.startswith("game end") for t in texts)


def test_blueprint_is_embedded(saved: tuple[recorder.Log, Rrd]) -> None:
    _, rrd = saved
    classes: Counter[str] = Counter()
    names: set[str] = set()
    for b in rrd.blueprint:
        if "ViewBlueprint:class_identifier" in b.schema.names:
            for row in b.column("ViewBlueprint:class_identifier").to_pylist():
                classes.update(row or [])
            for row in b.column("ViewBlueprint:display_name").to_pylist():
                names.update(row or [])
    # the field, the events, rewards + score + one plot per metric
    assert classes == {"2D": 1, "TextLog": 1, "TimeSeries": 2 + len(METRIC_NAMES)}
    assert set(METRIC_NAMES) <= names and {"Rewards", "Score", "Events", "brian v basic (seed 1)"} <= names


def _small_log(path: Path, n: int = 40) -> recorder.Log:
    """A log written with the log layer from arrays: learners' actions and kicks, for the labels."""
    rng = np.random.default_rng(3)
    tick = np.arange(n)
    robot = rng.uniform(-1, 1, (n, 10, 2)) * [1.2, 0.6]
    ball = rng.uniform(-1, 1, (n, 2)) * [1.2, 0.6]
    action = np.full((n, 10), -1, dtype=np.int32)
    action[:, 5:] = rng.integers(0, 3, (n, 5))
    kick = rng.random((n, 10)) < 0.3
    tm = compute_metrics(robot[:, :5], robot[:, 5:], ball)
    with recorder.LogWriter(path, config={"game": {"west": "w", "east": "e", "seed": 1, "tick_s": 0.05}}) as w:
        w.write_states(
            StateArrays(
                tick=tick,
                ball_xy=ball,
                ball_vxy=np.zeros((n, 2)),
                robot_xy=robot,
                robot_heading_rad=np.zeros((n, 10)),
                robot_vxy=np.zeros((n, 10, 2)),
                score=np.zeros((n, 2), dtype=np.int64),
            )
        )
        w.write_actions(
            ActionArrays(
                tick=tick,
                heading_rad=np.zeros((n, 10)),
                speed=np.zeros((n, 10)),
                kick=kick,
                action=action,
                state=np.full((n, 10), -1),
            )
        )
        for side in SIDES:
            w.write_metrics(side, MetricArrays(tick=tick, values=tm.values(side), possession=tm.possession(side)))
            v = tm.values(side).sum(axis=1)
            w.write_rewards(side, RewardArrays(tick=tick, immediate=v, delayed=np.zeros(n), total=v))
        w.write_event(Event(0, "kickoff", {"side": "west"}))
    return recorder.open(path)


def test_robot_labels_are_player_number_and_action(tmp_path: Path) -> None:
    log = _small_log(tmp_path / "small.mcap")
    save_rrd(GameData.from_log(log), tmp_path / "small.rrd")
    rrd = Rrd.read(tmp_path / "small.rrd")
    a = log.actions()
    for side in SIDES:
        _, labels = rrd.column(f"/field/robots/{side}", "Points2D:labels")
        got = labels.to_pylist()
        for k in range(len(a)):
            want = []
            for p, r in enumerate(range(10)[TEAM[side]]):
                text = str(p)
                if a.action[k, r] >= 0:
                    text += f" a{a.action[k, r]}"
                if a.kick[k, r]:
                    text += " kick"
                want.append(text)
            assert got[k] == want
    assert rrd.static_value("/field/robots/west", "Points2D:show_labels") == [True]


def test_logging_is_in_bulk_not_per_tick(game_log: Path) -> None:
    """The number of logging calls does not grow with the number of ticks."""
    data = open_log(game_log)

    class Counting:
        def __init__(self) -> None:
            self.calls: Counter[str] = Counter()

        def log(self, *args: object, **kwargs: object) -> None:
            self.calls["log"] += 1

        def send_columns(self, *args: object, **kwargs: object) -> None:
            self.calls["send_columns"] += 1

    counts = []
    for k in (100, 600):
        rec = Counting()
        send_game(data.before(k), rec)  # type: ignore[arg-type]
        counts.append(rec.calls)
    assert counts[0] == counts[1]
    assert counts[1]["send_columns"] < 60


def test_damaged_log_views_up_to_the_damage_with_the_readers_warning(game_log: Path, tmp_path: Path) -> None:
    data = game_log.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    with pytest.warns(recorder.RecoveryWarning) as reader_warnings:
        log = recorder.open(cut)
        states, metrics = log.states(), log.metrics("west")
    assert 0 < len(states) < 600
    with pytest.warns(recorder.RecoveryWarning) as view_warnings:
        game = open_log(cut)
    assert [str(w.message) for w in view_warnings] == [str(w.message) for w in reader_warnings]
    out = tmp_path / "cut.rrd"
    save_rrd(game, out)
    rrd = Rrd.read(out)
    ticks, pos = rrd.column("/field/robots/west", "Points2D:positions")
    np.testing.assert_array_equal(ticks, states.tick)
    np.testing.assert_array_equal(points(pos, 5), states.robot_xy[:, :5].astype(np.float32))
    ticks, values = rrd.column("/metrics/occupancy/ballVicinityOccupancy/west", "Scalars:scalars")
    np.testing.assert_array_equal(ticks, metrics.tick)
    np.testing.assert_array_equal(scalars(values), metrics.values[:, 0])
    _, texts = rrd.column("/events", "TextLog:text")
    _, levels = rrd.column("/events", "TextLog:level")
    damaged = [t[0] for t, lv in zip(texts.to_pylist(), levels.to_pylist(), strict=True) if lv == ["ERROR"]]
    assert damaged == [f"damaged log: {w.message}" for w in reader_warnings]


def test_open_log_errors_are_user_errors(tmp_path: Path) -> None:
    from soccerlog.infra.errors import UserError

    with pytest.raises(UserError, match="no such"):
        open_log(tmp_path / "missing.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(UserError, match="not an MCAP file"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        open_log(junk)


def test_field_geometry_from_config_keeps_defaults_for_missing_keys() -> None:
    g = FieldGeometry.from_config({"half_length_m": 2.0, "corner_disc_centre_m": [3, 2], "other": 1})
    assert g.half_length_m == 2.0 and g.corner_disc_centre_m == (3.0, 2.0) and g.half_width_m == 0.7625
    assert FieldGeometry.from_config(None) == FieldGeometry()


def test_the_default_field_is_the_simulators() -> None:
    import dataclasses

    from soccerlog.sim.config import SimConfig

    sim, g = SimConfig(), FieldGeometry()
    shared = [f.name for f in dataclasses.fields(g) if hasattr(sim, f.name)]
    assert len(shared) == len(dataclasses.fields(g)) - 1  # all but goal_depth_m, which only the view draws
    assert {name: getattr(g, name) for name in shared} == {name: getattr(sim, name) for name in shared}
