"""Copying a log: what `soccerlog recover` does with a damaged one, and `rescore -o out.mcap` with new rewards.

`recover_log` writes every message of a log that reads back (CRC-checked) into a new, finished log, like
`mcap recover`: the config is kept, with `damaged_source` (`soccerlog.logs.damage`) saying what was lost and
`recovered_from` naming the source file.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import recorder
from recorder import schema
from recorder.arrays import RewardArrays
from soccerlog.logs.damage import Damage, damage_config, describe_damage
from soccerlog.scoring.reward import SIDES


def copy_log(
    log: recorder.Log,
    out: str | os.PathLike[str],
    config: Mapping[str, Any],
    *,
    rewards: Mapping[str, RewardArrays] | None = None,
) -> None:
    """Write every readable channel, event and attachment (with its media type) of `log` to a new log at `out`
    under `config`; `rewards` (side -> arrays) replaces the reward channels. The copy holds the source's metric
    set."""
    with recorder.LogWriter(
        out, config=config, start_time_ns=log.start_time_ns, tick_ns=log.tick_ns, metric_set=log.metric_set
    ) as writer:
        if log.has(schema.TOPIC_STATE):
            writer.write_states(log.states())
        if log.has(schema.TOPIC_ACTIONS):
            writer.write_actions(log.actions())
        for side in SIDES:
            if log.has(schema.metrics_topic(side)):
                writer.write_metrics(side, log.metrics(side))
            if rewards is not None:
                writer.write_rewards(side, rewards[side])
            elif log.has(schema.reward_topic(side)):
                writer.write_rewards(side, log.rewards(side))
        if log.has(schema.TOPIC_DECISIONS):  # their reward field stays the source's (learn --from rescores)
            writer.write_decisions(log.decisions())
        if log.has(schema.TOPIC_INDIVIDUALS):
            writer.write_individuals(log.individuals())
        if log.has(schema.TOPIC_GENERATIONS):
            writer.write_generations(log.generations())
        for event in log.events:
            writer.write_event(event)
        media_types = log.attachment_media_types
        for name, data in log.attachments.items():
            writer.attach(name, data, media_types[name])


def recover_log(log: recorder.Log, out: str | os.PathLike[str]) -> Damage:
    """Write what reads back of `log` to `out` as a finished log; returns the source's damage."""
    log.verify()
    damage = describe_damage(log)
    config = damage_config(log, damage)
    config["recovered_from"] = log.path.name
    copy_log(log, out, config)
    return damage
