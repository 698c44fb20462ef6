"""Time the log layer on a 10-minute game (12,000 ticks): writing cost per tick, reading state into numpy.

Run: ``.venv/bin/python bench/bench_recorder.py [--ticks N] [--keep PATH]``. Prints best-of-5 wall times
on labelled lines. The game is synthetic but smooth (random walks), so chunks compress like real ones;
no simulator is needed. Reading is compared with Rerun's own MCAP reader (``rerun.chunk.McapReader``,
Rust, protobuf decoder) on the same file, to Arrow chunks and then to the same numpy arrays.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

import recorder
from recorder.arrays import ActionArrays, Event, MetricArrays, RewardArrays, StateArrays

TICKS = 12_000
BATCH = 100  # the recording sink's batch (5 s)
REPEATS = 5
SIM_TICK_BUDGET_US = 200.0  # the simulator's budget per tick; recording may add 30 % (goal 10 %)
FIELD_HALF_M = np.array([1.37, 0.7625])


def smooth_game(ticks: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    tick = np.arange(ticks, dtype=np.int64)

    def walk(shape, step, bound=FIELD_HALF_M):
        return np.clip(np.cumsum(rng.normal(0.0, step, (ticks, *shape)), axis=0), -bound, bound)

    ball = walk((2,), 0.02)
    robots = walk((10, 2), 0.01)
    vel = np.diff(robots, axis=0, prepend=robots[:1]) / 0.05
    heading = np.arctan2(vel[..., 1], vel[..., 0])
    goals = np.zeros((ticks, 2), dtype=np.int64)
    goals[rng.choice(ticks, 4, replace=False), rng.integers(0, 2, 4)] = 1
    states = StateArrays(
        tick=tick,
        ball_xy=ball,
        ball_vxy=np.diff(ball, axis=0, prepend=ball[:1]) / 0.05,
        robot_xy=robots,
        robot_heading_rad=heading,
        robot_vxy=vel,
        score=np.cumsum(goals, axis=0),
    )
    actions = ActionArrays(
        tick=tick,
        heading_rad=heading,
        speed=np.clip(np.abs(rng.normal(0.6, 0.2, (ticks, 10))), 0, 1),
        kick=rng.random((ticks, 10)) < 0.05,
        action=np.where(np.arange(10) < 5, rng.integers(0, 6, (ticks, 10)), -1).astype(np.int32),
        state=np.where(np.arange(10) < 5, rng.integers(0, 5000, (ticks, 10)), -1),
    )
    metrics = {
        side: MetricArrays(
            tick=tick,
            values=np.round(walk((12,), 0.01, 1.0), 3),
            possession=rng.integers(0, 6, ticks).astype(np.int8),
        )
        for side in ("west", "east")
    }
    rewards = {
        side: RewardArrays(tick=tick, immediate=m.values.sum(1), delayed=np.zeros(ticks), total=m.values.sum(1))
        for side, m in metrics.items()
    }
    return states, actions, metrics, rewards


def write(path: Path, game, *, channels: str = "all", compression: str = "zstd") -> None:
    states, actions, metrics, rewards = game
    path.unlink(missing_ok=True)  # time writing a new file, not truncating the last one
    with recorder.LogWriter(
        path, config={"seed": 0, "teams": {"west": "a", "east": "b"}}, compression=compression
    ) as w:
        w.write_event(Event(0, "kickoff", {}))
        for k in range(0, len(states), BATCH):
            sl = slice(k, k + BATCH)
            w.write_states(states.select(sl))
            if channels == "all":
                w.write_actions(actions.select(sl))
                for side in ("west", "east"):
                    w.write_metrics(side, metrics[side].select(sl))
                    w.write_rewards(side, rewards[side].select(sl))
        w.write_event(Event(len(states) - 1, "game_end", {}))


def best_of(fn: Callable[[], object], repeats: int = REPEATS) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def rerun_states_to_arrow(path: Path):
    from rerun.chunk import McapReader

    reader = McapReader(path, timeline_type="duration_ns", decoders=["protobuf"], include_topic_regex=["^/game/state$"])
    return [c.to_record_batch() for c in reader.stream()]


def rerun_states_to_numpy(path: Path) -> dict[str, np.ndarray]:
    """Rerun's reader, then the same arrays recorder.open(...).states() gives."""
    import pyarrow as pa
    import pyarrow.compute as pc

    batches = [b for b in rerun_states_to_arrow(path) if "soccerlog.v1.GameState:message" in b.schema.names]
    col = pa.chunked_array([b.column("soccerlog.v1.GameState:message") for b in batches])
    msgs = pc.list_flatten(col)  # one struct per message
    robots = pc.list_flatten(pc.struct_field(msgs, "robots"))

    def robot(name):
        return pc.struct_field(robots, name).to_numpy().reshape(-1, 10)

    out = {
        "tick": pc.struct_field(msgs, "tick").to_numpy().astype(np.int64),
        "ball_xy": np.stack([pc.struct_field(msgs, ["ball", c]).to_numpy() for c in ("x", "y")], axis=-1),
        "ball_vxy": np.stack([pc.struct_field(msgs, ["ball", c]).to_numpy() for c in ("vx", "vy")], axis=-1),
        "robot_xy": np.stack([robot("x"), robot("y")], axis=-1),
        "robot_heading_rad": robot("heading_rad"),
        "robot_vxy": np.stack([robot("vx"), robot("vy")], axis=-1),
        "score": np.stack([pc.struct_field(msgs, ["score", c]).to_numpy() for c in ("west", "east")], axis=-1),
    }
    order = np.argsort(out["tick"], kind="stable")
    return {k: v[order] for k, v in out.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=TICKS)
    parser.add_argument("--keep", type=Path, help="also write the benchmark log here")
    args = parser.parse_args()
    game = smooth_game(args.ticks)
    n = args.ticks
    tmp = Path(tempfile.mkdtemp(prefix="bench_recorder_"))
    path = args.keep or tmp / "game.mcap"

    print(f"game: {n} ticks ({n * 0.05:.0f} s), writer batches of {BATCH} ticks, best of {REPEATS}")
    t_all = best_of(lambda: write(tmp / "w.mcap", game))
    t_state = best_of(lambda: write(tmp / "s.mcap", game, channels="state"))
    t_lz4 = best_of(lambda: write(tmp / "l.mcap", game, compression="lz4"))
    per_tick = t_all / n * 1e6
    print(
        f"write all 7 channels (zstd):   {t_all * 1e3:8.1f} ms  = {per_tick:6.2f} us/tick "
        f"({per_tick / SIM_TICK_BUDGET_US:.1%} of a {SIM_TICK_BUDGET_US:.0f} us simulator tick)"
    )
    print(f"write all 7 channels (lz4):    {t_lz4 * 1e3:8.1f} ms  = {t_lz4 / n * 1e6:6.2f} us/tick")
    print(f"write /game/state only (zstd): {t_state * 1e3:8.1f} ms  = {t_state / n * 1e6:6.2f} us/tick")
    write(path, game)
    size = path.stat().st_size
    print(f"file: {size / 1e6:.2f} MB ({size / n:.0f} bytes/tick)")

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        t_open = best_of(lambda: recorder.open(path))
        t_read = best_of(lambda: recorder.open(path).states())
        log = recorder.open(path)
        t_states = best_of(log.states)
        t_frame = best_of(log.steps_frame)
        t_range = best_of(lambda: log.states(log.t_range_of_ticks(6000, 6200)))
    ours = log.states()
    assert ours.equals(game[0])
    print(f"recorder.open:                          {t_open * 1e3:8.1f} ms")
    print(f"recorder.open(...).states() -> numpy:   {t_read * 1e3:8.1f} ms  (must: < 500 ms)")
    print(f"log.states() on an open log:            {t_states * 1e3:8.1f} ms")
    print(f"log.states(10 s in the middle):         {t_range * 1e3:8.1f} ms")
    print(f"log.steps_frame() (all 7 channels):     {t_frame * 1e3:8.1f} ms")

    try:
        import rerun.chunk  # noqa: F401
    except ImportError:
        print("rerun-sdk not installed: no comparison")
        return
    t_rr_arrow = best_of(lambda: rerun_states_to_arrow(path))
    t_rr_numpy = best_of(lambda: rerun_states_to_numpy(path))
    theirs = rerun_states_to_numpy(path)
    for name, arr in theirs.items():
        np.testing.assert_array_equal(getattr(ours, name), arr, err_msg=name)
    print(f"rerun McapReader /game/state -> arrow:  {t_rr_arrow * 1e3:8.1f} ms")
    print(f"rerun McapReader /game/state -> numpy:  {t_rr_numpy * 1e3:8.1f} ms  (same arrays as ours)")
    print(f"ratio ours / rerun (to numpy):          {t_read / t_rr_numpy:8.2f}     (goal: <= 1.5)")
    print(f"ratio ours / rerun (to arrow):          {t_read / t_rr_arrow:8.2f}")


if __name__ == "__main__":
    main()
