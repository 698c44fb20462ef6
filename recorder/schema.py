"""The soccerlog log format: every channel, its topic, message type, schema and version, in one place.

A soccerlog log is an MCAP file whose messages are Protobuf, with the schema embedded in the file (a
``FileDescriptorSet`` in each Schema record), so any MCAP tool (Foxglove, Rerun, ``mcap``) decodes every
channel into named fields without any code of ours. The schema is built here from Python (no ``protoc``
step, no generated code): :func:`file_descriptor_set` is the single source of truth.

Conventions of the format (version :data:`FORMAT_VERSION`):

- Robot order everywhere: 10 robots, index 0..4 = west players 0..4, 5..9 = east players 0..4.
- Tick record k (k = 0..N-1) holds simulator step k: the commands decided in that step and the state
  *after* it. Its MCAP log time (and publish time) is ``start_time_ns + (k + 1) * tick_ns``, integer
  nanoseconds of simulated time; its sim time ``t`` is ``(k + 1) * tick_ns / 1e9`` seconds.
- Units: metres, metres per second, radians (headings), speed as a fraction 0..1 of the robot's maximum.
- Every per-tick message is written with *all* its fields present, in field-number order, with
  fixed-width scalar types (``double``, ``fixed32``/``fixed64``, ``sfixed32``/``sfixed64``, and
  single-byte enums/bools), so that every message of a channel has the same byte layout. That is still
  plain Protobuf (a standard decoder reads it, and a standard encoder's output is read back too, by a
  slower path); it lets the writer encode and the reader decode whole batches with numpy
  (see ``recorder/_wire.py``).

Message layouts (package ``soccerlog.v1``), "array of structs": one nested message per robot, so tools
show ``robots[3].x``:

- ``GameState`` on ``/game/state``: ``tick``, ``t``, ``ball {x, y, vx, vy}``,
  ``robots[10] {team, player, x, y, heading_rad, vx, vy}``, ``score {west, east}``.
- ``Actions`` on ``/game/actions``: ``tick``, ``t``,
  ``commands[10] {team, player, heading_rad, speed, kick, action, state}`` (action/state -1 = none).
- ``TeamMetrics`` on ``/metrics/west`` and ``/metrics/east``: ``tick``, ``t``, ``team``, the twelve
  metrics under their canonical names, ``possession_state`` (enum ``NONE, BOTH, OWN, GAINED, LOST, OPP``).
- ``TeamReward`` on ``/reward/west`` and ``/reward/east``: ``tick``, ``t``, ``team``, ``immediate``,
  ``delayed``, ``total``.
- ``GameEvent`` on ``/game/events``: ``tick``, ``t``, ``kind`` (a plain string, so new kinds need no
  schema change), ``detail[] {key, text | integer | number}``.
- ``LearnerDecision`` on ``/learner/decisions`` (learning teams only): ``tick`` (the tick the decision was
  taken in), ``t``, ``robot`` (0..9, the robot order), ``state``, ``action``, ``reward`` (the decision's
  discounted reward, under the log's weights and the learner's credit setting), ``epsilon``, ``x``, ``y``
  (the robot's position when it decided). One message per decision, in (tick, robot) order; several
  share a tick. Written when the decision's reward is known (up to one batch after the decision).

- A GA run log (``soccerlog evolve``'s ``run.mcap``) has a time axis of generations: "tick" k is
  generation k (the run log's tick is 1 s of log time). ``EvolveIndividual`` on ``/evolve/individuals``:
  ``tick`` (the generation), ``t``, ``index``, ``weights {<the twelve metric names>}``, ``fitness``,
  ``train_seed``, one message per individual in (generation, index) order. ``EvolveGeneration`` on
  ``/evolve/generations``: ``tick``, ``t``, ``best``, ``mean``, ``std`` (of the generation's fitness),
  ``best_so_far`` with ``best_weights {...}``, ``best_generation`` and ``best_index`` of the best
  individual seen so far.

A log's metric set (``soccerlog.scoring.metric_sets``) is named by its format version (``FORMAT_VERSIONS``):
version 1 holds the paper's twelve (``paper12``), version 2 the ``extended`` set, the twelve and
``ballProgress``, ``nearestOwnDistanceToBall``. A version-2 log's metric channels carry
``TeamMetricsExtended`` (the twelve, the two, the possession state; ``soccerlog/v1/metrics_extended.proto``)
and a GA run log over the extended set ``EvolveIndividualExtended`` / ``EvolveGenerationExtended`` (their
weights ``MetricWeightsExtended``, ``soccerlog/v1/evolve_extended.proto``), on the same topics and channel
ids as version 1's; every other channel is the same. Its ``soccerlog.format`` metadata adds ``metric_set``.

Messages live in proto files of their own concern: ``soccerlog/v1/log.proto`` (the game channels),
``soccerlog/v1/learner.proto`` (the learner's) and ``soccerlog/v1/evolve.proto`` (the GA's), each embedded
as its own ``FileDescriptorSet``, so that adding a channel leaves the bytes of every other log unchanged.

File-level records:

- MCAP metadata ``soccerlog.format``: format name and version, start time, tick length, robot order,
  metric and possession names.
- MCAP metadata ``soccerlog.config``: the game's config, one entry per top-level key, each value
  JSON-encoded; the entries of ``CONFIG_OBJECTS`` are JSON objects. A reader drops (with a warning) an
  entry that is not JSON, or one of those that is not an object, so no reader walks a damaged value.
- Attachments: larger artefacts (Q-tables, config files), by name. A learner's policy is
  ``learner/<side>/policy.npz`` at the end of the game, with snapshots ``learner/<side>/policy@<s>s.npz``
  every simulated minute (see ``soccerlog/learn/policy.py``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from google.protobuf.descriptor import Descriptor
from google.protobuf.message import Message

FORMAT_NAME = "soccerlog"
FORMAT_VERSION = 1  # the version of a log of the paper's twelve metrics (and the writer's library string)
PACKAGE = "soccerlog.v1"
PROTO_FILE_NAME = "soccerlog/v1/log.proto"
LEARNER_PROTO_FILE_NAME = "soccerlog/v1/learner.proto"
EVOLVE_PROTO_FILE_NAME = "soccerlog/v1/evolve.proto"
METRICS_EXTENDED_PROTO_FILE_NAME = "soccerlog/v1/metrics_extended.proto"
EVOLVE_EXTENDED_PROTO_FILE_NAME = "soccerlog/v1/evolve_extended.proto"
MESSAGE_ENCODING = "protobuf"
SCHEMA_ENCODING = "protobuf"

METADATA_FORMAT = "soccerlog.format"
METADATA_CONFIG = "soccerlog.config"
#: The config entries whose values are JSON objects (the others are strings: kind, soccerlog_version, ...).
CONFIG_OBJECTS = frozenset(
    {"game", "sim", "metric_params", "weights", "learner", "evolve", "tournament", "packages", "teams"}
)

N_PLAYERS = 5
N_ROBOTS = 2 * N_PLAYERS
SIDES: tuple[str, str] = ("west", "east")
TEAM_CODES: dict[str, int] = {"west": 0, "east": 1}
ROBOT_ORDER = "0..4 = west players 0..4, 5..9 = east players 0..4"

DEFAULT_TICK_NS = 50_000_000

# The metrics' names and the possession states as soccerlog.scoring.metrics defines them (recorder does not import the
# simulator's packages; tests/scoring/test_metrics.py checks the two lists agree).
METRIC_NAMES: tuple[str, ...] = (
    "ballVicinityOccupancy",
    "ownGoalVicinityOccupancy",
    "oppGoalVicinityOccupancy",
    "ballSeparationOwn",
    "ballSeparationOpp",
    "ownGoalSeparationOwn",
    "ownGoalSeparationOpp",
    "oppGoalSeparationOwn",
    "oppGoalSeparationOpp",
    "ownAreaOfConvexHull",
    "oppAreaOfConvexHull",
    "ballPossession",
)
N_METRICS = len(METRIC_NAMES)
# The extended metric set's two past the twelve (soccerlog.scoring.metric_sets.EXTRA_METRIC_NAMES).
EXTRA_METRIC_NAMES: tuple[str, ...] = ("ballProgress", "nearestOwnDistanceToBall")
DEFAULT_METRIC_SET = "paper12"
#: Each metric set's metrics, in column order (soccerlog.scoring.metric_sets.METRIC_SETS).
METRIC_SETS: dict[str, tuple[str, ...]] = {"paper12": METRIC_NAMES, "extended": METRIC_NAMES + EXTRA_METRIC_NAMES}
#: The format version of a log of each metric set; a reader knows the versions up to ``MAX_FORMAT_VERSION``.
FORMAT_VERSIONS: dict[str, int] = {"paper12": 1, "extended": 2}
MAX_FORMAT_VERSION = max(FORMAT_VERSIONS.values())


def metric_set_of_version(version: int) -> str:
    """The metric set a log of format ``version`` holds (versions before 1 held the twelve too)."""
    for name, v in FORMAT_VERSIONS.items():
        if v == version:
            return name
    return DEFAULT_METRIC_SET


def check_metric_set(name: str) -> str:
    if name not in METRIC_SETS:
        raise ValueError(f"metric set must be one of {', '.join(METRIC_SETS)}, not {name!r}")
    return name


# Possession state names (the spec's) and their codes in the log: code = index.
POSSESSION_STATES: tuple[str, ...] = ("NONE", "BOTH", "OWN", "GAINED", "LOST", "OPP")
POSSESSION_CODES: dict[str, int] = {name: code for code, name in enumerate(POSSESSION_STATES)}


def _step_columns() -> tuple[str, ...]:
    robots = [f"{side[0]}{k}_{q}" for side in SIDES for k in range(N_PLAYERS) for q in ("x", "y", "heading")]
    per_side = [
        *(f"{side}.{m}" for side in SIDES for m in METRIC_NAMES),
        *(f"{side}.ballPossessionState" for side in SIDES),
        *(f"{side}.reward" for side in SIDES),
    ]
    ball = ("ball_x", "ball_y", "ball_vx", "ball_vy")
    return ("tick", "t", *ball, *robots, "score_west", "score_east", "goal", *per_side)


#: The per-tick table's columns (``Log.steps_frame``, FORMAT.md "The per-tick table"), in its order.
STEP_COLUMNS: tuple[str, ...] = _step_columns()
#: The columns a log of the extended metric set adds to the per-tick table (after each side's twelve).
EXTRA_STEP_COLUMNS: tuple[str, ...] = tuple(f"{side}.{m}" for side in SIDES for m in EXTRA_METRIC_NAMES)


EVENT_KINDS: tuple[str, ...] = ("kickoff", "goal", "shot_clock_reset", "stuck_reset", "game_end")
# A goal event names the scoring team ("west" or "east") under this detail key ("team" is also accepted).
GOAL_TEAM_KEY = "side"

# ---------------------------------------------------------------------------------------------------
# Channels
# ---------------------------------------------------------------------------------------------------

TOPIC_STATE = "/game/state"
TOPIC_ACTIONS = "/game/actions"
TOPIC_EVENTS = "/game/events"
TOPIC_DECISIONS = "/learner/decisions"
TOPIC_INDIVIDUALS = "/evolve/individuals"
TOPIC_GENERATIONS = "/evolve/generations"
RUN_TICK_NS = 1_000_000_000  # a run log's tick: one generation per second of log time

# The channels an export for Foxglove adds to a game log's own (``soccerlog export --format foxglove``,
# ``analysis/foxglove``): Foxglove's message types (the ``foxglove-schemas-protobuf`` package, whose schemas the
# export embeds), Protobuf-encoded like every other channel. (topic, message type) in channel order.
TOPIC_FOXGLOVE_SCENE = "/foxglove/scene"  # foxglove.SceneUpdate: the whole scene, one message per tick
TOPIC_FOXGLOVE_TRANSFORM = "/foxglove/transform"  # foxglove.FrameTransform: the field's frame, one per tick
TOPIC_FOXGLOVE_EVENTS = "/foxglove/events"  # foxglove.Log: the game's events as text, one per event
FOXGLOVE_CHANNELS: tuple[tuple[str, str], ...] = (
    (TOPIC_FOXGLOVE_SCENE, "foxglove.SceneUpdate"),
    (TOPIC_FOXGLOVE_TRANSFORM, "foxglove.FrameTransform"),
    (TOPIC_FOXGLOVE_EVENTS, "foxglove.Log"),
)


def metrics_topic(side: str) -> str:
    return f"/metrics/{_check_side(side)}"


def reward_topic(side: str) -> str:
    return f"/reward/{_check_side(side)}"


def _check_side(side: str) -> str:
    if side not in SIDES:
        raise ValueError(f"side must be 'west' or 'east', not {side!r}")
    return side


@dataclass(frozen=True)
class ChannelSpec:
    """One channel of the format. ``channel_id`` and ``schema_id`` are fixed, so files are reproducible."""

    topic: str
    message_type: str  # message name inside PACKAGE
    schema_version: int
    channel_id: int
    kind: str  # "state" | "actions" | "metrics" | "reward" | "events" | "decisions" | "individuals" | "generations"
    side: str | None = None

    @property
    def one_per_tick(self) -> bool:
        """Whether the channel has exactly one message per tick (state, actions, metrics, reward)."""
        return self.kind in ("state", "actions", "metrics", "reward")

    @property
    def proto_file(self) -> str:
        return MESSAGE_FILES[self.message_type]

    @property
    def full_type(self) -> str:
        return f"{PACKAGE}.{self.message_type}"

    @property
    def schema_id(self) -> int:
        return MESSAGE_TYPES.index(self.message_type) + 1

    @property
    def metric_names(self) -> tuple[str, ...]:
        """The metric fields of a metrics channel's messages (or of its weights), in column order."""
        return METRIC_SETS["extended" if self.message_type.endswith("Extended") else "paper12"]

    @property
    def metadata(self) -> dict[str, str]:
        meta = {"soccerlog.schema_version": str(self.schema_version), "soccerlog.kind": self.kind}
        if self.side is not None:
            meta["soccerlog.side"] = self.side
        if self.kind in ("state", "actions"):
            meta["soccerlog.robot_order"] = ROBOT_ORDER
        return meta


# Top-level message types that have a channel, in schema-id order.
MESSAGE_TYPES: tuple[str, ...] = (
    "GameState",
    "Actions",
    "TeamMetrics",
    "TeamReward",
    "GameEvent",
    "LearnerDecision",
    "EvolveIndividual",
    "EvolveGeneration",
    "TeamMetricsExtended",
    "EvolveIndividualExtended",
    "EvolveGenerationExtended",
)
# The proto file each message type is defined in.
MESSAGE_FILES: dict[str, str] = {name: PROTO_FILE_NAME for name in MESSAGE_TYPES[:5]} | {
    "LearnerDecision": LEARNER_PROTO_FILE_NAME,
    "EvolveIndividual": EVOLVE_PROTO_FILE_NAME,
    "EvolveGeneration": EVOLVE_PROTO_FILE_NAME,
    "TeamMetricsExtended": METRICS_EXTENDED_PROTO_FILE_NAME,
    "EvolveIndividualExtended": EVOLVE_EXTENDED_PROTO_FILE_NAME,
    "EvolveGenerationExtended": EVOLVE_EXTENDED_PROTO_FILE_NAME,
}

CHANNELS: tuple[ChannelSpec, ...] = (
    ChannelSpec(TOPIC_STATE, "GameState", 1, 1, "state"),
    ChannelSpec(TOPIC_ACTIONS, "Actions", 1, 2, "actions"),
    ChannelSpec("/metrics/west", "TeamMetrics", 1, 3, "metrics", "west"),
    ChannelSpec("/metrics/east", "TeamMetrics", 1, 4, "metrics", "east"),
    ChannelSpec("/reward/west", "TeamReward", 1, 5, "reward", "west"),
    ChannelSpec("/reward/east", "TeamReward", 1, 6, "reward", "east"),
    ChannelSpec(TOPIC_EVENTS, "GameEvent", 1, 7, "events"),
    ChannelSpec(TOPIC_DECISIONS, "LearnerDecision", 1, 8, "decisions"),
    ChannelSpec(TOPIC_INDIVIDUALS, "EvolveIndividual", 1, 9, "individuals"),
    ChannelSpec(TOPIC_GENERATIONS, "EvolveGeneration", 1, 10, "generations"),
)
CHANNELS_BY_TOPIC: dict[str, ChannelSpec] = {c.topic: c for c in CHANNELS}
TICK_TOPICS: tuple[str, ...] = tuple(c.topic for c in CHANNELS if c.one_per_tick)
#: The channels of a log of the extended metric set: the same topics and ids, the metric and GA messages
#: of fourteen metrics.
_EXTENDED_TYPES = {
    "TeamMetrics": "TeamMetricsExtended",
    "EvolveIndividual": "EvolveIndividualExtended",
    "EvolveGeneration": "EvolveGenerationExtended",
}
EXTENDED_CHANNELS: tuple[ChannelSpec, ...] = tuple(
    ChannelSpec(c.topic, _EXTENDED_TYPES.get(c.message_type, c.message_type), 1, c.channel_id, c.kind, c.side)
    for c in CHANNELS
)


def channels_of(metric_set: str) -> tuple[ChannelSpec, ...]:
    """The channels of a log of ``metric_set`` ("paper12": ``CHANNELS``, "extended": ``EXTENDED_CHANNELS``)."""
    return EXTENDED_CHANNELS if check_metric_set(metric_set) == "extended" else CHANNELS


def log_time_ns(tick: Any, start_time_ns: int, tick_ns: int) -> Any:
    """Log time of tick record ``tick`` (int or int64 array)."""
    return start_time_ns + (tick + 1) * tick_ns


def sim_time_s(tick: Any, tick_ns: int) -> Any:
    """Simulated time in seconds after tick ``tick`` (int or int64 array): ``(tick + 1) * tick_ns / 1e9``."""
    return (tick + 1) * tick_ns / 1e9


# ---------------------------------------------------------------------------------------------------
# The Protobuf schema, built as a FileDescriptorProto
# ---------------------------------------------------------------------------------------------------

_F = descriptor_pb2.FieldDescriptorProto
_SCALARS = {
    "double": _F.TYPE_DOUBLE,
    "fixed32": _F.TYPE_FIXED32,
    "fixed64": _F.TYPE_FIXED64,
    "sfixed32": _F.TYPE_SFIXED32,
    "sfixed64": _F.TYPE_SFIXED64,
    "sint64": _F.TYPE_SINT64,
    "bool": _F.TYPE_BOOL,
    "string": _F.TYPE_STRING,
}


def _message(
    file: descriptor_pb2.FileDescriptorProto, name: str, fields: Sequence[tuple[str, ...]]
) -> descriptor_pb2.DescriptorProto:
    msg = file.message_type.add()  # every message is top level (enums may nest: _enum)
    msg.name = name
    for number, (fname, ftype, *rest) in enumerate(fields, start=1):
        repeated = "repeated" in rest
        oneof = next((r[6:] for r in rest if r.startswith("oneof:")), None)
        f = msg.field.add()
        f.name = fname
        f.number = number
        f.label = _F.LABEL_REPEATED if repeated else _F.LABEL_OPTIONAL
        f.json_name = fname
        if ftype in _SCALARS:
            f.type = _SCALARS[ftype]
        elif ftype.startswith("enum:"):
            f.type = _F.TYPE_ENUM
            f.type_name = f".{PACKAGE}.{ftype[5:]}"
        else:
            f.type = _F.TYPE_MESSAGE
            f.type_name = f".{PACKAGE}.{ftype}"
        if oneof is not None:
            names = [o.name for o in msg.oneof_decl]
            if oneof not in names:
                msg.oneof_decl.add().name = oneof
                names.append(oneof)
            f.oneof_index = names.index(oneof)
    return msg


def _enum(
    parent: descriptor_pb2.FileDescriptorProto | descriptor_pb2.DescriptorProto, name: str, values: Sequence[str]
) -> None:
    enum = parent.enum_type.add()
    enum.name = name
    for number, value in enumerate(values):
        v = enum.value.add()
        v.name = value
        v.number = number


def _proto_file(name: str) -> descriptor_pb2.FileDescriptorProto:
    """An empty proto3 file of the format's package."""
    fd = descriptor_pb2.FileDescriptorProto()
    fd.name = name
    fd.package = PACKAGE
    fd.syntax = "proto3"
    return fd


def _evolve_file(name: str, metric_names: Sequence[str], *, suffix: str) -> descriptor_pb2.FileDescriptorProto:
    """A GA run log's messages over `metric_names`, each message's name ending in `suffix`."""
    fd = _proto_file(name)
    weights = f"MetricWeights{suffix}"
    _message(fd, weights, [(m, "double") for m in metric_names])
    _message(
        fd,
        f"EvolveIndividual{suffix}",
        [
            ("tick", "fixed64"),
            ("t", "double"),
            ("index", "fixed32"),
            ("weights", weights),
            ("fitness", "double"),
            ("train_seed", "fixed64"),
        ],
    )
    _message(
        fd,
        f"EvolveGeneration{suffix}",
        [
            ("tick", "fixed64"),
            ("t", "double"),
            ("best", "double"),
            ("mean", "double"),
            ("std", "double"),
            ("best_so_far", "double"),
            ("best_weights", weights),
            ("best_generation", "fixed32"),
            ("best_index", "fixed32"),
        ],
    )
    return fd


@cache
def file_descriptor_proto() -> descriptor_pb2.FileDescriptorProto:
    """The schema of every soccerlog message, as a proto3 file descriptor."""
    fd = _proto_file(PROTO_FILE_NAME)
    _enum(fd, "Team", ("WEST", "EAST"))
    _message(fd, "Ball", [("x", "double"), ("y", "double"), ("vx", "double"), ("vy", "double")])
    _message(
        fd,
        "Robot",
        [
            ("team", "enum:Team"),
            ("player", "fixed32"),
            ("x", "double"),
            ("y", "double"),
            ("heading_rad", "double"),
            ("vx", "double"),
            ("vy", "double"),
        ],
    )
    _message(fd, "Score", [("west", "fixed32"), ("east", "fixed32")])
    _message(
        fd,
        "GameState",
        [
            ("tick", "fixed64"),
            ("t", "double"),
            ("ball", "Ball"),
            ("robots", "Robot", "repeated"),
            ("score", "Score"),
        ],
    )
    _message(
        fd,
        "RobotCommand",
        [
            ("team", "enum:Team"),
            ("player", "fixed32"),
            ("heading_rad", "double"),
            ("speed", "double"),
            ("kick", "bool"),
            ("action", "sfixed32"),
            ("state", "sfixed64"),
        ],
    )
    _message(
        fd,
        "Actions",
        [("tick", "fixed64"), ("t", "double"), ("commands", "RobotCommand", "repeated")],
    )
    metrics = _message(
        fd,
        "TeamMetrics",
        [("tick", "fixed64"), ("t", "double"), ("team", "enum:Team")]
        + [(name, "double") for name in METRIC_NAMES]
        + [("possession_state", "enum:TeamMetrics.Possession")],
    )
    _enum(metrics, "Possession", POSSESSION_STATES)
    _message(
        fd,
        "TeamReward",
        [
            ("tick", "fixed64"),
            ("t", "double"),
            ("team", "enum:Team"),
            ("immediate", "double"),
            ("delayed", "double"),
            ("total", "double"),
        ],
    )
    _message(
        fd,
        "EventDetail",
        [
            ("key", "string"),
            ("text", "string", "oneof:value"),
            ("integer", "sint64", "oneof:value"),
            ("number", "double", "oneof:value"),
        ],
    )
    _message(
        fd,
        "GameEvent",
        [("tick", "fixed64"), ("t", "double"), ("kind", "string"), ("detail", "EventDetail", "repeated")],
    )
    return fd


@cache
def learner_file_descriptor_proto() -> descriptor_pb2.FileDescriptorProto:
    """The schema of the learner's messages, a proto3 file of its own (no dependencies)."""
    fd = _proto_file(LEARNER_PROTO_FILE_NAME)
    _message(
        fd,
        "LearnerDecision",
        [
            ("tick", "fixed64"),
            ("t", "double"),
            ("robot", "fixed32"),
            ("state", "sfixed64"),
            ("action", "sfixed32"),
            ("reward", "double"),
            ("epsilon", "double"),
            ("x", "double"),
            ("y", "double"),
        ],
    )
    return fd


@cache
def evolve_file_descriptor_proto() -> descriptor_pb2.FileDescriptorProto:
    """The schema of a GA run log's messages, a proto3 file of its own (no dependencies)."""
    return _evolve_file(EVOLVE_PROTO_FILE_NAME, METRIC_NAMES, suffix="")


@cache
def metrics_extended_file_descriptor_proto() -> descriptor_pb2.FileDescriptorProto:
    """The extended metric set's metrics message, a proto3 file of its own (no dependencies: its enums are
    nested copies of log.proto's, the same numbers)."""
    fd = _proto_file(METRICS_EXTENDED_PROTO_FILE_NAME)
    names = METRIC_SETS["extended"]
    metrics = _message(
        fd,
        "TeamMetricsExtended",
        [("tick", "fixed64"), ("t", "double"), ("team", "enum:TeamMetricsExtended.Team")]
        + [(name, "double") for name in names[:N_METRICS]]
        + [("possession_state", "enum:TeamMetricsExtended.Possession")]
        + [(name, "double") for name in names[N_METRICS:]],
    )
    _enum(metrics, "Team", ("WEST", "EAST"))
    _enum(metrics, "Possession", POSSESSION_STATES)
    return fd


@cache
def evolve_extended_file_descriptor_proto() -> descriptor_pb2.FileDescriptorProto:
    """A GA run log's messages over the extended metric set, a proto3 file of its own."""
    return _evolve_file(EVOLVE_EXTENDED_PROTO_FILE_NAME, METRIC_SETS["extended"], suffix="Extended")


_PROTO_FILES = {
    PROTO_FILE_NAME: file_descriptor_proto,
    LEARNER_PROTO_FILE_NAME: learner_file_descriptor_proto,
    EVOLVE_PROTO_FILE_NAME: evolve_file_descriptor_proto,
    METRICS_EXTENDED_PROTO_FILE_NAME: metrics_extended_file_descriptor_proto,
    EVOLVE_EXTENDED_PROTO_FILE_NAME: evolve_extended_file_descriptor_proto,
}


@cache
def file_descriptor_set(proto_file: str = PROTO_FILE_NAME) -> bytes:
    """The serialized ``FileDescriptorSet`` of one proto file, stored in the Schema records of the channels
    whose messages it defines (deterministic bytes)."""
    fds = descriptor_pb2.FileDescriptorSet()
    fds.file.append(_PROTO_FILES[proto_file]())
    return fds.SerializeToString(deterministic=True)


@cache
def _pool() -> descriptor_pool.DescriptorPool:
    pool = descriptor_pool.DescriptorPool()
    for build in _PROTO_FILES.values():
        pool.Add(build())
    return pool


def descriptor(message_type: str) -> Descriptor:
    """The ``Descriptor`` of a message type (``"GameState"`` or ``"soccerlog.v1.GameState"``)."""
    name = message_type if message_type.startswith(PACKAGE + ".") else f"{PACKAGE}.{message_type}"
    return _pool().FindMessageTypeByName(name)


def message_class(message_type: str) -> type[Message]:
    """A Protobuf message class for a soccerlog message type, built from :func:`file_descriptor_proto`."""
    return message_factory.GetMessageClass(descriptor(message_type))


def message_classes_from_schema(schema_data: bytes) -> dict[str, type]:
    """Message classes (by full name) built from a Schema record's ``FileDescriptorSet``."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema_data)
    pool = descriptor_pool.DescriptorPool()
    for fd in fds.file:
        pool.Add(fd)
    return message_factory.GetMessageClassesForFiles([fd.name for fd in fds.file], pool)
