"""The output rules of soccerlog.infra.outputs: checked before the work, written under a partial name and locked,
renamed when whole; never over an input."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from soccerlog.infra.errors import UserError
from soccerlog.infra.outputs import (
    LOCK_NAME,
    atomic_output,
    check_output,
    check_output_dir,
    lock_partial,
    locked_dir,
    partial_path,
    writable_folder,
)


def test_partial_name_says_unfinished(tmp_path: Path) -> None:
    assert partial_path(tmp_path / "g.mcap") == tmp_path / "g.mcap.partial"


def test_check_output_refuses_an_existing_output_unless_forced(tmp_path: Path) -> None:
    out = tmp_path / "o.csv"
    assert check_output(out, force=False) == out
    out.write_text("old")
    with pytest.raises(UserError, match=r"o\.csv exists; pass --force to overwrite it"):
        check_output(out, force=False)
    assert check_output(out, force=True) == out


@pytest.mark.parametrize("alias", ["same", "dot", "symlink", "hardlink", "partial"])
def test_check_output_refuses_an_input_by_any_name_even_forced(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, alias: str
) -> None:
    log = tmp_path / "g.mcap"
    log.write_bytes(b"the input")
    monkeypatch.chdir(tmp_path)
    out: Path | str
    if alias == "same":
        out = log
    elif alias == "dot":
        out = "./g.mcap"
    elif alias == "symlink":
        out = tmp_path / "link.mcap"
        out.symlink_to(log)
    elif alias == "hardlink":
        out = tmp_path / "hard.mcap"
        os.link(log, out)
    else:  # the output's partial file is the input: `recover g.mcap.partial -o g.mcap`
        log.rename(tmp_path / "x.mcap.partial")
        log = tmp_path / "x.mcap.partial"
        out = tmp_path / "x.mcap"
    for force in (False, True):
        with pytest.raises(UserError, match="is the input"):
            check_output(out, force=force, inputs=[str(log) if alias != "dot" else "g.mcap"])
    assert log.read_bytes() == b"the input"


def test_check_output_refuses_missing_or_non_folders(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="folder .*nowhere does not exist"):
        check_output(tmp_path / "nowhere" / "o.csv", force=True)
    (tmp_path / "file").write_text("")
    with pytest.raises(UserError, match="is not a folder"):
        check_output(tmp_path / "file" / "o.csv", force=True)
    with pytest.raises(UserError, match="is a folder"):
        check_output(tmp_path, force=True)


def test_check_output_refuses_a_folder_nobody_can_write_in(unwritable_dir: Path) -> None:
    with pytest.raises(UserError, match="cannot write in"):
        check_output(unwritable_dir / "o.csv", force=True)


def test_atomic_output_renames_a_whole_file_into_place(tmp_path: Path) -> None:
    out = tmp_path / "o.txt"
    out.write_text("old")
    with atomic_output(out, force=True) as tmp:
        assert tmp == partial_path(out)
        tmp.write_text("new")
        assert out.read_text() == "old"  # readers see the old file until the new one is whole
    assert out.read_text() == "new" and not tmp.exists()


def test_atomic_output_removes_or_keeps_the_partial_file_on_failure(tmp_path: Path) -> None:
    out = tmp_path / "o.txt"
    with pytest.raises(RuntimeError), atomic_output(out, force=False) as tmp:
        tmp.write_text("half")
        raise RuntimeError("boom")
    assert not out.exists() and not partial_path(out).exists()
    with pytest.raises(KeyboardInterrupt), atomic_output(out, force=False, keep_partial=True) as tmp:
        tmp.write_text("half a log")
        raise KeyboardInterrupt
    assert not out.exists() and partial_path(out).read_text() == "half a log"


def test_a_second_writer_of_the_same_output_gets_a_clear_error(tmp_path: Path) -> None:
    out = tmp_path / "o.txt"
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from soccerlog.infra.outputs import lock_partial; "
            "lock_partial(sys.argv[1], force=False); print('locked', flush=True); time.sleep(60)",
            str(out),
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "locked"
        for force in (False, True):
            with pytest.raises(UserError, match=r"another process is writing it \(o\.txt\.partial is locked\)"):
                check_output(out, force=force)
            with pytest.raises(UserError, match="another process is writing it"), atomic_output(out, force=force):
                pytest.fail("a second writer got in")
    finally:
        holder.kill()
        holder.communicate()  # waits, and closes its pipe
    # the holder died: its lock went with it, its (empty) partial file is no earlier run's work
    with atomic_output(out, force=False) as tmp:
        tmp.write_text("mine")
    assert out.read_text() == "mine"


def test_an_unfinished_partial_of_an_earlier_run_is_kept_unless_forced(tmp_path: Path) -> None:
    out = tmp_path / "g.mcap"
    partial_path(out).write_bytes(b"ticks of a killed recording")
    with pytest.raises(UserError, match="unfinished output of an earlier run"):
        check_output(out, force=False)
    with pytest.raises(UserError, match="unfinished output of an earlier run"):
        lock_partial(out, force=False)
    assert partial_path(out).read_bytes() == b"ticks of a killed recording"
    check_output(out, force=True)
    lock_partial(out, force=True).release()
    assert partial_path(out).read_bytes() == b""


def test_folder_outputs_are_resumed_refused_or_locked(tmp_path: Path) -> None:
    new = tmp_path / "t"
    assert check_output_dir(new, force=False, marker="games") == new
    new.mkdir()
    check_output_dir(new, force=False, marker="games")  # empty
    (new / "notes.txt").write_text("mine")
    with pytest.raises(UserError, match="holds other files; pass --force"):
        check_output_dir(new, force=False, marker="games")
    check_output_dir(new, force=True, marker="games")
    (new / "games").mkdir()
    check_output_dir(new, force=False, marker="games")  # the command's own folder: resumed
    with pytest.raises(UserError, match="is not a folder"):
        check_output_dir(new / "notes.txt", force=True, marker="games")
    with locked_dir(new):
        assert (new / LOCK_NAME).exists()
        code = (
            "import sys; from soccerlog.infra.outputs import locked_dir\n"
            "try:\n    locked_dir(sys.argv[1]).__enter__()\nexcept Exception as e:\n    print(e)"
        )
        other = subprocess.run([sys.executable, "-c", code, str(new)], capture_output=True, text=True, timeout=60)
        assert "another process is writing in it" in other.stdout
        with pytest.raises(UserError, match="another process is writing in it"):
            check_output_dir(new, force=True, marker="games")


def test_every_rename_onto_an_output_syncs_the_file_before_and_its_folder_after(tmp_path, monkeypatch):
    """Issue 28: atomic writes fsync the file and its folder around the rename (a power cut keeps the old
    file or the whole new one), for the three ways outputs are finished."""
    import os

    from soccerlog.infra import outputs

    calls: list[str] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd: int) -> None:
        calls.append("folder" if os.path.isdir(f"/proc/self/fd/{fd}") else "file:" + os.readlink(f"/proc/self/fd/{fd}"))
        real_fsync(fd)

    def replace(src, dst) -> None:
        calls.append("rename")
        real_replace(src, dst)

    monkeypatch.setattr(outputs.os, "fsync", fsync)
    monkeypatch.setattr(outputs.os, "replace", replace)
    outputs.atomic_write_text(tmp_path / "a.txt", "whole")
    assert [c.split(":")[0] for c in calls] == ["file", "rename", "folder"] and ".a.txt.tmp" in calls[0]
    calls.clear()
    with outputs.atomic_output(tmp_path / "b.bin", force=False) as partial:
        partial.write_bytes(b"x")
    assert [c.split(":")[0] for c in calls] == ["file", "rename", "folder"]
    calls.clear()
    (tmp_path / "c.partial").write_bytes(b"y")
    outputs.commit(tmp_path / "c.partial", tmp_path / "c")
    assert calls == [f"file:{tmp_path / 'c.partial'}", "rename", "folder"]
    assert (tmp_path / "a.txt").read_text() == "whole" and (tmp_path / "b.bin").read_bytes() == b"x"


def test_writable_folder_says_what_is_wrong_with_the_path(tmp_path: Path) -> None:
    """The env's record_dir and the like: an empty path and a file in the way are named in the message."""
    with pytest.raises(UserError, match=r"^record_dir: must be a folder path, got ' '$"):
        writable_folder(" ", "record_dir")
    a_file = tmp_path / "notes.txt"
    a_file.write_text("kept")
    with pytest.raises(UserError, match=rf"^record_dir: {re.escape(str(a_file))} exists and is not a folder$"):
        writable_folder(a_file, "record_dir")
    assert a_file.read_text() == "kept"
    assert writable_folder(tmp_path / "a" / "b", "record_dir").is_dir()
