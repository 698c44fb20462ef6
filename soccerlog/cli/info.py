"""`soccerlog info LOG`: what a game log holds (teams, seed, length, score, reward, channels, damage)."""

from __future__ import annotations

import argparse
import json
from collections import Counter
from typing import Any

import recorder
from recorder import schema
from soccerlog.cli.logs import NOT_GAMES, add_strict_option, log_kind, open_log, warnings_reported
from soccerlog.infra.errors import UserError
from soccerlog.logs.damage import describe_damage


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "info",
        help="describe a game log: teams, seed, length, score, channels, damage",
        description=(
            "Describe a soccerlog game log (MCAP): teams, seed, recorded length, final score, the reward (weights, "
            "goal weight, shaping), channels "
            "and message counts, events, attachments, and whether the file was damaged or unfinished "
            "(every chunk's CRC is checked). Per channel it gives the messages that read back and, for a "
            "damaged file, how many were lost and which ticks are missing; damage is also reported as "
            "warnings on stderr. The exit code is 0 as long as the file is a soccerlog log (2 with --strict "
            "if it is damaged). An unfinished recording (LOG.mcap.partial) is read up to its last batch."
        ),
    )
    p.add_argument("log", metavar="LOG", help="the .mcap game log")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    add_strict_option(p)
    p.set_defaults(func=run)


def _teams(config: dict[str, Any]) -> dict[str, Any]:
    for source in (config.get("game"), config.get("teams"), config):
        if isinstance(source, dict) and "west" in source and "east" in source:
            return {"west": source["west"], "east": source["east"]}
    return {"west": None, "east": None}


def _game_value(config: dict[str, Any], key: str) -> Any:
    game = config.get("game")
    if isinstance(game, dict) and key in game:
        return game[key]
    return config.get(key)


def describe_learners(log: recorder.Log) -> dict[str, Any]:
    """Per learning side: its mode, credit, settings, where its policy came from, and what the log carries."""
    if not isinstance(log.config.get("learner"), dict):
        return {}  # no learning side (policy_sides would say so), without loading the simulator to ask
    from soccerlog.learn.policy import attachment_name, policy_sides, snapshot_times_s

    out: dict[str, Any] = {}
    names = set(log.attachment_names)
    for side in policy_sides(log):
        entry = log.config["learner"][side]
        meta = entry.get("policy") if isinstance(entry.get("policy"), dict) else {}
        learned = ", ".join(map(str, meta.get("sources") or [])) or None
        out[side] = {
            "mode": entry.get("mode"),
            "fixed_action": entry.get("fixed_action"),
            "credit": entry.get("credit"),
            "policy_source": entry.get("policy_source"),
            "learned_from": learned,  # the logs its tables were learned from (training games, `learn --from`)
            "settings": entry.get("settings"),
            "carries_policy": attachment_name(side) in names,
            "snapshots_s": snapshot_times_s(log, side),
        }
    return out


def describe_reward(config: dict[str, Any]) -> dict[str, Any]:
    """The reward the log's reward channels hold: the weights' source and the variant (goal weight, shaping
    and the potential's discount per tick; the paper's unless the config's ``reward_variant`` says)."""
    variant = config.get("reward_variant")
    form = {"goal_weight": 1.0, "shaping": "immediate", "discount_per_tick": None}
    if isinstance(variant, dict):
        form.update({k: variant.get(k) for k in form})
        if form["shaping"] != "potential":
            form["discount_per_tick"] = None  # only a potential uses it
    return {"weights_source": config.get("weights_source"), **form}


def reward_text(reward: dict[str, Any]) -> str:
    """One line: ``weights paper.json; a goal +-50, potential shaping (discount 0.98952 per tick)``."""
    shaping = (
        f"potential shaping (discount {reward['discount_per_tick']:.6g} per tick)"
        if reward["shaping"] == "potential"
        else "immediate shaping"
    )
    paper = " (the paper's)" if reward["goal_weight"] == 1.0 and reward["shaping"] == "immediate" else ""
    return f"weights {reward['weights_source'] or 'unknown'}; a goal +-{reward['goal_weight']:g}, {shaping}{paper}"


def describe(log: recorder.Log) -> dict[str, Any]:
    """Everything `info` prints, as a JSON-ready dict."""
    log.verify()
    states = log.states()
    score = states.score[-1].tolist() if len(states) else [0, 0]
    health = log.channel_health()
    damage = describe_damage(log, states.tick)
    channels = []
    for info in log.channels.values():
        h = health[info.topic]
        channels.append(
            {
                "topic": info.topic,
                "type": info.message_type,
                "schema_version": info.schema_version,
                "messages": h.readable,  # that read back; + lost = recorded (when the summary says)
                "recorded": h.recorded,
                "lost": h.lost,
                "missing_ticks": [list(r) for r in h.missing_ticks],
            }
        )
    attachments = [{"name": name, "bytes": len(data)} for name, data in log.attachments.items()]
    tick_s = log.tick_ns / 1e9
    # a log of another metric set than the paper's twelve says so (a paper12 log's description is as it was)
    metric_set = {} if log.metric_set == schema.DEFAULT_METRIC_SET else {"metric_set": log.metric_set}
    return {
        "path": str(log.path),
        "kind": log_kind(log),
        "format_version": int(log.format.get("format_version", 0)) or None,
        "library": log.library,
        **metric_set,
        "teams": _teams(log.config),
        "seed": _game_value(log.config, "seed"),
        "ticks": log.n_ticks,
        "seconds": round(log.n_ticks * tick_s, 9),
        "planned_ticks": _game_value(log.config, "ticks"),
        "tick_ns": log.tick_ns,
        "start_time_ns": log.start_time_ns,
        "score": {"west": int(score[0]), "east": int(score[1])},
        "reward": describe_reward(log.config),
        "channels": channels,
        "events": dict(Counter(e.kind for e in log.events)),
        "attachments": attachments,
        "learners": describe_learners(log),
        "recovered": log.recovered,
        "damage": damage.to_config() | {"damaged": damage.damaged, "note": damage.note()},
        "warnings": list(log.warnings),
        "config": log.config,
    }


def run(args: argparse.Namespace) -> int:
    with warnings_reported("info"):
        info = describe(open_log(args.log))
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        print_text(info)
    if args.strict and info["damage"]["damaged"]:
        raise UserError(f"{args.log} is damaged or unfinished (see the warnings); --strict refuses it")
    return 0


def print_text(info: dict[str, Any]) -> None:
    teams = info["teams"]
    planned = info["planned_ticks"]
    length = f"{info['ticks']} ticks = {info['seconds']:.2f} s"
    if planned is not None and planned != info["ticks"]:
        length += f" (planned {planned})"
    lines = [
        f"log          {info['path']}",
        f"format       soccerlog log format {info['format_version']} ({info['library']})",
    ]
    if "metric_set" in info:
        lines[-1] = lines[-1].replace(" (", f", metric set {info['metric_set']} (", 1)
    if info["kind"] == "game":
        lines += [
            f"teams        {teams['west']} (west) vs {teams['east']} (east)",
            f"seed         {info['seed']}",
            f"length       {length}",
            f"score        {info['score']['west']} - {info['score']['east']} (west - east)",
            f"reward       {reward_text(info['reward'])}",
        ]
    else:  # no game: no teams, seed, length or score to give
        what, hint = NOT_GAMES[info["kind"]]
        lines += [f"kind         {what}, not a game log", f"             ({hint})"]
    lines.append(f"recovered    {'yes: damaged or unfinished file, see warnings' if info['recovered'] else 'no'}")
    if info["damage"]["note"]:
        lines.append(f"damage       {info['damage']['note']}")
    lines.append("channels")
    width = max((len(c["topic"]) for c in info["channels"]), default=0)
    type_width = max((len(c["type"]) for c in info["channels"]), default=0)
    for c in info["channels"]:
        line = f"  {c['topic']:<{width}}  {c['type']:<{type_width}}  {c['messages']:>7} messages"
        if c["lost"] or (info["recovered"] and c["recorded"] is None):
            known = f"{c['lost']} lost" + (f" of {c['recorded']} recorded" if c["recorded"] is not None else "")
            gaps = ", ".join(f"{a}..{b}" for a, b in c["missing_ticks"])
            line += f"  ({known}{': ticks ' + gaps if gaps else ''}"
            line += "; the unfinished tail is not counted)" if c["recorded"] is None else ")"
        lines.append(line)
    events = ", ".join(f"{kind} {n}" for kind, n in info["events"].items()) or "none"
    lines.append(f"events       {events}")
    atts = ", ".join(f"{a['name']} ({a['bytes']} bytes)" for a in info["attachments"]) or "none"
    lines.append(f"attachments  {atts}")
    for side, learner in info["learners"].items():
        what = learner["mode"] + (f" {learner['fixed_action']}" if learner["fixed_action"] else "")
        settings = learner["settings"] or {}
        knobs = ", ".join(f"{k} {v}" for k, v in settings.items() if k != "credit")
        carries = "yes" if learner["carries_policy"] else "no"
        if not learner["carries_policy"] and learner["snapshots_s"]:
            carries += f" (lost; snapshots up to {learner['snapshots_s'][-1]} s survive)"
        if learner["mode"] == "offline":  # a `learn` log: learned from logs, starting from a policy or fresh tables
            start = learner["policy_source"] or "a start not recorded"
            origin = f"learned from {learner['learned_from'] or 'no log'}, starting from {start}"
        else:
            origin = f"from {learner['policy_source'] or 'a source not recorded'}"
        lines += [
            f"learner      {side}: {what}, credit {learner['credit']}, {origin}",
            f"  settings   {knobs}",
            f"  policy     {carries}",
        ]
    print("\n".join(lines))
