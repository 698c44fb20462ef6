"""The folders commands write: a run or reproduction folder's settings.json read back, or a one-line error."""

from __future__ import annotations

import pytest

from soccerlog.infra.errors import UserError
from soccerlog.logs.folders import SETTINGS_JSON, read_settings


def test_settings_are_a_json_object_or_a_one_line_error(tmp_path):
    path = tmp_path / SETTINGS_JSON
    path.write_text('{"seed": 3, "fitness": {"credit": "team"}}', encoding="utf-8")
    assert read_settings(tmp_path) == {"seed": 3, "fitness": {"credit": "team"}}
    for damaged in ("{not json", "[1, 2]", '"a run"', "\xff\xfe"):
        path.write_bytes(damaged.encode("latin-1"))
        with pytest.raises(UserError, match=rf"^{path} is damaged; it cannot say which run this is$"):
            read_settings(tmp_path)
    path.unlink()
    with pytest.raises(UserError, match=rf"^{path} cannot be read \(No such file or directory\)$"):
        read_settings(tmp_path)
