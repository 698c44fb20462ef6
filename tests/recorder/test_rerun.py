"""Logs open in Rerun directly: `rerun mcap convert` decodes every soccerlog channel into fields."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pyarrow as pa
import pytest

from recorder import schema
from tests.recorder.synth import GAME_KINDS, synth_game, write_game


def _rerun_cli() -> str | None:
    local = Path(sys.executable).with_name("rerun")
    return str(local) if local.exists() else shutil.which("rerun")


def _leaf_names(t: pa.DataType, prefix: str = "") -> set[str]:
    """Dotted paths of the leaves of a (nested list/struct) arrow type."""
    while pa.types.is_list(t) or pa.types.is_large_list(t):
        t = t.value_type
    if pa.types.is_struct(t):
        out: set[str] = set()
        for f in t:
            out |= _leaf_names(f.type, f"{prefix}{f.name}.")
        return out
    return {prefix.rstrip(".")}


@pytest.mark.skipif(_rerun_cli() is None, reason="rerun CLI not installed")
def test_rerun_mcap_convert_decodes_every_channel(tmp_path):
    rerun_chunk = pytest.importorskip("rerun.chunk")
    mcap_path, rrd_path = tmp_path / "game.mcap", tmp_path / "game.rrd"
    game = synth_game(60, seed=0)
    write_game(mcap_path, game, batch=20)
    subprocess.run(
        [_rerun_cli(), "mcap", "convert", str(mcap_path), "-o", str(rrd_path), "--timeline-type", "duration"],
        check=True,
        capture_output=True,
        timeout=120,
    )
    reader = rerun_chunk.RrdReader(rrd_path)
    columns: dict[str, dict[str, pa.DataType]] = {}
    rows: dict[str, int] = {}
    for store in reader.recordings():
        for chunk in reader.stream(store=store):
            batch = chunk.to_record_batch()
            columns.setdefault(chunk.entity_path, {}).update({f.name: f.type for f in batch.schema})
            if chunk.timeline_names:
                rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    for spec in (c for c in schema.CHANNELS if c.kind in GAME_KINDS):
        cols = columns.get(spec.topic)
        assert cols is not None, f"{spec.topic} missing from the .rrd"
        assert not any(name.startswith("McapMessage") for name in cols), f"{spec.topic} left as raw bytes"
        message = cols.get(f"{spec.full_type}:message")
        assert message is not None, f"{spec.topic}: no decoded message column, only {sorted(cols)}"
        leaves = _leaf_names(message)
        assert {"tick", "t"} <= leaves
        if spec.kind == "state":
            assert {"ball.x", "robots.heading_rad", "robots.team.name", "score.east"} <= leaves
        elif spec.kind == "metrics":
            assert set(schema.METRIC_NAMES) <= leaves and "possession_state.name" in leaves
        elif spec.kind == "events":
            assert {"kind", "detail.key", "detail.value.text", "detail.value.integer"} <= leaves
        elif spec.kind == "decisions":
            assert {"robot", "state", "action", "reward", "epsilon", "x", "y"} <= leaves
        expected = {"events": len(game.events), "decisions": len(game.decisions)}.get(spec.kind, 60)
        assert rows.get(spec.topic, 0) == expected
    assert "/__mcap_metadata" in columns and schema.METADATA_CONFIG in columns["/__mcap_metadata"]
    assert "/__mcap_attachments" in columns
