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


def _code_lines(block: str) -> list[str]:
    lines = (re.sub(r"\s+#\s.*$", "", line).strip() for line in block.splitlines())
    return [line for line in lines if line]


def _sb3_example() -> str:
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    return next(b for b in blocks if "stable_baselines3" in b)


#: The example's own lines: its parameters (the anchor's function arguments), what it prints, and its
#: training call (the anchor's passes a progress callback too).
_EXAMPLE_ONLY = re.compile(
    r"^(reward, k, timesteps = |opp, side, seed = |print\(|model\.learn\(total_timesteps=timesteps\)$)"
)


def test_the_sb3_example_is_the_anchors_code():
    """Every line of docs/env.md's Stable-Baselines3 example is a line of experiments/sb3_anchor.py, so the
    documented setup (rewards, PPO settings, evaluation loop) is the one the anchor's table measured."""
    anchor = set(_code_lines((DOC.parent.parent / "experiments" / "sb3_anchor.py").read_text()))
    missing = [line for line in _code_lines(_sb3_example()) if not _EXAMPLE_ONLY.match(line) and line not in anchor]
    assert not missing


def test_the_sb3_example_runs_where_stable_baselines3_is_installed(capsys):
    """Only with the `sb3` extra (never in `make test`): the example, trained for one rollout."""
    import pytest

    pytest.importorskip("stable_baselines3")
    example = _sb3_example().replace('"potential", 0, 20000', '"potential", 0, 1024')
    exec(compile(example, str(DOC), "exec"), {"__name__": "docs_example"})
    assert "potential v null (east):" in capsys.readouterr().out
