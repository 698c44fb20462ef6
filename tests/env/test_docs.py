"""The example of docs/env.md runs as written: it trains through the env and prints its evaluation."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import recorder

DOC = Path(__file__).parent.parent.parent / "docs" / "env.md"


@pytest.mark.slow
def test_the_docs_example_trains_through_the_env_and_evaluates(tmp_path, monkeypatch, capsys):
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    example = next(b for b in blocks if "apply_updates" in b)
    monkeypatch.chdir(tmp_path)
    exec(compile(example, str(DOC), "exec"), {"__name__": "docs_example"})
    out = capsys.readouterr().out
    assert out.count("v brian") == 3 and "score rate" in out and out.strip().splitlines()[-1].startswith("total")
    episodes = sorted((tmp_path / "env-episodes").glob("*.mcap"))
    assert [p.name for p in episodes] == [f"episode-{k:06d}-seed-{k}.mcap" for k in range(3)]
    assert len(recorder.open(episodes[0]).decisions()) == 4 * 120
    assert len(list((tmp_path / "env-eval").glob("*.mcap"))) == 4  # two opponents, both sides
