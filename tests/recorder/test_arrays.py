"""Array batches: coercion, validation with the field named, slicing and concatenation."""

from __future__ import annotations

import numpy as np
import pytest

from recorder.arrays import ActionArrays, Event, MetricArrays, RewardArrays, StateArrays
from tests.recorder.synth import synth_game


def test_coercion_to_canonical_dtypes():
    m = MetricArrays(tick=[0, 1], values=np.zeros((2, 12), dtype=np.float32), possession=[2, 5])
    assert m.tick.dtype == np.int64 and m.values.dtype == np.float64 and m.possession.dtype == np.int8
    r = RewardArrays(tick=np.arange(3, dtype=np.int32), immediate=[1, 2, 3], delayed=[0, 0, 1], total=[1, 2, 4])
    assert r.total.dtype == np.float64 and len(r) == 3


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"values": np.zeros((2, 11))}, r"MetricArrays.values: expected shape \('N', 12\)"),
        ({"possession": [0, 6]}, "possession: code 6"),
        ({"tick": [0, 1, 2]}, "MetricArrays.values: 2 ticks, but tick has 3"),
    ],
)
def test_validation_names_the_field(kwargs, message):
    base = {"tick": [0, 1], "values": np.zeros((2, 12)), "possession": [0, 1]}
    with pytest.raises(ValueError, match=message):
        MetricArrays(**(base | kwargs))


def test_float_ticks_are_refused():
    with pytest.raises(TypeError, match="tick: expected integers"):
        RewardArrays(tick=[0.5], immediate=[0.0], delayed=[0.0], total=[0.0])


def test_robot_axes():
    with pytest.raises(ValueError, match=r"robot_xy: expected shape \('N', 10, 2\)"):
        StateArrays(
            tick=[0],
            ball_xy=np.zeros((1, 2)),
            ball_vxy=np.zeros((1, 2)),
            robot_xy=np.zeros((1, 5, 2)),
            robot_heading_rad=np.zeros((1, 10)),
            robot_vxy=np.zeros((1, 10, 2)),
            score=np.zeros((1, 2), dtype=int),
        )


def test_select_concat_equals():
    g = synth_game(50, seed=0)
    a = ActionArrays.concat([g.actions.select(slice(0, 20)), g.actions.select(slice(20, 50))])
    assert a.equals(g.actions) and not a.equals(g.actions.select(slice(0, 49)))
    assert len(StateArrays.empty()) == 0 and StateArrays.concat([]).robot_xy.shape == (0, 10, 2)
    assert g.states.select(np.arange(50) % 2 == 0).tick.tolist() == list(range(0, 50, 2))


def test_event_detail_values():
    e = Event(np.int64(3), "goal", {"side": "west", "n": np.int32(2), "x": np.float32(0.5)})
    assert e.tick == 3 and type(e.tick) is int and e.detail == {"side": "west", "n": 2, "x": 0.5}
    with pytest.raises(TypeError, match="value must be str, int or float"):
        Event(0, "goal", {"who": ["a"]})
