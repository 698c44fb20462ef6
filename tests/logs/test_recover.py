"""Copying a log (`soccerlog.logs.recover`): a recovered or rescored training log keeps its policies."""

from __future__ import annotations

from pathlib import Path

import pytest

import recorder
from recorder.errors import RecoveryWarning
from soccerlog.learn.policy import MEDIA_TYPE, policy_from_log
from soccerlog.logs.recover import recover_log
from soccerlog.logs.rescore import NamedWeights, rescore_log, write_rescored_log
from soccerlog.scoring.reward import Weights

TRAINING_LOG = Path(__file__).parents[2] / "sample_logs" / "learning" / "train-paper-schemademo-60s.mcap"


def _same_policies(copy: recorder.Log, source: recorder.Log) -> None:
    assert len(source.attachments) == 2  # the policy at the end and its 60-s snapshot
    assert copy.attachments == source.attachments
    assert copy.attachment_media_types == source.attachment_media_types == dict.fromkeys(source.attachments, MEDIA_TYPE)
    a, b = policy_from_log(copy), policy_from_log(source)
    assert a.to_bytes() == b.to_bytes() and a.decisions == b.decisions > 0


def test_a_recovered_training_log_keeps_its_policies(tmp_path: Path) -> None:
    out = tmp_path / "recovered.mcap"
    recover_log(recorder.open(TRAINING_LOG), out)
    copy = recorder.open(out)
    _same_policies(copy, recorder.open(TRAINING_LOG))
    assert copy.decisions().equals(recorder.open(TRAINING_LOG).decisions())


def test_a_training_log_cut_in_its_summary_is_recovered_with_its_policies(tmp_path: Path) -> None:
    """The attachments sit before the summary: a log cut there keeps them, and so does its recovered copy."""
    cut = tmp_path / "cut.mcap"
    data = TRAINING_LOG.read_bytes()
    cut.write_bytes(data[: len(data) - 64])
    with pytest.warns(RecoveryWarning, match="ends without a summary"):
        source = recorder.open(cut)
    assert source.recovered
    out = tmp_path / "recovered.mcap"
    recover_log(source, out)
    copy = recorder.open(out)
    assert not copy.recovered
    _same_policies(copy, source)


def test_a_rescored_training_log_keeps_its_policies(tmp_path: Path) -> None:
    log = recorder.open(TRAINING_LOG)
    out = tmp_path / "rescored.mcap"
    write_rescored_log(log, rescore_log(log, [NamedWeights("equal", Weights.equal())]), out)
    copy = recorder.open(out)
    _same_policies(copy, log)
    assert copy.config["rescored_from"] == TRAINING_LOG.name
