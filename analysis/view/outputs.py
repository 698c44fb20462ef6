"""Where a game's recording goes: an ``.rrd`` file (:func:`save_rrd`) or a native Rerun viewer
(:func:`spawn_viewer`)."""

from __future__ import annotations

import os
from pathlib import Path

import rerun as rr
import rerun.blueprint as rrb

from analysis.view.game import GameData
from analysis.view.layout import game_blueprint
from analysis.view.send import new_recording, send_game
from analysis.view.viewer import viewer_executable

__all__ = ["save_rrd", "spawn_viewer", "write_stream"]


def save_rrd(data: GameData, path: str | os.PathLike[str], *, blueprint: rrb.Blueprint | None = None) -> Path:
    """Write the game and its blueprint (embedded as the default; :func:`game_blueprint` unless given) to
    the ``.rrd`` file ``path``."""
    out = Path(path)
    rec = new_recording(data)
    stream = rec.binary_stream()  # type: ignore[misc]  # rerun-sdk's annotation of this method is wrong
    rec.send_blueprint(blueprint or game_blueprint(data), make_active=False, make_default=True)
    send_game(data, rec)
    write_stream(stream, out)
    rec.disconnect()
    return out


def write_stream(stream: rr.BinaryStream, path: Path) -> None:
    """The encoded recording of `stream`, written to `path` by Python's file I/O: a failed write (a full disk,
    a file size limit) is an ``OSError`` here, where Rerun's own file sink only logs it (or blocks)."""
    from soccerlog.infra.outputs import write_bytes

    write_bytes(path, stream.read() or b"")


def spawn_viewer(data: GameData) -> None:
    """Open a native Rerun viewer and stream the game to it."""
    rec = new_recording(data)
    rr.spawn(recording=rec, default_blueprint=game_blueprint(data), executable_path=viewer_executable())
    send_game(data, rec)
    rec.flush()
