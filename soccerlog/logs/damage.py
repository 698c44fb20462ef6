"""How a damaged log is described, the same way by every command (info, export, rescore, view, recover).

A log is damaged when its file was unfinished, truncated or corrupt (``Log.recovered``) or when its state
channel misses ticks. What is known of it:

- ``ticks_read``: the state ticks that read back (CRC-checked);
- ``ticks_expected``: the ticks the game played (its ``game_end`` event) or, without that event, the ticks
  it was planned for (the config's ``game.ticks``; a killed game may have played fewer);
- ``missing``: the tick ranges absent between tick 0 and the last tick read (corrupt chunks);
- ``ticks_lost``: expected minus read when the game's end is in the log, else at least the missing ranges.

A log written from a damaged one (``rescore -o out.mcap``, ``recover``) keeps ``Damage.to_config`` under the
config key ``damaged_source``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

import recorder
from recorder.reader import tick_gaps

CONFIG_KEY = "damaged_source"


def _ranges(ranges: tuple[tuple[int, int], ...]) -> str:
    return ", ".join(f"{a}..{b}" if a != b else f"{a}" for a, b in ranges)


@dataclass(frozen=True)
class Damage:
    """What of a log's game could be read (see the module docstring)."""

    log: str
    ticks_read: int
    ticks_expected: int | None
    ended: bool
    recovered: bool
    missing: tuple[tuple[int, int], ...] = ()
    warnings: tuple[str, ...] = field(default=())
    inherited: dict[str, Any] | None = None  # the config's damaged_source: written from a damaged log

    @property
    def ticks_lost(self) -> int:
        """Ticks known to be lost (the whole shortfall when the game's end is in the log)."""
        gaps = sum(b - a + 1 for a, b in self.missing)
        if self.ended and self.ticks_expected is not None:
            return max(self.ticks_expected - self.ticks_read, gaps)
        return gaps

    @property
    def tail_lost(self) -> bool:
        """Whether the file ends before the game did (an unfinished or truncated recording)."""
        return self.recovered and not self.ended

    @property
    def damaged(self) -> bool:
        return self.recovered or self.ticks_lost > 0 or self.inherited is not None

    def note(self) -> str:
        """One sentence: what the readable ticks cover ("" for an undamaged log).

        >>> Damage("g.mcap", 400, 600, True, True, ((200, 399),)).note()
        'g.mcap: 400 of the 600 ticks read; ticks 200..399 missing'
        """
        if not self.damaged:
            return ""
        parts = []
        if self.ended and self.ticks_expected is not None:
            head = f"{self.ticks_read} of the {self.ticks_expected} ticks read"
        else:
            head = f"{self.ticks_read} ticks read"
        if self.missing:
            parts.append(f"ticks {_ranges(self.missing)} missing")
        if self.tail_lost:
            planned = f" (planned {self.ticks_expected})" if self.ticks_expected is not None else ""
            parts.append(f"the file ends before the game's end{planned}; the ticks after it are lost")
        if self.inherited is not None:
            source = self.inherited.get("log", "?")
            parts.append(f"written from the damaged log {source} ({self.inherited.get('ticks_lost', '?')} ticks lost)")
        return f"{self.log}: {head}" + ("; " + "; ".join(parts) if parts else "")

    def to_config(self) -> dict[str, Any]:
        """The JSON-ready record a log written from this one keeps (config key ``damaged_source``)."""
        return {
            "log": self.log,
            "ticks_read": self.ticks_read,
            "ticks_expected": self.ticks_expected,
            "ticks_lost": self.ticks_lost,
            "ended": self.ended,
            "missing_ticks": [list(r) for r in self.missing],
            "warnings": list(self.warnings),
        }


def _planned_ticks(config: dict[str, Any]) -> int | None:
    game = config.get("game")
    ticks = game.get("ticks") if isinstance(game, dict) else config.get("ticks")
    return ticks if isinstance(ticks, int) and not isinstance(ticks, bool) and ticks >= 0 else None


def describe_damage(log: recorder.Log, state_ticks: np.ndarray | None = None) -> Damage:
    """The damage of ``log`` (reads its state ticks unless given)."""
    tick = log.states().tick if state_ticks is None else state_ticks
    end = next((e for e in reversed(log.events) if e.kind == "game_end"), None)
    played = end.detail.get("ticks") if end is not None else None
    ended = isinstance(played, int) and not isinstance(played, bool)
    expected = played if isinstance(played, int) and ended else _planned_ticks(log.config)
    return Damage(
        log=log.path.name,
        ticks_read=len(tick),
        ticks_expected=expected,
        ended=ended,
        recovered=log.recovered,
        missing=tick_gaps(tick),
        warnings=tuple(log.warnings),
        inherited=inherited if isinstance(inherited := log.config.get(CONFIG_KEY), dict) else None,
    )


def damage_config(log: recorder.Log, damage: Damage) -> dict[str, Any]:
    """The config of a log written from ``log``: its own, plus ``damaged_source`` when it is damaged (a
    damaged source's own record is kept when it has one)."""
    config = dict(log.config)
    if damage.damaged and CONFIG_KEY not in config:
        config[CONFIG_KEY] = damage.to_config()
    return config
