"""`sample_logs/make_samples.py` rebuilds the committed sample logs byte for byte.

The sample logs are recorded games: any change to a game, to the recording or to the scoring shows up here
as a changed byte (rebuild them with `make_samples.py` only for a change meant to alter them).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

SAMPLE_LOGS = Path(__file__).parent.parent / "sample_logs"


def test_make_samples_reproduces_the_committed_sample_logs_byte_for_byte(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location("make_samples", SAMPLE_LOGS / "make_samples.py")
    assert spec is not None and spec.loader is not None
    make_samples = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_samples)
    written = make_samples.make_samples(tmp_path)
    committed = sorted(p.relative_to(SAMPLE_LOGS) for p in SAMPLE_LOGS.rglob("*") if p.suffix in (".mcap", ".json"))
    assert sorted(p.relative_to(tmp_path) for p in written) == committed
    for rel in committed:
        assert (tmp_path / rel).read_bytes() == (SAMPLE_LOGS / rel).read_bytes(), rel
